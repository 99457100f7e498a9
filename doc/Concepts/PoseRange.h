/*!
\ingroup PkgDAQMConcepts
\cgalConcept

The poses of one triangle mesh, all with the reference mesh's connectivity, streamed one
at a time. Pose 0 is the common domain: every field lives on it. A model hands out a
readable vertex point map of pose `i` on the reference mesh for the duration of one call,
so that a range may load or make each pose on demand and keep memory at one pose, whatever
the number of poses.

\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Pose_set` (every pose in memory)
\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Pose_file_sequence` (one pose file read at each visit)
\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Transferred_poses` (a quad mesh deformed into each pose of another range)

\sa `CGAL::Deformation_aware_quad_meshing::compute_deformation_metric()`
\sa `CGAL::Deformation_aware_quad_meshing::quadrangulate_poses()`
*/
class PoseRange {
public:
  /// \name Operations
  /// @{

  /// The number of poses N, pose 0 included.
  std::size_t number_of_poses() const;

  /// Calls `f(vpm)` with a readable vertex point map `vpm` of pose `i` (0 <= `i` < N) on the
  /// reference mesh. The map is valid during the call only. A range that reads files
  /// throws `CGAL::Deformation_aware_quad_meshing::Input_error` naming the file and the pose
  /// when a pose cannot be read or does not have the reference's connectivity.
  template <typename F>
  void visit_pose(std::size_t i, F&& f) const;

  /// @}
};
