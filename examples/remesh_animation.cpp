// The quick start as a program: an animation's poses read from files (or the
// generated arm), one quad mesh for all of them made into a CGAL::Polyhedron_3
// (any MutableFaceGraph takes it), and that mesh written in every pose. The
// program checks what a user relies on: pure quads, the face count asked for,
// and every pose with the same connectivity and its points on that pose.
//   build/examples/remesh_animation OUT_FOLDER [FACES [POSES...]]   (files, a folder, or a .txt list)
#include <CGAL/deformation_aware_quad_meshing.h>

#include <CGAL/Polyhedron_3.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/boost/graph/graph_traits_Polyhedron_3.h>
#include <CGAL/boost/graph/properties_Polyhedron_3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;
using Mesh = DAQM::Pose_set<>::Mesh;
using Polyhedron = CGAL::Polyhedron_3<CGAL::Epick>;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: " << argv[0] << " OUT_FOLDER [FACES [POSES...]]\n";
    return 2;
  }
  const std::filesystem::path out = argv[1];
  const double faces = argc > 2 ? std::atof(argv[2]) : 800.;
  try {
    const DAQM::Pose_set<> poses =
        argc > 3 ? DAQM::read_pose_set(std::vector<std::string>(argv + 3, argv + argc)) : DAQM::make_arm_poses(4);
    const Mesh& reference = poses.reference_mesh();

    // The defaults are the paper's deformation-aware choice (Euclidean pose
    // metric, combined by the maximum, curvature guidance); named parameters
    // change any of them.
    Polyhedron quads;
    const DAQM::Quadrangulation<Mesh> result =
        DAQM::quadrangulate_poses(reference, poses, quads, DAQM::parameters::number_of_output_faces(faces));
    const DAQM::Mesh_element_counts counts = DAQM::count_mesh_elements(quads);
    std::cout << counts.quads << " quads (target " << faces << "), " << counts.irregular_vertices << " irregular vertices, "
              << result.report.sizing_attempts() << " sizing attempts\n";

    // The same connectivity in every pose: only the points move, each vertex
    // to the same place on the pose's triangles (the embedding).
    std::filesystem::create_directories(out);
    bool every_pose_right = true;
    Polyhedron in_pose = quads;
    for (std::size_t i = 0; i < poses.number_of_poses(); ++i) {
      DAQM::deform_to_pose(result.embedding, reference, poses.pose_point_map(i), in_pose, get(CGAL::vertex_point, in_pose));
      char name[32];
      std::snprintf(name, sizeof name, "%04zu.obj", i);
      if (!CGAL::IO::write_polygon_mesh((out / name).string(), in_pose, CGAL::parameters::stream_precision(17))) {
        std::cerr << (out / name).string() << ": cannot be written\n";
        return 2;
      }
      // Read back: the file has the quads, at the points of the pose.
      Polyhedron back;
      const bool read = CGAL::IO::read_polygon_mesh((out / name).string(), back);
      const DAQM::Mesh_element_counts c = DAQM::count_mesh_elements(back);
      double moved = read && c.vertices == counts.vertices ? 0. : HUGE_VAL;
      auto w = vertices(back).begin();
      for (auto v = vertices(in_pose).begin(); moved < 1e-9 && v != vertices(in_pose).end(); ++v, ++w)
        moved = std::max(moved, std::sqrt(CGAL::squared_distance(get(CGAL::vertex_point, in_pose, *v), get(CGAL::vertex_point, back, *w))));
      std::cout << name << ": " << c.quads << " quads, " << c.vertices << " vertices, read back within " << moved << '\n';
      every_pose_right = every_pose_right && c.quads == counts.quads && c.faces == counts.faces && moved < 1e-9;
    }
    // How the mesh does in the poses (every one; evaluate_quad_mesh() takes any PoseRange).
    const DAQM::Quad_mesh_evaluation e = DAQM::evaluate_quad_mesh(reference, poses, quads, result.embedding);
    std::cout << poses.number_of_poses() << " poses written to " << out.string() << "; worst pose: Hausdorff "
              << 100. * e.worst.hausdorff_relative << " % of the diagonal, " << e.worst.shape.folded_quads << " folded quads, "
              << e.worst.shape.poor_quads << " below 0.2\n";
    every_pose_right = every_pose_right && e.worst.hausdorff_relative < 0.05;
    const bool pure_quads = counts.quads == counts.faces && counts.faces > 0;
    const bool count_fits = std::abs(double(counts.faces) - faces) <= 0.05 * faces;
    return pure_quads && count_fits && every_pose_right ? 0 : 1;
  } catch (const DAQM::Input_error& error) {
    std::cerr << "error: " << error.what() << '\n';
    return 2;
  }
}
