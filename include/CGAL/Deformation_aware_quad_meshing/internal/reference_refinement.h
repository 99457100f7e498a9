// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_REFERENCE_REFINEMENT_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_REFERENCE_REFINEMENT_H

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <map>
#include <numeric>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {
namespace internal {

/// 1-to-4 midpoint subdivisions of a triangle soup, `levels` times; new points
/// lie on the input triangles and `parent` maps every output triangle to the
/// input triangle it lies in (so that face data carries over exactly).
struct Refined_triangles {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint32_t> parent;
};

inline Refined_triangles refine_midpoint(const std::vector<Eigen::Vector3d>& points,
                                         const std::vector<std::array<std::uint32_t, 3>>& triangles, int levels) {
  Refined_triangles r{points, triangles, std::vector<std::uint32_t>(triangles.size())};
  std::iota(r.parent.begin(), r.parent.end(), 0u);
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      r.points.push_back(0.5 * (r.points[a] + r.points[b]));
      return midpoint[key] = std::uint32_t(r.points.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    std::vector<std::uint32_t> next_parent;
    next.reserve(4 * r.triangles.size());
    for (std::size_t f = 0; f < r.triangles.size(); ++f) {
      const auto [a, b, c] = r.triangles[f];
      const std::uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      for (const auto& t : {std::array<std::uint32_t, 3>{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}}) {
        next.push_back(t);
        next_parent.push_back(r.parent[f]);
      }
    }
    r.triangles = std::move(next);
    r.parent = std::move(next_parent);
  }
  return r;
}

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
