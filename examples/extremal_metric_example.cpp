// Computes the extremal metric of the bundled arm poses and compares the
// complexity (number of unit quads) of the static and deformation-aware metrics.
#include <CGAL/deformation_aware_quad_meshing.h>

#include <iostream>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;
using Pose_set = DAQM::Pose_set<>;
using Mesh = Pose_set::Mesh;

int main() {
  Pose_set poses = DAQM::make_arm_poses(4);
  Mesh& mesh = poses.reference_mesh();
  auto metric = mesh.add_property_map<Mesh::Face_index, Eigen::Matrix3d>("f:metric").first;
  auto guidance = mesh.add_property_map<Mesh::Face_index, DAQM::Guidance_direction>("f:guidance").first;

  DAQM::Reference_combiner reference;
  DAQM::compute_deformation_metric(mesh, poses, DAQM::Euclidean_metric(), reference, DAQM::No_guidance(), metric, guidance);
  const double static_quads = DAQM::metric_complexity(mesh, metric);

  DAQM::Exact_maximum_combiner exact;
  const DAQM::Deformation_metric_report report = DAQM::compute_deformation_metric(
      mesh, poses, DAQM::Euclidean_metric(), exact, DAQM::Stretch_guidance(), metric, guidance,
      DAQM::parameters::number_of_threads(2));
  const double extremal_quads = DAQM::metric_complexity(mesh, metric);

  std::cout << "faces " << report.faces << ", poses " << report.poses << ", passes " << report.passes << '\n'
            << "unit quads, static metric g_0:       " << static_quads << '\n'
            << "unit quads, exact extremal metric:   " << extremal_quads << '\n';
  return extremal_quads >= static_quads ? 0 : 1;
}
