#pragma once
// How a step's per-agent work is spread over threads. common/ starts no threads: the caller passes an executor in
// (swirl_sim --threads uses OpenMP's).

#include <cstddef>
#include <functional>

namespace swirl {

/// The work on agents [begin, end).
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

}  // namespace swirl
