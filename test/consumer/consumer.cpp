// The downstream program of the consumer test: the whole pipeline through the
// installed headers, with chained named parameters of the package and of CGAL.
#include <CGAL/deformation_aware_quad_meshing.h>

#include <iostream>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;

int main() {
  DAQM::Pose_set<> poses = DAQM::make_arm_poses(3);
  auto& mesh = poses.reference_mesh();
  CGAL::Surface_mesh<CGAL::Epick::Point_3> quad;
  const std::size_t target = 400;
  const auto result = DAQM::quadrangulate_poses(mesh, poses, quad,
                                                DAQM::parameters::number_of_output_faces(target)
                                                    .extremal_combiner(DAQM::Approximate_maximum_combiner())
                                                    .vertex_point_map(mesh.points())
                                                    .number_of_threads(2));
  std::size_t quads = 0;
  for (auto f : quad.faces()) quads += quad.degree(f) == 4;
  const DAQM::Quad_mesh_evaluation e = DAQM::evaluate_quad_mesh(mesh, poses, quad, result.embedding);
  std::cout << "consumer: " << quad.number_of_faces() << " faces (" << quads << " quads) for " << target
            << ", worst Hausdorff " << e.worst.hausdorff_relative << " of the diagonal over " << poses.number_of_poses()
            << " poses\n";
  const bool sized = quad.number_of_faces() > 0.9 * target && quad.number_of_faces() < 1.1 * target;
  return quads == quad.number_of_faces() && sized && e.worst.hausdorff_relative < 0.05 ? 0 : 1;
}
