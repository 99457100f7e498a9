// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_NEAREST_TRIANGLE_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_NEAREST_TRIANGLE_H

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/boost/graph/helpers.h>

#include <boost/graph/graph_traits.hpp>

#include <cmath>

namespace CGAL {
namespace Deformation_aware_quad_meshing {
namespace internal {

using Distance_kernel = CGAL::Epick;

/// The triangles of a mesh in a CGAL AABB tree, for nearest-point queries
/// that start from a hint: a point's nearest triangle is usually next to that
/// of a point beside it, and a query that starts there visits few boxes.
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
    m_tree.accelerate_distance_queries();
  }
  bool empty() const { return m_tree.empty(); }
  Hit nearest(const Point& p) const { return hit(p, m_tree.closest_point_and_primitive(p)); }
  Hit nearest(const Point& p, const Hit& hint) const {
    return hit(p, m_tree.closest_point_and_primitive(p, std::make_pair(hint.point, hint.face)));
  }
  /// Any point type with x(), y(), z() as a query point.
  template <typename AnyPoint>
  static Point as_point(const AnyPoint& q) {
    return {CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z())};
  }
  /// Distance from p to one triangle of the mesh.
  double distance_to(const Point& p, Face f) const {
    const auto h = halfedge(f, m_mesh);
    const Distance_kernel::Triangle_3 t(point(source(h, m_mesh)), point(target(h, m_mesh)), point(target(next(h, m_mesh), m_mesh)));
    return std::sqrt(CGAL::squared_distance(p, t));
  }

private:
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<TriangleMesh, VertexPointMap>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Distance_kernel, Primitive>>;
  template <typename Vertex>
  Point point(Vertex v) const { return as_point(get(m_vpm, v)); }
  template <typename PointAndFace>
  static Hit hit(const Point& p, const PointAndFace& r) {
    return {r.first, r.second, std::sqrt(CGAL::squared_distance(p, r.first))};
  }
  const TriangleMesh& m_mesh;
  VertexPointMap m_vpm;
  Tree m_tree;
};

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
