// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_TRIANGLE_DOMAIN_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_TRIANGLE_DOMAIN_H

#include <CGAL/Deformation_aware_quad_meshing/tangent_tensor.h>
#include <CGAL/Deformation_aware_quad_meshing/pose_set.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/properties.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <array>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {
namespace internal {

/// Relative threshold below which a triangle counts as degenerate:
/// 2*area < eps * |ab| * |ac|, i.e. its smallest angle at a is below eps radians.
constexpr double degenerate_sine = 1e-10;

/// Unit normal of the triangle with edges u, w; zero when it is degenerate.
inline Eigen::Vector3d face_unit_normal(const Eigen::Vector3d& u, const Eigen::Vector3d& w) {
  const Eigen::Vector3d c = u.cross(w);
  const double s2 = c.squaredNorm();
  // One square root per face: this runs for every face of every pose.
  if (!(s2 > degenerate_sine * degenerate_sine * u.squaredNorm() * w.squaredNorm()) || !std::isfinite(s2))
    return Eigen::Vector3d::Zero();
  return c * (1. / std::sqrt(s2));
}

template <typename P>
inline Eigen::Vector3d to_eigen(const P& p) {
  return {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
}

/// Reference-pose data of a triangle mesh in flat arrays, without its
/// descriptors: the inner loops run on this. The fields' domain and the
/// surface the quads are projected onto share one when the reference is not
/// refined (at 844k triangles a second copy was 186 MB).
struct Triangle_geometry {
  std::vector<std::array<std::uint32_t, 3>> triangles;
  // Across edge k (opposite vertex k+2), -1 on boundary. 32 bits, as every
  // face index here (check_index_range): 10 MB less at 844k triangles.
  std::vector<std::array<std::int32_t, 3>> face_neighbours;
  std::vector<Eigen::Vector3d> reference_points;
  /// Reference face frame of face f, e1 along edge ab.
  Tangent_frame frame(std::size_t f) const {
    Tangent_frame t;
    t.e1 = frame_axes[f][0];
    t.n = frame_axes[f][1];
    t.e2 = t.n.cross(t.e1);
    return t;
  }
  const Eigen::Vector3d& frame_normal(std::size_t f) const { return frame_axes[f][1]; }
  /// Centroid of face f on pose 0.
  Eigen::Vector3d centroid(std::size_t f) const {
    const auto& t = triangles[f];
    return (reference_points[t[0]] + reference_points[t[1]] + reference_points[t[2]]) / 3.;
  }
  std::vector<Eigen::Matrix2d> edge_inverse;  // [b-a c-a]^{-1} in the face frame (for the Jacobians only)
  std::vector<double> areas;
  std::vector<char> degenerate;           // reference face degenerate
  std::vector<char> orientable;           // its normal agrees with its vertex normals in pose 0 (flip test applies)
  std::vector<Eigen::Vector3d> unit_normals;  // reference face normals (0 if degenerate)
  /// Edges whose two face normals have a smaller cosine are creases, which the
  /// fields follow and the extraction keeps like boundaries (-2: none).
  double crease_cosine = -2.;

  /// Edge k of face f is a boundary edge or a crease. A crease is reported
  /// from one of its two faces only, so that every edge counts once.
  bool is_feature_edge(std::size_t f, int k) const { return is_feature_edge(f, k, crease_cosine); }
  /// The same with creases at normal cosines below `cosine`.
  bool is_feature_edge(std::size_t f, int k, double cosine) const {
    const std::int32_t g = face_neighbours[f][k];
    if (g < 0) return true;
    return std::int64_t(f) < g && !degenerate[f] && !degenerate[std::size_t(g)] &&
           unit_normals[f].dot(unit_normals[std::size_t(g)]) < cosine;
  }
  std::vector<Eigen::Vector3d> vertex_normals;
  std::vector<std::size_t> vertex_face_offsets;  // CSR: faces incident to each vertex
  std::vector<std::uint32_t> vertex_faces;
  double mesh_scale = 1.;                 // bounding-box diagonal of pose 0
  std::size_t number_of_degenerate = 0;

  // (e1, n) of each face frame: every frame is made with e2 = n x e1
  // (Tangent_frame::from_normal_and_tangent), so frame() rebuilds the same
  // numbers from two thirds of the memory (20 MB less at 844k triangles).
  std::vector<std::array<Eigen::Vector3d, 2>> frame_axes;

  std::size_t number_of_faces() const { return triangles.size(); }
  std::size_t number_of_vertices() const { return reference_points.size(); }

  Triangle_geometry() = default;
  /// From an oriented manifold triangle soup (a mesh's own triangles, or their
  /// refinement): the neighbour across edge (a, b) is the face with edge (b, a).
  Triangle_geometry(std::vector<Eigen::Vector3d> points, std::vector<std::array<std::uint32_t, 3>> soup)
      : triangles(std::move(soup)), reference_points(std::move(points)) {
    check_index_range(reference_points.size(), triangles.size());
    build_vertex_faces();  // the neighbour search below walks them
    face_neighbours.assign(triangles.size(), {-1, -1, -1});
    for (std::size_t f = 0; f < triangles.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = triangles[f][k], b = triangles[f][(k + 1) % 3];
        for (std::size_t i = vertex_face_offsets[b]; i < vertex_face_offsets[b + 1]; ++i) {
          const std::uint32_t g = vertex_faces[i];
          const auto& t = triangles[g];
          const int j = t[0] == b ? 0 : t[1] == b ? 1 : 2;
          if (g != f && t[(j + 1) % 3] == a) { face_neighbours[f][k] = std::int32_t(g); break; }
        }
      }
    build_geometry();
  }

  /// The boundary edge after (or before) boundary edge k of face f along its
  /// loop: the one leaving (entering) the vertex it enters (leaves).
  bool next_boundary_edge(std::uint32_t f, int k, bool forward, std::uint32_t& g, int& j) const {
    const auto& t = triangles[f];
    const std::uint32_t v = forward ? t[(k + 1) % 3] : t[k];
    for (std::size_t i = vertex_face_offsets[v]; i < vertex_face_offsets[v + 1]; ++i) {
      g = vertex_faces[i];
      for (j = 0; j < 3; ++j)
        if (face_neighbours[g][j] < 0 && triangles[g][forward ? j : (j + 1) % 3] == v && !(g == f && j == k))
          return true;
    }
    return false;
  }

  /// Triangle edge vectors (b - a, c - a) in the given positions.
  template <typename Positions>
  void edges(const Positions& p, std::size_t f, Eigen::Vector3d& u, Eigen::Vector3d& w) const {
    const auto& t = triangles[f];
    u = p[t[1]] - p[t[0]];
    w = p[t[2]] - p[t[0]];
  }

protected:
  static void check_index_range(std::size_t vertices, std::size_t faces) {
    if (vertices >= (std::size_t(1) << 31) || faces >= (std::size_t(1) << 31))
      throw Input_error("the mesh has " + std::to_string(vertices) + " vertices and " + std::to_string(faces) +
                        " faces: at most 2^31 - 1 of each are supported (32-bit indices)");
  }

  /// Scale, frames and orientability from the triangles and the points.
  void build_geometry() {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (const auto& p : reference_points) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
    mesh_scale = reference_points.empty() ? 1. : std::max((hi - lo).norm(), 1e-300);
    build_frames();
    build_orientability();
  }

  void build_vertex_faces() {
    vertex_face_offsets.assign(reference_points.size() + 1, 0);
    for (const auto& t : triangles) for (int k = 0; k < 3; ++k) ++vertex_face_offsets[t[k] + 1];
    for (std::size_t v = 0; v < reference_points.size(); ++v) vertex_face_offsets[v + 1] += vertex_face_offsets[v];
    vertex_faces.resize(vertex_face_offsets.back());
    std::vector<std::size_t> fill(vertex_face_offsets.begin(), vertex_face_offsets.end() - 1);
    for (std::size_t f = 0; f < triangles.size(); ++f)
      for (int k = 0; k < 3; ++k) vertex_faces[fill[triangles[f][k]]++] = std::uint32_t(f);
  }

private:
  void build_frames() {
    const std::size_t nf = triangles.size();
    frame_axes.assign(nf, {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()});
    edge_inverse.resize(nf);
    areas.resize(nf);
    degenerate.assign(nf, 0);
    unit_normals.assign(nf, Eigen::Vector3d::Zero());
    vertex_normals.assign(reference_points.size(), Eigen::Vector3d::Zero());
    for (std::size_t f = 0; f < nf; ++f) {
      Eigen::Vector3d u, w;
      edges(reference_points, f, u, w);
      const Eigen::Vector3d c = u.cross(w);
      areas[f] = 0.5 * c.norm();
      if (!(c.norm() > degenerate_sine * u.norm() * w.norm()) || u.norm() == 0.) {
        degenerate[f] = 1;
        ++number_of_degenerate;
        continue;
      }
      unit_normals[f] = c.normalized();
      const Tangent_frame frame = Tangent_frame::from_normal_and_tangent(unit_normals[f], u);
      frame_axes[f] = {frame.e1, frame.n};
      Eigen::Matrix2d E;
      E << frame.local(u), frame.local(w);
      edge_inverse[f] = E.inverse();
      // Mean of unit normals, as for the poses (Pose_geometry), so both sides agree.
      for (int k = 0; k < 3; ++k) vertex_normals[triangles[f][k]] += unit_normals[f];
    }
    for (std::size_t f = 0; f < nf; ++f) {
      if (!degenerate[f]) continue;
      // A degenerate face has no plane of its own: borrow the vertex normals so
      // that its (unused) frame is still well defined for output.
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) n += vertex_normals[triangles[f][k]];
      if (n.squaredNorm() == 0.) n = Eigen::Vector3d::UnitZ();
      Eigen::Vector3d u, w;
      edges(reference_points, f, u, w);
      const Tangent_frame frame = Tangent_frame::from_normal_and_tangent(n, u.squaredNorm() > w.squaredNorm() ? u : w);
      frame_axes[f] = {frame.e1, frame.n};
    }
    for (auto& n : vertex_normals)
      n = n.squaredNorm() > 0. ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
  }

  // The flip test of a pose compares face normals with the mean of the
  // incident unit normals at the face's vertices; faces that fail it already in
  // pose 0 (razor-thin features) are exempt.
  void build_orientability() {
    std::vector<Eigen::Vector3d> mean(reference_points.size(), Eigen::Vector3d::Zero());
    for (std::size_t f = 0; f < triangles.size(); ++f)
      for (int k = 0; k < 3; ++k) mean[triangles[f][k]] += unit_normals[f];
    orientable.assign(triangles.size(), 0);
    for (std::size_t f = 0; f < triangles.size(); ++f) {
      const auto& t = triangles[f];
      const Eigen::Vector3d s = mean[t[0]].normalized() + mean[t[1]].normalized() + mean[t[2]].normalized();
      orientable[f] = !degenerate[f] && unit_normals[f].dot(s) > 0.;
    }
  }
};

// BGL's vertices(g) and faces(g), found by argument-dependent lookup as CGAL
// calls them (a qualified CGAL::faces(g) sees only the overloads declared
// before this header, so a Polyhedron_3 included later would not be a
// FaceGraph here), for Triangle_domain, whose members of those names hide them.
template <typename Graph>
auto graph_vertices(const Graph& g) { return vertices(g); }
template <typename Graph>
auto graph_faces(const Graph& g) { return faces(g); }

/// `Triangle_geometry` with the mesh's descriptors, which the public API
/// translates at the ends.
template <typename TriangleMesh>
struct Triangle_domain : Triangle_geometry {
  using vertex_descriptor = typename boost::graph_traits<TriangleMesh>::vertex_descriptor;
  using face_descriptor = typename boost::graph_traits<TriangleMesh>::face_descriptor;

  std::vector<vertex_descriptor> vertices;
  std::vector<face_descriptor> faces;

  template <typename VertexPointMap>
  Triangle_domain(const TriangleMesh& mesh, VertexPointMap vpm) {
    auto vim = CGAL::get_initialized_vertex_index_map(mesh);
    for (auto v : graph_vertices(mesh)) vertices.push_back(v);
    reference_points.resize(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) reference_points[get(vim, vertices[i])] = to_eigen(get(vpm, vertices[i]));
    auto fim = CGAL::get_initialized_face_index_map(mesh);
    check_index_range(vertices.size(), num_faces(mesh));
    faces.resize(num_faces(mesh));
    triangles.resize(faces.size());
    for (auto f : graph_faces(mesh)) {
      const std::size_t fi = get(fim, f);
      faces[fi] = f;
      auto h = halfedge(f, mesh);
      if (next(next(next(h, mesh), mesh), mesh) != h)
        throw Input_error("face " + std::to_string(fi) + " is not a triangle: the metric stage needs a triangle mesh");
      for (int k = 0; k < 3; ++k, h = next(h, mesh))
        triangles[fi][k] = std::uint32_t(get(vim, source(h, mesh)));
    }
    face_neighbours.resize(faces.size());
    for (auto f : graph_faces(mesh)) {
      const std::size_t fi = get(fim, f);
      auto h = halfedge(f, mesh);
      for (int k = 0; k < 3; ++k, h = next(h, mesh)) {
        auto g = face(opposite(h, mesh), mesh);
        face_neighbours[fi][k] = g == boost::graph_traits<TriangleMesh>::null_face() ? -1 : std::int32_t(get(fim, g));
      }
    }
    build_vertex_faces();
    build_geometry();
  }

  /// For index-based meshes (`Surface_mesh`): descriptor i is element i.
  explicit Triangle_domain(Triangle_geometry&& g) : Triangle_geometry(std::move(g)) {
    vertices.reserve(number_of_vertices());
    for (std::size_t v = 0; v < number_of_vertices(); ++v) vertices.push_back(vertex_descriptor(v));
    faces.reserve(number_of_faces());
    for (std::size_t f = 0; f < number_of_faces(); ++f) faces.push_back(face_descriptor(f));
  }
};

/// Integral of sqrt(det g) dA over the non-degenerate faces: the g-area of a
/// face map of world tangent tensors.
template <typename Domain, typename FaceMetricMap>
double g_area(const Domain& d, FaceMetricMap face_metric_map) {
  double sum = 0.;
  for (std::size_t f = 0; f < d.number_of_faces(); ++f) {
    if (d.degenerate[f]) continue;
    const double det = d.frame(f).local(Eigen::Matrix3d(get(face_metric_map, d.faces[f]))).determinant();
    sum += d.areas[f] * std::sqrt(std::max(det, 0.));
  }
  return sum;
}

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
