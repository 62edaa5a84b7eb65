// The solvers' per-thread cache of freed large blocks (common/src/huge_pages.hpp), internal to swirl_core.
#include "huge_pages.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

namespace swirl::detail {
namespace {

TEST(BlockCache, AFreedBlockServesTheNextRequestOfAtLeastThreeQuartersOfItsSize) {
  const double* first;
  {
    HugePageVector<double> a(1 << 20, 1.0);  // 8 MiB
    first = a.data();
  }
  {
    HugePageVector<double> b(900'000, 2.0);  // 86 % of it: the same block, no fresh memory
    EXPECT_EQ(b.data(), first);
    EXPECT_EQ(b.front(), 2.0);
  }
  HugePageVector<double> small(300'000);  // 29 %: a block of its own
  EXPECT_NE(small.data(), first);
  HugePageVector<double> again(1 << 20);  // the kept block is still there
  EXPECT_EQ(again.data(), first);
}

TEST(BlockCache, KeepsAtMostItsLimitDroppingTheOldestFirst) {
  BlockCache cache;
  const std::size_t block = BlockCache::kHeld / 2 - 1;
  void* const oldest = std::malloc(block);
  void* const middle = std::malloc(block);
  void* const newest = std::malloc(block);
  cache.give(oldest, block);
  cache.give(middle, block);
  cache.give(newest, block);  // over the limit: `oldest` is freed
  void* const a = cache.take(block);
  void* const b = cache.take(block);
  EXPECT_TRUE((a == middle && b == newest) || (a == newest && b == middle));
  EXPECT_EQ(cache.take(block), nullptr);
  EXPECT_EQ(cache.take(BlockCache::kSmallest), nullptr);
  std::free(a);
  std::free(b);
}

}  // namespace
}  // namespace swirl::detail
