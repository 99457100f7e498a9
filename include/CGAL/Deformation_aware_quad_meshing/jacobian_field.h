// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_JACOBIAN_FIELD_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_JACOBIAN_FIELD_H

#include <CGAL/Deformation_aware_quad_meshing/internal/parallel.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/triangle_domain.h>
#include <CGAL/Deformation_aware_quad_meshing/parameters.h>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// The tangent frame used at a vertex of normal n: e1 is the projection of
/// the world axis least aligned with n, so the frame is a function of n alone.
inline Tangent_frame vertex_tangent_frame(const Eigen::Vector3d& n) {
  return Tangent_frame::from_normal_and_tangent(n, Tangent_frame::any_orthogonal(n));
}

/// \ingroup PkgDAQMRef
/// What the metric stage makes of one face in one pose.
enum class Face_pose_status : unsigned char {
  valid,                 ///< contributes to the combined metric
  degenerate_reference,  ///< zero-area in pose 0: no Jacobian; its metric is filled from neighbours
  degenerate,            ///< zero-area in this pose: this pose's contribution is skipped
  flipped                ///< folded over its neighbours in this pose (det J <= 0): contribution skipped
};

namespace internal {

/// One pose's geometry in flat arrays, and the per-face Jacobian J_0i of
/// section 4.2 between the reference face frame and the pose face frame.
template <typename Domain>
class Pose_geometry {
public:
  explicit Pose_geometry(const Domain& d) : m_d(d) {}

  template <typename VertexPointMap>
  void load(VertexPointMap vpm, int threads) {
    m_points.resize(m_d.number_of_vertices());
    parallel_for_each_index(m_d.vertices.size(), threads, [&](std::size_t i) { m_points[i] = to_eigen(get(vpm, m_d.vertices[i])); });
    load_normals(threads);
  }
  /// Positions indexed like `Domain::reference_points`.
  void load_positions(std::vector<Eigen::Vector3d> points, int threads) {
    m_points = std::move(points);
    load_normals(threads);
  }

  const std::vector<Eigen::Vector3d>& points() const { return m_points; }
  const Eigen::Vector3d& unit_normal(std::size_t f) const { return m_normals[f]; }

  /// Unit vertex normals of the pose: the mean of the incident faces' unit normals.
  const std::vector<Eigen::Vector3d>& vertex_normals() const { return m_vertex_normals; }

  /// Degenerate: zero area. Flipped: det J_0i <= 0 when the pose frame is
  /// oriented by the smooth surface, i.e. the face normal opposes the sum of
  /// its vertex normals, although it did not in pose 0. Each face carries its
  /// own normal, so comparing with neighbouring faces alone would miss a
  /// vertex pushed through its ring (all faces of the star fold together).
  Face_pose_status status(std::size_t f) const {
    if (m_d.degenerate[f]) return Face_pose_status::degenerate_reference;
    if (m_normals[f].squaredNorm() == 0.) return Face_pose_status::degenerate;
    const auto& t = m_d.triangles[f];
    const Eigen::Vector3d smooth = m_vertex_normals[t[0]] + m_vertex_normals[t[1]] + m_vertex_normals[t[2]];
    if (!(m_normals[f].dot(smooth) > 0.) && m_d.orientable[f]) return Face_pose_status::flipped;
    return Face_pose_status::valid;
  }

  /// Pose face frame (e1 along edge ab) and J_0i, mapping reference-frame
  /// tangent coordinates to pose-frame tangent coordinates.
  void jacobian(std::size_t f, Tangent_frame& frame, Eigen::Matrix2d& J) const {
    Eigen::Vector3d u, w;
    m_d.edges(m_points, f, u, w);
    frame = Tangent_frame::from_normal_and_tangent(m_normals[f], u);
    Eigen::Matrix2d Q;
    Q << frame.local(u), frame.local(w);
    J = Q * m_d.edge_inverse[f];
  }
  /// Gram matrix of the pose edges pulled back: J^T J without any pose frame.
  Tangent_tensor euclidean_pullback(std::size_t f) const {
    Eigen::Vector3d u, w;
    m_d.edges(m_points, f, u, w);
    const Eigen::Matrix2d& Ei = m_d.edge_inverse[f];
    const double a = u.dot(u), b = u.dot(w), c = w.dot(w);
    // Ei^T [a b; b c] Ei
    const double m00 = a * Ei(0, 0) + b * Ei(1, 0), m01 = a * Ei(0, 1) + b * Ei(1, 1);
    const double m10 = b * Ei(0, 0) + c * Ei(1, 0), m11 = b * Ei(0, 1) + c * Ei(1, 1);
    return {Ei(0, 0) * m00 + Ei(1, 0) * m10, Ei(0, 0) * m01 + Ei(1, 0) * m11, Ei(0, 1) * m01 + Ei(1, 1) * m11};
  }

private:
  void load_normals(int threads) {
    m_normals.resize(m_d.number_of_faces());
    parallel_for_each_index(m_d.number_of_faces(), threads, [&](std::size_t f) {
      Eigen::Vector3d u, w;
      m_d.edges(m_points, f, u, w);
      m_normals[f] = face_unit_normal(u, w);
    });
    m_vertex_normals.resize(m_d.number_of_vertices());
    parallel_for_each_index(m_d.number_of_vertices(), threads, [&](std::size_t v) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      for (std::size_t k = m_d.vertex_face_offsets[v]; k < m_d.vertex_face_offsets[v + 1]; ++k) n += m_normals[m_d.vertex_faces[k]];
      const double s = n.norm();
      m_vertex_normals[v] = s > 0. ? Eigen::Vector3d(n / s) : Eigen::Vector3d::Zero();
    });
  }

  const Domain& m_d;
  std::vector<Eigen::Vector3d> m_points;
  std::vector<Eigen::Vector3d> m_normals, m_vertex_normals;
};

} // namespace internal

/// Counts of the face statuses of one pose.
struct Pose_face_counts {
  std::size_t valid = 0;                 ///< faces with an invertible Jacobian
  std::size_t degenerate_reference = 0;  ///< faces degenerate in pose 0
  std::size_t degenerate = 0;            ///< faces degenerate in this pose
  std::size_t flipped = 0;               ///< faces whose orientation flips in this pose
  /// Counts one face of status `s`.
  void add(Face_pose_status s) {
    switch (s) {
      case Face_pose_status::valid: ++valid; break;
      case Face_pose_status::degenerate_reference: ++degenerate_reference; break;
      case Face_pose_status::degenerate: ++degenerate; break;
      case Face_pose_status::flipped: ++flipped; break;
    }
  }
};

/// \ingroup PkgDAQMRef
/// Per-face Jacobians J_0i (section 4.2) of the map from the reference pose
/// (the mesh's `vertex_point_map`) to the pose `pose_point_map`, as 2x2
/// matrices between orthonormal face frames (`reference_face_frames()` in pose
/// 0, the same rule in the pose). Faces that are not `valid` get a zero Jacobian.
///
/// \tparam TriangleMesh a model of `FaceListGraph` whose faces are triangles
/// \tparam PosePointMap a readable vertex point map on `TriangleMesh`
/// \tparam FaceJacobianMap a writable property map, face -> `Eigen::Matrix2d`
/// \tparam FaceStatusMap a writable property map, face -> `Face_pose_status`
/// \tparam NamedParameters a sequence of named parameters
/// \param mesh the reference mesh (pose 0)
/// \param pose_point_map the points of the pose
/// \param jacobian_map receives J_0i of every face
/// \param status_map receives the status of every face in the pose
/// \param np optional: `vertex_point_map` (pose 0's points, default the mesh's) and `number_of_threads` (0 = all cores)
/// \return the faces of each status
template <typename TriangleMesh, typename PosePointMap, typename FaceJacobianMap, typename FaceStatusMap,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
Pose_face_counts face_jacobians(const TriangleMesh& mesh, PosePointMap pose_point_map, FaceJacobianMap jacobian_map,
                                FaceStatusMap status_map, const NamedParameters& np = CGAL::parameters::default_values()) {
  auto vpm = internal::reference_point_map(mesh, np);
  const int threads = internal::choose(np, internal_np::number_of_threads_t{}, 0);
  internal::Triangle_domain<TriangleMesh> domain(mesh, vpm);
  internal::Pose_geometry<internal::Triangle_domain<TriangleMesh>> pose(domain);
  internal::with_threads(threads, [&] { pose.load(pose_point_map, threads); });
  Pose_face_counts counts;
  for (std::size_t f = 0; f < domain.number_of_faces(); ++f) {
    const Face_pose_status s = pose.status(f);
    counts.add(s);
    put(status_map, domain.faces[f], s);
    Tangent_frame frame;
    Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
    if (s == Face_pose_status::valid) pose.jacobian(f, frame, J);
    put(jacobian_map, domain.faces[f], J);
  }
  return counts;
}

/// \ingroup PkgDAQMRef
/// Per-vertex Jacobians (section 4.2): the Jacobians of the valid incident
/// faces, each carried from its face planes to the vertex planes (rotation
/// about n_t x n_v, in pose 0 and in the pose), averaged with area weights.
/// The vertex frames are those of `vertex_tangent_frame()` on both sides.
///
/// \tparam TriangleMesh a model of `FaceListGraph` whose faces are triangles
/// \tparam PosePointMap a readable vertex point map on `TriangleMesh`
/// \tparam VertexJacobianMap a writable property map, vertex -> `Eigen::Matrix2d`
/// \tparam NamedParameters a sequence of named parameters
/// \param mesh the reference mesh (pose 0)
/// \param pose_point_map the points of the pose
/// \param jacobian_map receives the Jacobian of every vertex (zero where no incident face is valid)
/// \param np optional: `vertex_point_map` (pose 0's points, default the mesh's) and `number_of_threads` (0 = all cores)
template <typename TriangleMesh, typename PosePointMap, typename VertexJacobianMap,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
void vertex_jacobians(const TriangleMesh& mesh, PosePointMap pose_point_map, VertexJacobianMap jacobian_map,
                      const NamedParameters& np = CGAL::parameters::default_values()) {
  auto vpm = internal::reference_point_map(mesh, np);
  const int threads = internal::choose(np, internal_np::number_of_threads_t{}, 0);
  using Domain = internal::Triangle_domain<TriangleMesh>;
  Domain domain(mesh, vpm);
  internal::Pose_geometry<Domain> pose(domain);
  internal::with_threads(threads, [&] { pose.load(pose_point_map, threads); });
  const std::size_t nv = domain.number_of_vertices();
  std::vector<Eigen::Matrix3d> sum(nv, Eigen::Matrix3d::Zero());
  const std::vector<Eigen::Vector3d>& pose_vertex_normal = pose.vertex_normals();
  std::vector<double> weight(nv, 0.);
  for (std::size_t f = 0; f < domain.number_of_faces(); ++f) {
    if (pose.status(f) != Face_pose_status::valid) continue;
    Tangent_frame pf;
    Eigen::Matrix2d J;
    pose.jacobian(f, pf, J);
    const Eigen::Matrix3d Jw = pf.basis() * J * domain.frame(f).basis().transpose();
    for (int k = 0; k < 3; ++k) {
      const std::size_t v = domain.triangles[f][k];
      const Eigen::Matrix3d to_face0 = rotation_between_normals(domain.vertex_normals[v], domain.unit_normals[f]);
      const Eigen::Matrix3d to_vertex_i = rotation_between_normals(pf.n, pose_vertex_normal[v]);
      sum[v] += domain.areas[f] * to_vertex_i * Jw * to_face0;
      weight[v] += domain.areas[f];
    }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    Eigen::Matrix2d Jv = Eigen::Matrix2d::Zero();
    if (weight[v] > 0.) {
      const Tangent_frame f0 = vertex_tangent_frame(domain.vertex_normals[v]);
      const Tangent_frame fi = vertex_tangent_frame(pose_vertex_normal[v]);
      Jv = fi.basis().transpose() * (sum[v] / weight[v]) * f0.basis();
    }
    put(jacobian_map, domain.vertices[v], Jv);
  }
}

/// \ingroup PkgDAQMRef
/// The orthonormal frame of every face of the reference pose in which the
/// package expresses face tensors: n the unit normal, e1 along the face's
/// first halfedge (from its source to its target). Degenerate faces get a
/// frame from their vertex normals.
///
/// \tparam TriangleMesh a model of `FaceListGraph` whose faces are triangles
/// \tparam FaceFrameMap a writable property map, face -> `Tangent_frame`
/// \tparam NamedParameters a sequence of named parameters
/// \param mesh the reference mesh
/// \param frame_map receives the frame of every face
/// \param np optional: `vertex_point_map`, pose 0's points (default the mesh's)
template <typename TriangleMesh, typename FaceFrameMap,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
void reference_face_frames(const TriangleMesh& mesh, FaceFrameMap frame_map,
                           const NamedParameters& np = CGAL::parameters::default_values()) {
  auto vpm = internal::reference_point_map(mesh, np);
  const internal::Triangle_domain<TriangleMesh> domain(mesh, vpm);
  for (std::size_t f = 0; f < domain.number_of_faces(); ++f) put(frame_map, domain.faces[f], domain.frame(f));
}

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
