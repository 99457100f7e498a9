// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_BOUNDED_HAUSDORFF_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_BOUNDED_HAUSDORFF_H

#include <CGAL/Deformation_aware_quad_meshing/internal/nearest_triangle.h>

#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/properties.h>

#include <algorithm>
#include <array>
#include <queue>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {
namespace internal {

/// One-sided Hausdorff distance from triangle mesh `from` to the triangles
/// of `to`, within `error_bound` below the true distance (the branch and
/// bound of Tang et al. 2009, as in CGAL's
/// `bounded_error_Hausdorff_distance()`, whose lower bound it returns too).
///
/// Written here rather than called from CGAL 5.5 because evaluating a quad
/// mesh in every pose of a long animation spends its time there: CGAL builds
/// both trees again in each call (four per pose, two more for the mean
/// distance) and bounds every triangle by the distances of its corners to
/// every triangle of the other mesh near it. Here the tree of `to` is shared
/// by both measures of a pose, each vertex is located once (from the hit of
/// a neighbour), and a triangle's upper bound comes from the few triangles
/// nearest to its corners: the distance to one triangle is convex, so over a
/// triangle it is largest at a corner; and since the distance to a surface
/// is 1-Lipschitz, a corner's distance plus the longest edge bounds it too,
/// which ends the subdivision once triangles are smaller than the error.
///
/// `vertex_hits` receives, by the vertex index of `from`, each vertex's
/// nearest point on `to`.
template <typename MeshFrom, typename VpmFrom, typename MeshTo, typename VpmTo>
double bounded_one_sided_hausdorff(const MeshFrom& from, VpmFrom vpm_from, const Nearest_triangle<MeshTo, VpmTo>& to,
                                   double error_bound,
                                   std::vector<typename Nearest_triangle<MeshTo, VpmTo>::Hit>& vertex_hits) {
  using Nearest = Nearest_triangle<MeshTo, VpmTo>;
  using Hit = typename Nearest::Hit;
  using Point = typename Nearest::Point;
  using Vertex = typename boost::graph_traits<MeshFrom>::vertex_descriptor;
  const auto vim = CGAL::get_initialized_vertex_index_map(from);
  auto point = [&](Vertex v) { return Nearest::as_point(get(vpm_from, v)); };
  vertex_hits.assign(num_vertices(from), Hit{});
  if (to.empty() || num_faces(from) == 0) return 0.;

  // Vertices in breadth-first order, each query starting from a located neighbour.
  std::vector<char> located(num_vertices(from), 0);
  std::vector<Vertex> queue;
  double lower = 0.;
  for (Vertex seed : vertices(from)) {
    if (located[get(vim, seed)]) continue;
    vertex_hits[get(vim, seed)] = to.nearest(point(seed));
    located[get(vim, seed)] = 1;
    queue.assign(1, seed);
    for (std::size_t i = 0; i < queue.size(); ++i) {
      const Vertex v = queue[i];
      const Hit& at = vertex_hits[get(vim, v)];
      lower = std::max(lower, at.distance);
      if (halfedge(v, from) == boost::graph_traits<MeshFrom>::null_halfedge()) continue;
      for (Vertex w : CGAL::vertices_around_target(halfedge(v, from), from)) {
        if (located[get(vim, w)]) continue;
        vertex_hits[get(vim, w)] = to.nearest(point(w), at);
        located[get(vim, w)] = 1;
        queue.push_back(w);
      }
    }
  }

  struct Piece {
    std::array<Point, 3> corner;
    std::array<Hit, 3> hit;
    double upper;
    bool operator<(const Piece& o) const { return upper < o.upper; }
  };
  auto upper_bound = [&](const Piece& t) {
    double longest = 0., nearest_corner = t.hit[0].distance;
    for (int i = 0; i < 3; ++i) {
      longest = std::max(longest, std::sqrt(CGAL::squared_distance(t.corner[i], t.corner[(i + 1) % 3])));
      nearest_corner = std::min(nearest_corner, t.hit[i].distance);
    }
    double best = nearest_corner + longest;
    for (int k = 0; k < 3; ++k) {
      if (k > 0 && t.hit[k].face == t.hit[k - 1].face) continue;
      double worst = t.hit[k].distance;
      for (int i = 0; i < 3 && worst < best; ++i)
        if (i != k) worst = std::max(worst, t.hit[i].face == t.hit[k].face ? t.hit[i].distance : to.distance_to(t.corner[i], t.hit[k].face));
      best = std::min(best, worst);
    }
    return best;
  };
  std::priority_queue<Piece> open;
  for (auto f : faces(from)) {
    Piece t;
    int k = 0;
    for (Vertex v : CGAL::vertices_around_face(halfedge(f, from), from)) {
      if (k == 3) break;
      t.corner[k] = point(v);
      t.hit[k++] = vertex_hits[get(vim, v)];
    }
    if (k < 3) continue;
    t.upper = upper_bound(t);
    if (t.upper > lower + error_bound) open.push(t);
  }
  while (!open.empty() && open.top().upper > lower + error_bound) {
    const Piece t = open.top();
    open.pop();
    std::array<Point, 3> mid;
    std::array<Hit, 3> mid_hit;
    for (int i = 0; i < 3; ++i) {
      mid[i] = CGAL::midpoint(t.corner[i], t.corner[(i + 1) % 3]);
      mid_hit[i] = to.nearest(mid[i], t.hit[i]);
      lower = std::max(lower, mid_hit[i].distance);
    }
    // Corners i, mid(i, i+1), mid(i-1, i); and the middle one.
    for (int i = 0; i < 4; ++i) {
      Piece c;
      if (i < 3) {
        c.corner = {t.corner[i], mid[i], mid[(i + 2) % 3]};
        c.hit = {t.hit[i], mid_hit[i], mid_hit[(i + 2) % 3]};
      } else {
        c.corner = mid;
        c.hit = mid_hit;
      }
      c.upper = std::min(upper_bound(c), t.upper);
      if (c.upper > lower + error_bound) open.push(c);
    }
  }
  return lower;
}

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
