// Loops over cells and faces on the OpenMP team, or inline where the team would be one thread.
// A parallel region of one thread is not free: libgomp still makes a team and, at each of its
// barriers, a futex system call (some 2.3 us a region on this 2-core host, against a loop of a
// few microseconds). The coupled step runs the gas and the DEM on one thread each inside two
// sections, where the regions of the gas solver's ~150 loops a step cannot nest: there, and in
// a run on one thread, the loops run inline (docs/results.md, "Cost", session 23). Only for
// loops whose result does not depend on the split (each index writes its own entries).
// Usage: parallel_for(nc, [&](int c) { y[c] += a[c] * x[c]; });
#pragma once

#include <omp.h>

#include <utility>

namespace ember {

// Whether a parallel region entered here would have a team of more than one thread.
inline bool team_would_share() {
  return omp_get_max_threads() > 1 && omp_get_active_level() < omp_get_max_active_levels();
}

// The calling thread's part [first, second) of [0, n), in thread order, inside a parallel region:
// contiguous ranges, so that work joined in thread order is in index order.
template <class Index>
std::pair<Index, Index> thread_range(Index n) {
  const auto t = static_cast<Index>(omp_get_thread_num());
  const auto threads = static_cast<Index>(omp_get_num_threads());
  return {n * t / threads, n * (t + 1) / threads};
}

template <class Index, class Body>
void parallel_for(Index n, const Body& body) {
  if (team_would_share()) {
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) body(i);
  } else {
    for (Index i = 0; i < n; ++i) body(i);
  }
}

}  // namespace ember
