// A combiner of one's own, a model of ExtremalCombiner: the power mean
// G = ((1/n) sum_i g_0i^p)^(1/p) of every pose's pulled-back metric, between
// the average (p = 1) and the maximum (p -> infinity), so that a stretch that
// one pose makes counts less than with the maximum. One pass over the poses,
// one tensor per face. The example computes it on the generated arm, checks
// that it dominates the average (Loewner order, as it must for 1 <= p <= 2),
// and gives it to the whole pipeline.
//   build/examples/power_mean_combiner [p]
#include <CGAL/deformation_aware_quad_meshing.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <vector>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;
using Mesh = DAQM::Pose_set<>::Mesh;

class Power_mean_combiner {
public:
  explicit Power_mean_combiner(double p) : m_p(p) {}
  void begin(std::size_t faces) {
    m_sum.assign(faces, DAQM::Tangent_tensor());
    m_count.assign(faces, 0);
  }
  bool uses_pose(std::size_t, unsigned) const { return true; }
  void begin_pass(unsigned) {}
  // Faces are added concurrently, each face's poses in order: per-face state only.
  void add(std::size_t f, std::size_t, const DAQM::Tangent_tensor& g) {
    m_sum[f] += g.map_eigenvalues([this](double l) { return std::pow(std::max(l, 0.), m_p); });
    ++m_count[f];
  }
  bool end_pass() { return false; }
  DAQM::Tangent_tensor result(std::size_t f) const {
    if (m_count[f] == 0) return {};
    const double n = double(m_count[f]);
    return (m_sum[f] * (1. / n)).map_eigenvalues([this](double l) { return std::pow(std::max(l, 0.), 1. / m_p); });
  }

private:
  double m_p;
  std::vector<DAQM::Tangent_tensor> m_sum;
  std::vector<unsigned> m_count;
};

int main(int argc, char** argv) {
  const double p = argc > 1 ? std::atof(argv[1]) : 2.;
  DAQM::Pose_set<> poses = DAQM::make_arm_poses(4);
  Mesh& mesh = poses.reference_mesh();
  auto average = mesh.add_property_map<Mesh::Face_index, Eigen::Matrix3d>("f:average").first;
  auto power = mesh.add_property_map<Mesh::Face_index, Eigen::Matrix3d>("f:power_mean").first;
  auto guidance = mesh.add_property_map<Mesh::Face_index, DAQM::Guidance_direction>("f:guidance").first;

  DAQM::Average_combiner mean;
  DAQM::compute_deformation_metric(mesh, poses, DAQM::Euclidean_metric(), mean, DAQM::No_guidance(), average, guidance);
  Power_mean_combiner combiner(p);
  DAQM::compute_deformation_metric(mesh, poses, DAQM::Euclidean_metric(), combiner, DAQM::No_guidance(), power, guidance);

  // G - average, a symmetric 3x3 tensor on the face's plane: no eigenvalue below rounding.
  double lowest = 0.;
  for (auto f : faces(mesh)) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e(power[f] - average[f]);
    lowest = std::min(lowest, e.eigenvalues()(0) / std::max(1e-300, power[f].norm()));
  }
  const double average_quads = DAQM::metric_complexity(mesh, average), power_quads = DAQM::metric_complexity(mesh, power);
  std::cout << "power mean p = " << p << ": unit quads " << power_quads << " (average " << average_quads
            << "), lowest eigenvalue of G - average, relative: " << lowest << '\n';

  // The whole pipeline with it: any model of ExtremalCombiner goes where a library one does.
  Mesh quads;
  const auto result = DAQM::quadrangulate_poses(mesh, poses, quads,
                                                DAQM::parameters::extremal_combiner(Power_mean_combiner(p)).number_of_output_faces(600));
  const auto counts = DAQM::count_mesh_elements(quads);
  std::cout << "quad mesh: " << counts.quads << " quads of " << counts.faces << " faces, target " << result.report.target_faces << '\n';

  const bool dominates = p < 1. || p > 2. || lowest > -1e-9;
  const bool pure_quads = counts.quads == counts.faces && counts.faces > 0;
  return dominates && power_quads >= (p >= 1. ? average_quads * (1. - 1e-9) : 0.) && pure_quads ? 0 : 1;
}
