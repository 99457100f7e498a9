/*!
\ingroup PkgDAQMConcepts
\cgalConcept

The orientation guidance d_i of one pose on one face (the paper's section 5): a direction in
the pose's face frame that the cross field should follow, scaled by its saliency in [0, 1)
(the curvature or stretch anisotropy there). `compute_deformation_metric()` pulls each pose's
direction back to the reference pose and keeps it where the saliency exceeds the named
parameter `guidance_salient_threshold` (0.5); elsewhere the cross field is purely smooth in
the metric.

\cgalHasModel `CGAL::Deformation_aware_quad_meshing::No_guidance`
\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Curvature_guidance` (the minimum-curvature direction)
\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Stretch_guidance` (the pose's principal stretch direction)
\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Any_guidance` (one of the above chosen at run time by name)

\sa `CGAL::Deformation_aware_quad_meshing::compute_deformation_metric()`
\sa `CGAL::Deformation_aware_quad_meshing::compute_cross_field()`
*/
class OrientationGuidance {
public:
  /// \name Constants
  /// @{

  /// As `PoseMetric::requires_curvature`.
  bool requires_curvature;

  /// Optional. If present and `true`, there is no guidance at all and the driver skips it.
  static constexpr bool is_none = false;

  /// @}

  /// \name Operations
  /// @{

  /// d_i of `data.face` in pose `data.pose`, in `data.frame`; its length is the saliency.
  Eigen::Vector2d operator()(const CGAL::Deformation_aware_quad_meshing::Face_pose_data& data) const;

  /// @}
};
