#pragma once
// Vectors for the harmonic solvers' large arrays. Internal to swirl_core.

#include <cstdlib>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__SANITIZE_ADDRESS__)  // a kept block is poisoned, so AddressSanitizer still sees a use after free
#include <sanitizer/asan_interface.h>
#define SWIRL_POISON(p, bytes) ASAN_POISON_MEMORY_REGION(p, bytes)
#define SWIRL_UNPOISON(p, bytes) ASAN_UNPOISON_MEMORY_REGION(p, bytes)
#else
#define SWIRL_POISON(p, bytes) ((void)(p), (void)(bytes))
#define SWIRL_UNPOISON(p, bytes) ((void)(p), (void)(bytes))
#endif

namespace swirl::detail {

/// Large blocks freed by one solve, kept for the next solve on the same thread. Memory new to a process costs a
/// page fault per page on first touch, and under a hypervisor that can be about 3 ms per MiB (measured on 2-core
/// VMs; the first line of swirl_bench_harmonic measures it on the machine at hand); there a multigrid re-solve that
/// allocated its levels afresh spent 40 % of its time in page faults (docs/performance.md).
/// Up to kHeld bytes are kept; a block is reused for a request of at least 3/4 of its size.
class BlockCache {
 public:
  static constexpr std::size_t kSmallest = std::size_t{64} << 10;  ///< smaller blocks stay with malloc
  static constexpr std::size_t kHeld = std::size_t{256} << 20;

  static BlockCache& thisThread() {
    thread_local BlockCache cache;
    return cache;
  }
  BlockCache() = default;
  BlockCache(const BlockCache&) = delete;
  BlockCache& operator=(const BlockCache&) = delete;
  ~BlockCache() {
    for (const Block& b : blocks_) drop(b);
  }

  /// A kept block of `bytes` to 4/3 of it (the smallest such), or nullptr. `bytes` is the block's rounded size.
  void* take(std::size_t bytes) {
    std::size_t best = blocks_.size();
    for (std::size_t i = 0; i < blocks_.size(); ++i)
      if (blocks_[i].bytes >= bytes && blocks_[i].bytes / 4 * 3 <= bytes &&
          (best == blocks_.size() || blocks_[i].bytes < blocks_[best].bytes))
        best = i;
    if (best == blocks_.size()) return nullptr;
    void* const p = blocks_[best].pointer;
    SWIRL_UNPOISON(p, blocks_[best].bytes);
    held_ -= blocks_[best].bytes;
    blocks_.erase(blocks_.begin() + static_cast<std::ptrdiff_t>(best));
    return p;
  }

  /// Keeps a freed block, dropping the oldest kept ones beyond kHeld.
  void give(void* p, std::size_t bytes) {
    if (bytes > kHeld) {
      std::free(p);
      return;
    }
    while (held_ + bytes > kHeld) {
      drop(blocks_.front());
      held_ -= blocks_.front().bytes;
      blocks_.erase(blocks_.begin());
    }
    SWIRL_POISON(p, bytes);
    blocks_.push_back({p, bytes});
    held_ += bytes;
  }

 private:
  struct Block {
    void* pointer;
    std::size_t bytes;
  };
  static void drop(const Block& b) {
    SWIRL_UNPOISON(b.pointer, b.bytes);
    std::free(b.pointer);
  }
  std::vector<Block> blocks_;
  std::size_t held_ = 0;
};

/// An allocator whose large blocks (2 MiB and up) are 2 MiB aligned and, on Linux, advised as transparent huge
/// pages (with 4 KiB pages a first touch cost about 3 ms per MiB on 2-core VMs, with huge pages 0.06), and
/// whose blocks of 64 KiB and up go back to the thread's BlockCache when freed. The advice is only a hint: without
/// it the memory is ordinary.
template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kHuge = std::size_t{2} << 20;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  /// What a block for `count` elements occupies: rounded up to 64 KiB, or to 2 MiB from 2 MiB on.
  static std::size_t blockBytes(std::size_t count) {
    const std::size_t bytes = count * sizeof(T);
    const std::size_t unit = bytes >= kHuge ? kHuge : BlockCache::kSmallest;
    return (bytes + unit - 1) / unit * unit;
  }

  T* allocate(std::size_t count) {
    const std::size_t bytes = count * sizeof(T);
    if (bytes < BlockCache::kSmallest) {
      void* const p = std::malloc(bytes == 0 ? 1 : bytes);
      if (p == nullptr) throw std::bad_alloc();
      return static_cast<T*>(p);
    }
    const std::size_t rounded = blockBytes(count);
    if (void* const kept = BlockCache::thisThread().take(rounded)) return static_cast<T*>(kept);
    void* p = nullptr;
    if (rounded >= kHuge) {
      p = std::aligned_alloc(kHuge, rounded);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
      if (p != nullptr) madvise(p, rounded, MADV_HUGEPAGE);
#endif
    } else {
      p = std::malloc(rounded);
    }
    if (p == nullptr) throw std::bad_alloc();
    return static_cast<T*>(p);
  }

  void deallocate(T* p, std::size_t count) noexcept {
    if (count * sizeof(T) < BlockCache::kSmallest) {
      std::free(p);
      return;
    }
    // A reused block may be larger than this, never smaller: the cache counts it at this size.
    BlockCache::thisThread().give(p, blockBytes(count));
  }

  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const noexcept { return false; }
};

/// A vector whose large blocks come from the thread's block cache, on huge pages from 2 MiB on.
template <class T>
using HugePageVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace swirl::detail
