// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_NEAREST_TRIANGLE_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_NEAREST_TRIANGLE_H

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/boost/graph/helpers.h>

#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace CGAL {
namespace Deformation_aware_quad_meshing {
namespace internal {

using Distance_kernel = CGAL::Epick;

/// The point of triangle (a, b, c) nearest to p, by the regions of the
/// triangle's corners, edges and inside (Ericson, Real-Time Collision
/// Detection, 5.1.5), in plain double arithmetic. A triangle whose height is
/// below 1e-7 of its longest edge (a segment or a point, or as good as one:
/// there the regions' tests are decided by rounding) is taken as its three
/// edges, at most that height off.
inline Distance_kernel::Point_3 nearest_point_on_triangle(const Distance_kernel::Point_3& p, const Distance_kernel::Point_3& a,
                                                          const Distance_kernel::Point_3& b, const Distance_kernel::Point_3& c) {
  using Point = Distance_kernel::Point_3;
  struct V {
    double x, y, z;
    V operator-(const V& o) const { return {x - o.x, y - o.y, z - o.z}; }
    V operator+(const V& o) const { return {x + o.x, y + o.y, z + o.z}; }
    V operator*(double s) const { return {x * s, y * s, z * s}; }
    double dot(const V& o) const { return x * o.x + y * o.y + z * o.z; }
  };
  const V P{p.x(), p.y(), p.z()}, A{a.x(), a.y(), a.z()}, B{b.x(), b.y(), b.z()}, C{c.x(), c.y(), c.z()};
  auto out = [](const V& v) { return Point(v.x, v.y, v.z); };
  auto on_segment = [&](const V& s, const V& t) {
    const V st = t - s;
    const double l = st.dot(st);
    const double u = l > 0. ? std::clamp((P - s).dot(st) / l, 0., 1.) : 0.;
    return s + st * u;
  };
  auto edges_only = [&] {
    V best = on_segment(A, B);
    for (const V& q : {on_segment(B, C), on_segment(C, A)})
      if ((q - P).dot(q - P) < (best - P).dot(best - P)) best = q;
    return out(best);
  };
  const V ab = B - A, ac = C - A, ap = P - A;
  const V normal{ab.y * ac.z - ab.z * ac.y, ab.z * ac.x - ab.x * ac.z, ab.x * ac.y - ab.y * ac.x};
  const double longest = std::max({ab.dot(ab), ac.dot(ac), (C - B).dot(C - B)});
  if (!(normal.dot(normal) > 1e-14 * longest * longest)) return edges_only();
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0. && d2 <= 0.) return a;
  const V bp = P - B;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0. && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0. && d1 >= 0. && d3 <= 0.) return d1 - d3 > 0. ? out(A + ab * (d1 / (d1 - d3))) : edges_only();
  const V cp = P - C;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0. && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0. && d2 >= 0. && d6 <= 0.) return d2 - d6 > 0. ? out(A + ac * (d2 / (d2 - d6))) : edges_only();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0. && d4 - d3 >= 0. && d5 - d6 >= 0.) {
    const double l = (d4 - d3) + (d5 - d6);
    return l > 0. ? out(B + (C - B) * ((d4 - d3) / l)) : edges_only();
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.) || !std::isfinite(sum)) return edges_only();
  return out(A + ab * (vb / sum) + ac * (vc / sum));
}

/// The triangles of a mesh in a CGAL AABB tree, for nearest-point queries
/// that start from a hint: a point's nearest triangle is usually next to that
/// of a point beside it, and a query that starts there visits few boxes.
///
/// The tree is CGAL's; the traversal is its `traversal_with_priority()`
/// (nearer box first) with traits of our own, because the evaluation of a
/// long animation spends most of its time in these queries and CGAL's
/// projection traits, generic over kernels, spent two thirds of it in the
/// filtered sphere-box predicate and the kernel's point-triangle
/// projection (perf, samba, 35 poses): here both are a few double
/// operations, the nearest point is that of `nearest_point_on_triangle()`,
/// and no search tree of sample points is built for hintless queries.
template <typename TriangleMesh, typename VertexPointMap>
class Nearest_triangle {
public:
  using Point = Distance_kernel::Point_3;
  using Face = typename boost::graph_traits<TriangleMesh>::face_descriptor;
  /// A nearest point, the triangle it is on, and its distance from the query.
  struct Hit {
    Point point;
    Face face{};
    double distance = 0.;
  };

  Nearest_triangle(const TriangleMesh& mesh, VertexPointMap vpm) : m_mesh(mesh), m_vpm(vpm) {
    m_tree.insert(faces(mesh).first, faces(mesh).second, mesh, vpm);
    m_tree.build();
  }
  bool empty() const { return m_tree.empty(); }
  Hit nearest(const Point& p) const { return search(p, Hit{Point(), Face(), std::numeric_limits<double>::infinity()}); }
  /// The search starts with the sphere through the hint's triangle's point nearest to `p`.
  Hit nearest(const Point& p, const Hit& hint) const {
    Hit start = hint;
    start.point = nearest_on(p, hint.face);
    start.distance = std::sqrt(CGAL::squared_distance(p, start.point));
    return search(p, start);
  }
  /// Any point type with x(), y(), z() as a query point.
  template <typename AnyPoint>
  static Point as_point(const AnyPoint& q) {
    return {CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z())};
  }
  /// Distance from p to one triangle of the mesh.
  double distance_to(const Point& p, Face f) const { return std::sqrt(CGAL::squared_distance(p, nearest_on(p, f))); }

private:
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<TriangleMesh, VertexPointMap>;
  using Traits = CGAL::AABB_traits<Distance_kernel, Primitive>;
  using Tree = CGAL::AABB_tree<Traits>;

  // The traversal traits of CGAL's AABB_tree (go_further, intersection,
  // do_intersect, with priority): a sphere around the query shrinking to the
  // nearest point found.
  class Search {
  public:
    using Priority = double;
    Search(const Hit& start, const Traits& traits)
        : m_best(start), m_squared(start.distance * start.distance), m_traits(traits) {}
    constexpr bool go_further() const { return true; }
    void intersection(const Point& p, const Primitive& primitive) {
      const auto t = CGAL::internal::Primitive_helper<Traits>::get_datum(primitive, m_traits);
      const Point q = nearest_point_on_triangle(p, t[0], t[1], t[2]);
      const double d = CGAL::squared_distance(p, q);
      if (d < m_squared) {
        m_squared = d;
        m_best.point = q;
        m_best.face = primitive.id();
      }
    }
    template <typename Node>
    bool do_intersect(const Point& p, const Node& node) const { return box_distance(p, node.bbox()) < m_squared; }
    template <typename Node>
    std::pair<bool, double> do_intersect_with_priority(const Point& p, const Node& node) const {
      const double d = box_distance(p, node.bbox());
      return {d < m_squared, -d};
    }
    Hit result() const { return {m_best.point, m_best.face, std::sqrt(m_squared)}; }

  private:
    static double box_distance(const Point& p, const CGAL::Bbox_3& b) {
      double d = 0.;
      for (int i = 0; i < 3; ++i) {
        const double below = b.min(i) - p[i], above = p[i] - b.max(i);
        if (below > 0.) d += below * below;
        else if (above > 0.) d += above * above;
      }
      return d;
    }
    Hit m_best;
    double m_squared;
    const Traits& m_traits;
  };

  Hit search(const Point& p, const Hit& start) const {
    Search s(start, m_tree.traits());
    m_tree.traversal_with_priority(p, s);
    return s.result();
  }
  Point nearest_on(const Point& p, Face f) const {
    const auto h = halfedge(f, m_mesh);
    return nearest_point_on_triangle(p, point(source(h, m_mesh)), point(target(h, m_mesh)), point(target(next(h, m_mesh), m_mesh)));
  }
  template <typename Vertex>
  Point point(Vertex v) const { return as_point(get(m_vpm, v)); }
  const TriangleMesh& m_mesh;
  VertexPointMap m_vpm;
  Tree m_tree;
};

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
