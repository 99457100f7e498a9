/*!
\ingroup PkgDAQMConcepts
\cgalConcept

The metric g_i of one pose on one face (the paper's section 4), given in the pose's
orthonormal face frame. The driver pulls it back to the reference pose as
g_0i = J_0i^T g_i J_0i and hands it to the `ExtremalCombiner`.

\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Euclidean_metric` (g_i = I)
\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Uniform_metric` (g_i = s I)
\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Shape_operator_metric` (|S| + eps / L I)
\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Shape_operator_squared_metric` (S^T S + (eps / L)^2 I)
\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Tensor_map_metric` (world tensors given per pose and face)
\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Any_pose_metric` (one of the above chosen at run time by name)

\sa `CGAL::Deformation_aware_quad_meshing::Face_pose_data`
\sa `CGAL::Deformation_aware_quad_meshing::compute_deformation_metric()`
*/
class PoseMetric {
public:
  /// \name Constants
  /// @{

  /// Whether the metric reads the pose's shape operator; the driver then estimates every
  /// pose's principal curvatures by jet fitting. A static constant or a member (run-time
  /// selected models decide per object).
  bool requires_curvature;

  /// Optional. If present and `true`, g_i = `scale()` I on every face, and the driver
  /// pulls it back from the edges' Gram matrices without building pose frames.
  static constexpr bool is_scaled_identity = false;

  /// @}

  /// \name Operations
  /// @{

  /// g_i of `data.face` in pose `data.pose`, symmetric positive definite, in `data.frame`.
  CGAL::Deformation_aware_quad_meshing::Tangent_tensor operator()(const CGAL::Deformation_aware_quad_meshing::Face_pose_data& data) const;

  /// Optional, with `is_scaled_identity`: the factor s of g_i = s I.
  double scale() const;

  /// @}
};
