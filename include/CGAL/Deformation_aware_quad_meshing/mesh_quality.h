// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_MESH_QUALITY_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_MESH_QUALITY_H

#include <CGAL/Deformation_aware_quad_meshing/internal/triangle_domain.h>

#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/number_type_config.h>  // CGAL_PI

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <limits>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// \ingroup PkgDAQMRef
/// What a user of a quad mesher counts first.
///
/// Irregular vertices: interior vertices of valence other than 4, boundary
/// vertices of valence other than 3, except boundary corners (valence 2),
/// which are regular. A halfedge graph cannot hold a non-manifold edge, so
/// `non_manifold_edges` is 0 for any mesh that loaded; pinched (non-manifold)
/// vertices are counted.
struct Mesh_element_counts {
  std::size_t faces = 0;                  ///< all faces
  std::size_t quads = 0;                  ///< faces of degree 4
  std::size_t triangles = 0;              ///< faces of degree 3
  std::size_t other_faces = 0;            ///< faces of any other degree
  std::size_t vertices = 0;               ///< vertices
  std::size_t edges = 0;                  ///< edges
  std::size_t irregular_vertices = 0;     ///< as defined above
  std::size_t boundary_edges = 0;         ///< edges with a face on one side only
  std::size_t non_manifold_edges = 0;     ///< edges with more than two faces (0 for a halfedge graph)
  std::size_t non_manifold_vertices = 0;  ///< pinched vertices
  long euler_characteristic = 0;          ///< vertices - edges + faces
};

/// \ingroup PkgDAQMRef
/// Counts the elements of `mesh` as `Mesh_element_counts` defines them.
/// \tparam PolygonMesh a model of `FaceListGraph`
/// \param mesh the mesh
/// \return its counts
template <typename PolygonMesh>
Mesh_element_counts count_mesh_elements(const PolygonMesh& mesh) {
  Mesh_element_counts c;
  for (auto f : faces(mesh)) {
    const std::size_t d = degree(f, mesh);
    ++c.faces;
    c.quads += d == 4;
    c.triangles += d == 3;
    c.other_faces += d != 3 && d != 4;
  }
  for (auto e : edges(mesh)) {
    ++c.edges;
    c.boundary_edges += is_border(e, mesh);
  }
  for (auto v : vertices(mesh)) {
    ++c.vertices;
    const std::size_t d = degree(v, mesh);
    const bool on_boundary = is_border(v, mesh) != boost::none;
    c.irregular_vertices += on_boundary ? (d != 3 && d != 2) : d != 4;
  }
  std::vector<typename boost::graph_traits<PolygonMesh>::halfedge_descriptor> pinched;
  CGAL::Polygon_mesh_processing::non_manifold_vertices(mesh, std::back_inserter(pinched));
  c.non_manifold_vertices = pinched.size();
  c.euler_characteristic = long(c.vertices) - long(c.edges) + long(c.faces);
  return c;
}

/// \ingroup PkgDAQMRef
/// Shape of the quads of a mesh in one embedding. Faces that are not quads
/// are not measured (`quads` says how many were).
///
/// Corner angles are the angles between the two edges at each quad corner.
/// The scaled Jacobian of a quad is the smallest, over its four corners, of
/// (e_next x e_prev) . n / (|e_next| |e_prev|) with n the unit normal of the
/// quad's diagonals: 1 for a rectangle, 0 for a degenerate corner, negative
/// for a concave or folded one. A corner with a zero-length edge counts as
/// angle 0 and scaled Jacobian 0.
struct Quad_shape_statistics {
  std::size_t quads = 0;                        ///< quads measured
  double corner_angle_deviation_mean_deg = 0.;  ///< mean of |angle - 90 deg| over corners
  double corner_angle_deviation_p95_deg = 0.;   ///< 95th percentile of |angle - 90 deg|
  double min_angle_deg = 0.;        ///< smallest corner angle
  double max_angle_deg = 0.;        ///< largest corner angle
  double scaled_jacobian_min = 0.;  ///< smallest scaled Jacobian over quads
  double scaled_jacobian_p5 = 0.;   ///< its 5th percentile over quads
  std::size_t folded_quads = 0;     ///< quads with a scaled Jacobian of 0 or less (concave, folded or degenerate)
  std::size_t poor_quads = 0;       ///< quads with a scaled Jacobian below 0.2 (the folded ones included)
  /// The quads of the smallest scaled Jacobians, worst first (at most 32):
  /// indices in the mesh's face order, counting its quads only.
  std::vector<std::size_t> worst_quads;
};

namespace internal {

/// Lower percentile by rank (nearest rank), reorders `values`.
inline double percentile(std::vector<double>& values, double fraction) {
  if (values.empty()) return 0.;
  const std::size_t k = std::min(values.size() - 1, std::size_t(std::floor(fraction * double(values.size() - 1) + 0.5)));
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
  return values[k];
}

} // namespace internal

/// \ingroup PkgDAQMRef
/// Corner angles and scaled Jacobians of the quads of `mesh` at the points of `vpm`.
/// \tparam PolygonMesh a model of `FaceListGraph`
/// \tparam VertexPointMap a readable vertex point map on `PolygonMesh`
/// \param mesh the mesh
/// \param vpm its points
/// \return the statistics, over its quads only
template <typename PolygonMesh, typename VertexPointMap>
Quad_shape_statistics quad_shape_statistics(const PolygonMesh& mesh, VertexPointMap vpm) {
  constexpr double degrees = 180. / CGAL_PI;
  Quad_shape_statistics s;
  std::vector<double> deviation, jacobian;
  double min_angle = std::numeric_limits<double>::infinity(), max_angle = 0.;
  for (auto f : faces(mesh)) {
    if (degree(f, mesh) != 4) continue;
    Eigen::Vector3d p[4];
    int k = 0;
    for (auto v : CGAL::vertices_around_face(halfedge(f, mesh), mesh)) p[k++] = internal::to_eigen(get(vpm, v));
    Eigen::Vector3d n = (p[2] - p[0]).cross(p[3] - p[1]);
    if (n.norm() > 0.) n.normalize();
    double quad_jacobian = std::numeric_limits<double>::infinity();
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d to_next = p[(c + 1) % 4] - p[c], to_prev = p[(c + 3) % 4] - p[c];
      const double l = to_next.norm() * to_prev.norm();
      double angle = 0., corner_jacobian = 0.;
      if (l > 0.) {
        angle = std::atan2(to_next.cross(to_prev).norm(), to_next.dot(to_prev)) * degrees;
        corner_jacobian = to_next.cross(to_prev).dot(n) / l;
      }
      deviation.push_back(std::abs(angle - 90.));
      min_angle = std::min(min_angle, angle);
      max_angle = std::max(max_angle, angle);
      quad_jacobian = std::min(quad_jacobian, corner_jacobian);
    }
    jacobian.push_back(quad_jacobian);
  }
  s.quads = jacobian.size();
  if (!s.quads) return s;
  double sum = 0.;
  for (double d : deviation) sum += d;
  s.corner_angle_deviation_mean_deg = sum / double(deviation.size());
  s.corner_angle_deviation_p95_deg = internal::percentile(deviation, 0.95);
  s.min_angle_deg = min_angle;
  s.max_angle_deg = max_angle;
  std::vector<std::size_t> order(jacobian.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const std::size_t listed = std::min<std::size_t>(32, order.size());
  std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(listed), order.end(), [&](std::size_t a, std::size_t b) {
    return jacobian[a] != jacobian[b] ? jacobian[a] < jacobian[b] : a < b;
  });
  s.worst_quads.assign(order.begin(), order.begin() + std::ptrdiff_t(listed));
  s.folded_quads = std::size_t(std::count_if(jacobian.begin(), jacobian.end(), [](double j) { return j <= 0.; }));
  s.poor_quads = std::size_t(std::count_if(jacobian.begin(), jacobian.end(), [](double j) { return j < 0.2; }));
  s.scaled_jacobian_min = jacobian[order.front()];
  s.scaled_jacobian_p5 = internal::percentile(jacobian, 0.05);
  return s;
}

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
