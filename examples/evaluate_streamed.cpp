// How well a quad mesh made by any tool (Instant Meshes, QuadriFlow, Blender,
// or DAQM) does in every pose of an animation, the poses streamed from their
// files: memory holds the reference and one pose, whatever the number of
// frames. The quad mesh must lie on pose 0; its vertices are located there by
// closest point. The program checks that streaming gives the numbers that
// poses held in memory give.
//   build/examples/evaluate_streamed QUADS.obj POSES...   (files, a folder, or a .txt list)
#include <CGAL/deformation_aware_quad_meshing.h>

#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;
using Mesh = DAQM::Pose_set<>::Mesh;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: " << argv[0] << " QUADS.obj POSES...\n";
    return 2;
  }
  Mesh quads;
  if (!CGAL::IO::read_polygon_mesh(argv[1], quads) || quads.is_empty()) {
    std::cerr << argv[1] << ": not a readable polygon mesh\n";
    return 2;
  }
  const std::vector<std::string> pose_arguments(argv + 2, argv + argc);
  try {
    const DAQM::Pose_file_sequence<> streamed(pose_arguments);
    const DAQM::Quad_mesh_evaluation e = DAQM::evaluate_quad_mesh(streamed.reference_mesh(), streamed, quads);
    for (const DAQM::Pose_evaluation& p : e.poses)
      std::cout << streamed.pose_name(p.index) << ": Hausdorff " << 100. * p.hausdorff_relative << " % of the diagonal, "
                << p.shape.folded_quads << " folded quads, " << p.shape.poor_quads << " below 0.2\n";
    std::cout << "worst: Hausdorff " << 100. * e.worst.hausdorff_relative << " % (pose " << e.worst_hausdorff_pose << "), "
              << e.worst.shape.folded_quads << " folded quads (pose " << e.worst_shape_pose << ")\n";

    // The same poses in memory: the same numbers.
    const DAQM::Pose_set<> in_memory = DAQM::read_pose_set(pose_arguments);
    const DAQM::Quad_mesh_evaluation m = DAQM::evaluate_quad_mesh(in_memory.reference_mesh(), in_memory, quads);
    bool same = m.poses.size() == e.poses.size();
    for (std::size_t i = 0; same && i < e.poses.size(); ++i)
      same = std::abs(m.poses[i].hausdorff_relative - e.poses[i].hausdorff_relative) < 1e-12 &&
             m.poses[i].shape.folded_quads == e.poses[i].shape.folded_quads;
    std::cout << (same ? "streamed and in memory agree\n" : "streamed and in memory differ\n");
    return same ? 0 : 1;
  } catch (const DAQM::Input_error& error) {
    std::cerr << "error: " << error.what() << '\n';
    return 2;
  }
}
