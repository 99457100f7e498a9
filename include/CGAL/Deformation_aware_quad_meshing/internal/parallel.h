// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_PARALLEL_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_PARALLEL_H

#include <algorithm>
#include <cstddef>

#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>
#endif

namespace CGAL {
namespace Deformation_aware_quad_meshing {
namespace internal {

/// Runs f with at most `threads` worker threads (0 = all cores). The loops
/// below run inside it, so one arena serves a whole computation instead of one
/// per loop.
template <typename F>
void with_threads(int threads, const F& f) {
#ifdef CGAL_LINKED_WITH_TBB
  if (threads > 1) {
    tbb::task_arena arena(threads);
    arena.execute(f);
    return;
  }
#endif
  f();
}

/// Calls body(begin, end) on disjoint chunks covering [0, n), in parallel
/// unless threads == 1. Each index is handled by exactly one call and bodies
/// write only per-index data, so results never depend on the thread count.
template <typename Body>
void parallel_chunks(std::size_t n, int threads, const Body& body, std::size_t grain = 2048) {
#ifdef CGAL_LINKED_WITH_TBB
  if (threads != 1 && n > grain) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                      [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); });
    return;
  }
#endif
  (void)threads;
  (void)grain;
  body(std::size_t(0), n);
}

template <typename Body>
void parallel_for_each_index(std::size_t n, int threads, const Body& body, std::size_t grain = 2048) {
  parallel_chunks(
      n, threads,
      [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) body(i);
      },
      grain);
}

/// Sorts [begin, end) in parallel unless threads == 1. For keys that are all
/// distinct the order is the same whatever the thread count.
template <typename Iterator>
void parallel_sort_distinct(Iterator begin, Iterator end, int threads) {
#ifdef CGAL_LINKED_WITH_TBB
  if (threads != 1) {
    tbb::parallel_sort(begin, end);
    return;
  }
#endif
  (void)threads;
  std::sort(begin, end);
}

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
