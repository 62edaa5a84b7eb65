#pragma once
// How a step's per-agent work is spread over threads. common/ starts no threads: the caller passes an executor in
// (swirl_sim --threads uses OpenMP's).

#include <cstddef>
#include <functional>

namespace swirl {

/// The work on items (agents, bodies, pairs or slices) [begin, end).
using IndexRange = std::function<void(std::size_t begin, std::size_t end)>;

/// Calls `body` on disjoint ranges that together cover [0, n), perhaps on several threads at once, and returns when
/// every range is done. Each index's work writes only that index's results, so any split gives the same bits.
using ParallelFor = std::function<void(std::size_t n, const IndexRange& body)>;

/// The serial executor: body(0, n) on the caller's thread.
inline void serialFor(std::size_t n, const IndexRange& body) {
  if (n > 0) body(0, n);
}

/// `parallel` for at least `at_least` items, else serialFor: for light work per item, where waking a second thread
/// costs more than it saves on a short list.
inline void parallelIfMany(const ParallelFor& parallel, std::size_t n, std::size_t at_least, const IndexRange& body) {
  if (n >= at_least) {
    parallel(n, body);
  } else {
    serialFor(n, body);
  }
}

/// Items of light work (a few arithmetic operations each) from which they are worth spreading.
inline constexpr std::size_t kManyLightItems = 2048;
/// Items of a little more work each (a body's ring: its candidates and obstacles) from which they are.
inline constexpr std::size_t kManyItems = 256;

/// The most slices inSlices() cuts a list into.
inline constexpr std::size_t kSlices = 8;

/// work(begin, end, s) for each slice s of [0, n) on `parallel`: kSlices slices from kManyLightItems items on, one
/// below. Returns how many. Each slice keeps its own results (by s) for the caller to join, so that any split of the
/// slices over threads gives the same.
template <class Work>
std::size_t inSlices(const ParallelFor& parallel, std::size_t n, const Work& work) {
  const std::size_t slices = n >= kManyLightItems ? kSlices : 1;
  parallelIfMany(parallel, slices, 2, [&](std::size_t begin, std::size_t end) {
    for (std::size_t s = begin; s < end; ++s) work(n * s / slices, n * (s + 1) / slices, s);
  });
  return slices;
}

}  // namespace swirl
