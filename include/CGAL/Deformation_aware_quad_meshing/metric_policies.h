// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_METRIC_POLICIES_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_METRIC_POLICIES_H

#include <CGAL/Deformation_aware_quad_meshing/tangent_tensor.h>

#include <cstddef>
#include <type_traits>
#include <utility>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// \ingroup PkgDAQMRef
/// What a `PoseMetric` (and an `OrientationGuidance`) sees of one face in one pose.
struct Face_pose_data {
  /// @{
  /// Indices of the face and of the pose.
  std::size_t face = 0, pose = 0;
  /// @}
  Tangent_frame frame;            ///< orthonormal frame of the face in the pose
  Eigen::Matrix2d jacobian;       ///< J_0i: reference face frame -> pose face frame
  Tangent_tensor shape_operator;  ///< signed S_i in `frame` (only when curvature is requested)
  double mesh_scale = 1.;         ///< bounding-box diagonal of pose 0
};

/// Euclidean metric g_i = I of every pose. Its pullback is J^T J, which the
/// driver computes from edge Gram matrices without pose frames.
struct Euclidean_metric {
  /// No curvature needed.
  static constexpr bool requires_curvature = false;
  /// g_i = I: pulled back from edge Gram matrices.
  static constexpr bool is_scaled_identity = true;
  /// s = 1 of g_i = s I.
  double scale() const { return 1.; }
  /// The identity.
  Tangent_tensor operator()(const Face_pose_data&) const { return Tangent_tensor::identity(); }
};

/// Uniform isotropic metric g_i = s I.
struct Uniform_metric {
  /// No curvature needed.
  static constexpr bool requires_curvature = false;
  /// g_i = s I: pulled back from edge Gram matrices.
  static constexpr bool is_scaled_identity = true;
  /// The factor s.
  double s = 1.;
  /// g_i = `scale` I.
  explicit Uniform_metric(double scale = 1.) : s(scale) {}
  /// The factor s.
  double scale() const { return s; }
  /// s times the identity.
  Tangent_tensor operator()(const Face_pose_data&) const { return Tangent_tensor::identity(s); }
};

/// Shape-operator metric |S_i| + eps I (Heckbert-Garland): absolute principal
/// curvatures, since S is indefinite on saddles; eps = regularization / mesh scale.
struct Shape_operator_metric {
  /// Reads the shape operator of every pose.
  static constexpr bool requires_curvature = true;
  /// Not isotropic.
  static constexpr bool is_scaled_identity = false;
  /// eps relative to the mesh scale (eps = regularization / bounding-box diagonal).
  double regularization = 1.;
  /// eps = `eps_relative` / mesh scale.
  explicit Shape_operator_metric(double eps_relative = 1.) : regularization(eps_relative) {}
  /// |S_i| + eps I in the face frame.
  Tangent_tensor operator()(const Face_pose_data& d) const {
    return d.shape_operator.absolute() + Tangent_tensor::identity(regularization / d.mesh_scale);
  }
};

/// Normal-error metric S_i^T S_i + eps^2 I (Kovacs et al.); eps as above.
struct Shape_operator_squared_metric {
  /// Reads the shape operator of every pose.
  static constexpr bool requires_curvature = true;
  /// Not isotropic.
  static constexpr bool is_scaled_identity = false;
  /// eps relative to the mesh scale (eps = regularization / bounding-box diagonal).
  double regularization = 1.;
  /// eps = `eps_relative` / mesh scale.
  explicit Shape_operator_squared_metric(double eps_relative = 1.) : regularization(eps_relative) {}
  /// S_i^T S_i + eps^2 I in the face frame.
  Tangent_tensor operator()(const Face_pose_data& d) const {
    const Eigen::Matrix2d S = d.shape_operator.matrix();
    const double eps = regularization / d.mesh_scale;
    return Tangent_tensor(Eigen::Matrix2d(S.transpose() * S)) + Tangent_tensor::identity(eps * eps);
  }
};

/// A user-supplied metric: `tensor(pose, face)` returns a symmetric 3x3 world
/// tensor (Eigen::Matrix3d) that is restricted to the pose face's plane.
template <typename WorldTensorFunction>
struct Tensor_map_metric {
  /// No curvature needed.
  static constexpr bool requires_curvature = false;
  /// Not isotropic.
  static constexpr bool is_scaled_identity = false;
  /// The user's function `(pose, face) -> Eigen::Matrix3d`.
  WorldTensorFunction tensor;
  /// Takes the user's function.
  explicit Tensor_map_metric(WorldTensorFunction f) : tensor(std::move(f)) {}
  /// The user's world tensor restricted to the pose face's plane.
  Tangent_tensor operator()(const Face_pose_data& d) const { return d.frame.local(tensor(d.pose, d.face)); }
};

template <typename F>
Tensor_map_metric<F> make_tensor_map_metric(F f) { return Tensor_map_metric<F>(std::move(f)); }

/// Pullback g_0i = J^T g_i J of a metric from the pose to the reference.
inline Tangent_tensor pullback(const Tangent_tensor& g_pose, const Eigen::Matrix2d& J) { return g_pose.pulled_back(J); }

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
