// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_SURFACE_DISTANCE_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_SURFACE_DISTANCE_H

#include <CGAL/Deformation_aware_quad_meshing/mesh_quality.h>

#include <CGAL/Deformation_aware_quad_meshing/internal/bounded_hausdorff.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/nearest_triangle.h>

#include <CGAL/Surface_mesh.h>

#include <array>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// \ingroup PkgDAQMRef
/// Distances between two triangulated surfaces A and B.
struct Surface_distance {
  double hausdorff = 0.;  ///< max(a_to_b, b_to_a)
  double a_to_b = 0.;     ///< one-sided Hausdorff distance from A to B
  double b_to_a = 0.;     ///< one-sided Hausdorff distance from B to A
  double mean = 0.;       ///< mean of the two one-sided mean distances
  double error_bound = 0.;  ///< absolute error bound of the three Hausdorff distances
};

/// \ingroup PkgDAQMRef
/// How `surface_distance()` measures.
///
/// Hausdorff distances are bounded-error ones, by the branch and bound of
/// CGAL's `Polygon_mesh_processing::bounded_error_Hausdorff_distance()` (Tang
/// et al. 2009) with one AABB tree per mesh (`internal::bounded_hausdorff.h`
/// says why not CGAL's call): each is within `error_bound` below the true
/// distance between the two triangle meshes.
/// Mean distances are area-weighted averages over about `samples` points on
/// each mesh (centroids of a regular subdivision of every triangle), each
/// measured to the other mesh through an AABB tree; deterministic.
struct Surface_distance_options {
  double error_bound = 1e-4;    ///< absolute error bound of the Hausdorff distances
  std::size_t samples = 20000;  ///< points sampled per mesh for the mean distances
};

namespace internal {

using Distance_mesh = CGAL::Surface_mesh<Distance_kernel::Point_3>;

/// Area-weighted mean distance of `from` to `to` by midpoint quadrature:
/// each triangle is cut into m x m similar sub-triangles (m from its share of
/// `samples`) and the distance is taken at their centroids, each query
/// starting from the last one's hit (from that of the triangle's first corner,
/// in `vertex_hits`). Not the vertex rule on the same subdivision, which
/// would reuse those hits: the corners of a deformed quad mesh lie on the
/// pose, so it underestimated the mean by 5-7 % at the default samples
/// (centroids: 1.3-2 %, against 80 000 samples; samba, cat, horse).
/// PMP's random sampling is not used here because it draws the point inside
/// each triangle from CGAL's global default generator, whatever the seed:
/// neither reproducible nor safe when poses run in parallel.
template <typename TriangleMesh, typename VertexPointMap, typename Nearest>
double mean_distance(const TriangleMesh& from, VertexPointMap vpm, const Nearest& to,
                     const std::vector<typename Nearest::Hit>& vertex_hits, std::size_t samples) {
  const auto vim = CGAL::get_initialized_vertex_index_map(from);
  // Two passes over the faces (the total area first) instead of arrays of
  // their corners, which cost page faults in every pose.
  std::array<Eigen::Vector3d, 3> t;
  std::size_t first_corner = 0;
  auto read = [&](auto f) {
    int k = 0;
    for (auto v : CGAL::vertices_around_face(halfedge(f, from), from)) {
      if (k == 3) break;
      if (k == 0) first_corner = get(vim, v);
      t[k++] = to_eigen(get(vpm, v));
    }
    return 0.5 * (t[1] - t[0]).cross(t[2] - t[0]).norm();
  };
  double total = 0.;
  for (auto f : faces(from)) total += read(f);
  if (!(total > 0.) || to.empty()) return 0.;
  double sum = 0.;
  for (auto f : faces(from)) {
    const double area = read(f);
    const int m = std::max(1, int(std::lround(std::sqrt(double(samples) * area / total))));
    const Eigen::Vector3d du = (t[1] - t[0]) / m, dv = (t[2] - t[0]) / m;
    typename Nearest::Hit hint = vertex_hits[first_corner];
    auto distance = [&](const Eigen::Vector3d& p) {
      hint = to.nearest(Distance_kernel::Point_3(p.x(), p.y(), p.z()), hint);
      return hint.distance;
    };
    double face_sum = 0.;
    for (int i = 0; i < m; ++i)
      for (int j = 0; i + j < m; ++j) {
        const Eigen::Vector3d corner = t[0] + double(i) * du + double(j) * dv;
        face_sum += distance(corner + (du + dv) / 3.);  // centroid of the upright sub-triangle
        if (i + j + 1 < m) face_sum += distance(corner + 2. * (du + dv) / 3.);  // the inverted one beside it
      }
    sum += area * face_sum / double(m * m);
  }
  return sum / total;
}

} // namespace internal

/// \ingroup PkgDAQMRef
/// Two-sided distances between triangle meshes `a` and `b` at the points of
/// `vpm_a` and `vpm_b` (see `Surface_distance_options`). With
/// `b_vertex_distances`, also the distance of every vertex of `b` (by its
/// vertex index) to `a`. Sequential: it is called once per pose, and poses
/// run in parallel.
///
/// \tparam TriangleMeshA, TriangleMeshB models of `FaceListGraph` whose faces are triangles
/// \tparam VertexPointMapA, VertexPointMapB readable vertex point maps on them
/// \param a, b the two meshes
/// \param vpm_a, vpm_b their points
/// \param o the error bound and the samples
/// \param b_vertex_distances if not null, receives the distance of every vertex of `b` to `a`
/// \return the one-sided and two-sided Hausdorff distances, the mean distance and the error bound
template <typename TriangleMeshA, typename VertexPointMapA, typename TriangleMeshB, typename VertexPointMapB>
Surface_distance surface_distance(const TriangleMeshA& a, VertexPointMapA vpm_a, const TriangleMeshB& b,
                                  VertexPointMapB vpm_b, const Surface_distance_options& o = {},
                                  std::vector<double>* b_vertex_distances = nullptr) {
  Surface_distance d;
  d.error_bound = o.error_bound;
  // One tree per mesh, shared by the Hausdorff distance and the mean.
  const internal::Nearest_triangle<TriangleMeshA, VertexPointMapA> tree_a(a, vpm_a);
  const internal::Nearest_triangle<TriangleMeshB, VertexPointMapB> tree_b(b, vpm_b);
  std::vector<typename internal::Nearest_triangle<TriangleMeshB, VertexPointMapB>::Hit> a_hits;
  std::vector<typename internal::Nearest_triangle<TriangleMeshA, VertexPointMapA>::Hit> b_hits;
  d.a_to_b = internal::bounded_one_sided_hausdorff(a, vpm_a, tree_b, o.error_bound, a_hits);
  d.b_to_a = internal::bounded_one_sided_hausdorff(b, vpm_b, tree_a, o.error_bound, b_hits);
  d.hausdorff = std::max(d.a_to_b, d.b_to_a);
  d.mean = 0.5 * (internal::mean_distance(a, vpm_a, tree_b, a_hits, o.samples) +
                  internal::mean_distance(b, vpm_b, tree_a, b_hits, o.samples));
  if (b_vertex_distances) {
    b_vertex_distances->resize(b_hits.size());
    for (std::size_t v = 0; v < b_hits.size(); ++v) (*b_vertex_distances)[v] = b_hits[v].distance;
  }
  return d;
}

/// \ingroup PkgDAQMRef
/// `surface_distance()` for meshes with their own points.
/// \tparam TriangleMeshA, TriangleMeshB models of `FaceListGraph` whose faces are triangles
/// \param a, b the two meshes
/// \param o the error bound and the samples
/// \return as the overload with point maps
template <typename TriangleMeshA, typename TriangleMeshB>
Surface_distance surface_distance(const TriangleMeshA& a, const TriangleMeshB& b, const Surface_distance_options& o = {}) {
  return surface_distance(a, get(CGAL::vertex_point, a), b, get(CGAL::vertex_point, b), o);
}

/// \ingroup PkgDAQMRef
/// A triangle mesh of the faces of `mesh` at `points` (indexed by the vertex
/// index map): quads split along their shorter diagonal, larger faces fanned
/// from their first vertex. A triangle that would make the result
/// non-manifold gets its own copies of its vertices: distances are unchanged.
/// \tparam PolygonMesh a model of `FaceListGraph`
/// \tparam Point a point type with `x()`, `y()`, `z()`
/// \param mesh the polygon mesh
/// \param points its points, by vertex index
/// \return the triangle mesh, as a `CGAL::Surface_mesh` of exact-predicates points
template <typename PolygonMesh, typename Point>
internal::Distance_mesh triangulate_along_shorter_diagonals(const PolygonMesh& mesh, const std::vector<Point>& points) {
  using Mesh = internal::Distance_mesh;
  Mesh t;
  auto to_point = [](const Point& p) {
    return Mesh::Point(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  };
  for (const auto& p : points) t.add_vertex(to_point(p));
  auto vim = CGAL::get_initialized_vertex_index_map(mesh);
  auto add = [&](Mesh::Vertex_index a, Mesh::Vertex_index b, Mesh::Vertex_index c) {
    if (t.add_face(a, b, c) != Mesh::null_face()) return;
    t.add_face(t.add_vertex(t.point(a)), t.add_vertex(t.point(b)), t.add_vertex(t.point(c)));
  };
  std::vector<Mesh::Vertex_index> f_vertices;
  for (auto f : faces(mesh)) {
    f_vertices.clear();
    for (auto v : CGAL::vertices_around_face(halfedge(f, mesh), mesh))
      f_vertices.push_back(Mesh::Vertex_index(Mesh::size_type(get(vim, v))));
    const auto& q = f_vertices;
    if (q.size() == 4) {
      if (CGAL::squared_distance(t.point(q[0]), t.point(q[2])) <= CGAL::squared_distance(t.point(q[1]), t.point(q[3]))) {
        add(q[0], q[1], q[2]);
        add(q[0], q[2], q[3]);
      } else {
        add(q[1], q[2], q[3]);
        add(q[1], q[3], q[0]);
      }
    } else {
      for (std::size_t k = 1; k + 1 < q.size(); ++k) add(q[0], q[k], q[k + 1]);
    }
  }
  return t;
}

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
