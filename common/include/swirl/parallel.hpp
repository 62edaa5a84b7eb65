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

}  // namespace swirl
