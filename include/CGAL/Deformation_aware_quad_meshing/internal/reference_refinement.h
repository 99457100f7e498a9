// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_REFERENCE_REFINEMENT_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_REFERENCE_REFINEMENT_H

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {
namespace internal {

/// A refinement of a triangle soup whose new points lie on the input
/// triangles; `parent` maps every output triangle to the input triangle it lies
/// in (so that face data carries over exactly).
struct Refined_triangles {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint32_t> parent;
  int passes = 0;  ///< bisection passes made
};

/// Bisects every edge longer than `max_length` in the metric of its faces
/// (`metric[parent]`, world tensors), longest first, until none is left or
/// the triangle count would pass `max_triangles`. An edge is split with both
/// its triangles (each into two, by the line to its opposite vertex), so the
/// mesh stays conforming; a triangle is split at most once per pass, on its
/// longest edge. Only
/// long edges are split: meshes of very uneven density (a few triangles 50
/// times longer than the median, as in the cat) are evened out without
/// multiplying the dense parts.
inline Refined_triangles refine_long_edges(const std::vector<Eigen::Vector3d>& points,
                                           const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                           const std::vector<Eigen::Matrix3d>& metric, double max_length,
                                           std::size_t max_triangles) {
  Refined_triangles r{points, triangles, std::vector<std::uint32_t>(triangles.size())};
  std::iota(r.parent.begin(), r.parent.end(), 0u);
  auto key = [](std::uint32_t a, std::uint32_t b) {
    return (std::uint64_t(std::min(a, b)) << 32) | std::uint64_t(std::max(a, b));
  };
  auto metric_length = [&](std::uint32_t a, std::uint32_t b, std::size_t t) {
    const Eigen::Vector3d e = r.points[b] - r.points[a];
    const double l2 = e.dot(metric[r.parent[t]] * e);
    return std::isfinite(l2) && l2 > 0. ? std::sqrt(l2) : 0.;
  };
  for (int pass = 0; pass < 64; ++pass) {
    // An edge is long when it is in the metric of one of its triangles, so
    // a scan of the triangles tells whether any is, without the edge map
    // (which took 1.4 s at 844k triangles when nothing was to be refined).
    bool any_long_edge = false;
    for (std::size_t t = 0; t < r.triangles.size() && !any_long_edge; ++t)
      for (int k = 0; k < 3; ++k)
        if (metric_length(r.triangles[t][k], r.triangles[t][(k + 1) % 3], t) > max_length) any_long_edge = true;
    if (!any_long_edge) break;
    // Edge -> its (one or two) triangles and slot.
    std::unordered_map<std::uint64_t, std::array<std::int64_t, 4>> edges;  // t0, k0, t1, k1
    edges.reserve(2 * r.triangles.size());
    for (std::size_t t = 0; t < r.triangles.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        auto [it, fresh] = edges.try_emplace(key(r.triangles[t][k], r.triangles[t][(k + 1) % 3]),
                                             std::array<std::int64_t, 4>{std::int64_t(t), k, -1, -1});
        if (!fresh) { it->second[2] = std::int64_t(t); it->second[3] = k; }
      }
    // Each triangle is split on its longest edge only (Rivara's bisection),
    // so triangles keep their shape: an edge is split when it is the longest
    // of both its triangles; others wait until their neighbours are split.
    auto edge_length = [&](const std::array<std::int64_t, 4>& e) {
      const std::size_t t = std::size_t(e[0]);
      const std::uint32_t a = r.triangles[t][std::size_t(e[1])], b = r.triangles[t][(std::size_t(e[1]) + 1) % 3];
      double l = metric_length(a, b, t);
      if (e[2] >= 0) l = std::max(l, metric_length(a, b, std::size_t(e[2])));
      return l;
    };
    std::vector<std::pair<double, std::uint64_t>> longest(r.triangles.size(), {-1., 0});
    for (const auto& [k, e] : edges) {
      const std::pair<double, std::uint64_t> here(edge_length(e), k);
      for (int s = 0; s < 2; ++s)
        if (e[2 * s] >= 0) longest[std::size_t(e[2 * s])] = std::max(longest[std::size_t(e[2 * s])], here);
    }
    std::vector<std::pair<double, std::uint64_t>> long_edges;
    for (const auto& [k, e] : edges) {
      const double l = edge_length(e);
      if (!(l > max_length)) continue;
      if (longest[std::size_t(e[0])].second == k && (e[2] < 0 || longest[std::size_t(e[2])].second == k))
        long_edges.push_back({l, k});
    }
    if (r.triangles.size() + 2 * long_edges.size() > max_triangles) break;
    std::sort(long_edges.begin(), long_edges.end(), [](const auto& x, const auto& y) {
      return x.first > y.first || (x.first == y.first && x.second < y.second);
    });
    std::vector<char> split(r.triangles.size(), 0);
    for (const auto& [l, k] : long_edges) {
      const auto& e = edges.at(k);
      if (split[std::size_t(e[0])] || (e[2] >= 0 && split[std::size_t(e[2])])) continue;
      const auto& t0 = r.triangles[std::size_t(e[0])];
      const std::uint32_t a = t0[std::size_t(e[1])], b = t0[(std::size_t(e[1]) + 1) % 3];
      const std::uint32_t m = std::uint32_t(r.points.size());
      r.points.push_back(0.5 * (r.points[a] + r.points[b]));
      for (int s = 0; s < 2; ++s) {
        if (e[2 * s] < 0) continue;
        const std::size_t t = std::size_t(e[2 * s]);
        const int slot = int(e[2 * s + 1]);
        const std::array<std::uint32_t, 3> old = r.triangles[t];
        const std::uint32_t u = old[std::size_t(slot)], w = old[std::size_t(slot + 1) % 3], c = old[std::size_t(slot + 2) % 3];
        r.triangles[t] = {u, m, c};
        r.triangles.push_back({m, w, c});
        r.parent.push_back(r.parent[t]);
        split[t] = 1;
        split.push_back(1);
      }
    }
    r.passes = pass + 1;
  }
  return r;
}

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
