#pragma once
// An executor for swirl::ParallelFor on OpenMP's thread team: each of `threads` threads takes one contiguous
// share of the agents. OpenMP keeps its team between calls, so a step pays no thread start.

#include "swirl/parallel.hpp"

#include <omp.h>

namespace swirl {

inline ParallelFor openmpFor(int threads) {
  if (threads <= 1) return serialFor;
  return [threads](std::size_t n, const IndexRange& body) {
#pragma omp parallel num_threads(threads)
    {
      const auto k = static_cast<std::size_t>(omp_get_num_threads());
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      body(n * t / k, n * (t + 1) / k);
    }
  };
}

}  // namespace swirl
