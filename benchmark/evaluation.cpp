// Timed driver: the evaluation of a quad mesh in every pose (evaluate_quad_mesh,
// as `daqm evaluate` runs it) on every set of ../shared/data (skipped when
// absent), beside CGAL 5.5's PMP::bounded_error_Hausdorff_distance() called
// both ways on the same deformed meshes (what the evaluation called before
// 2026-12-22), in one run so that the ratio is of one machine state. The quad
// mesh is DAQM's default one at FACES quads (default 4000). Prints a Markdown
// table; run by hand, timings are noisy.
// usage: bench_evaluation [FACES] [THREADS]
#include <CGAL/deformation_aware_quad_meshing.h>

#include <CGAL/Polygon_mesh_processing/distance.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;
using Mesh = DAQM::Pose_set<>::Mesh;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// CGAL's two one-sided calls per pose, sequential over poses (each call is
/// itself sequential here, as the evaluation's were): the worst Hausdorff
/// distance and the seconds.
std::pair<double, double> cgal_hausdorff(const DAQM::Pose_set<>& poses, const Mesh& quad,
                                         const DAQM::Quad_embedding<Mesh>& embedding, double error_bound) {
  const auto t0 = Clock::now();
  double worst = 0.;
  for (std::size_t i = 0; i < poses.number_of_poses(); ++i) {
    std::vector<DAQM::internal::Distance_kernel::Point_3> points(quad.number_of_vertices());
    auto map = boost::make_iterator_property_map(points.begin(), get(boost::vertex_index, quad));
    DAQM::deform_to_pose(embedding, poses.reference_mesh(), poses.pose_point_map(i), quad, map);
    const auto triangles = DAQM::triangulate_along_shorter_diagonals(quad, points);
    const auto np_pose = CGAL::parameters::vertex_point_map(poses.pose_point_map(i));
    const double a = CGAL::Polygon_mesh_processing::bounded_error_Hausdorff_distance<CGAL::Sequential_tag>(
        triangles, poses.reference_mesh(), error_bound, CGAL::parameters::default_values(), np_pose);
    const double b = CGAL::Polygon_mesh_processing::bounded_error_Hausdorff_distance<CGAL::Sequential_tag>(
        poses.reference_mesh(), triangles, error_bound, np_pose, CGAL::parameters::default_values());
    worst = std::max(worst, std::max(a, b));
  }
  return {worst, since(t0)};
}

} // namespace

int main(int argc, char** argv) {
  const double faces = argc > 1 ? std::atof(argv[1]) : 4000.;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 0;
  const std::filesystem::path data = std::getenv("DAQM_DATA") ? std::getenv("DAQM_DATA") : DAQM_DEFAULT_DATA_DIR;
  std::printf("| set | poses | input triangles | quads | evaluate_quad_mesh, every measure (%d threads) | the same, 1 thread | CGAL's two Hausdorff calls alone, 1 thread | ratio of the two | worst Hausdorff / diagonal, here / CGAL |\n",
              threads);
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---|\n");
  for (const char* set : {"cube", "cylinder", "cheburashka", "cat-poses", "lion-poses", "horse-gallop", "samba"}) {
    if (!std::filesystem::is_directory(data / set)) {
      std::printf("| %s | absent, skipped |||||||\n", set);
      continue;
    }
    const DAQM::Pose_set<> poses = DAQM::read_pose_set({(data / set).string()});
    Mesh quad;
    const auto q = DAQM::quadrangulate_poses(poses.reference_mesh(), poses, quad,
                                             DAQM::parameters::number_of_output_faces(faces).number_of_threads(threads));
    auto t0 = Clock::now();
    const auto e = DAQM::evaluate_quad_mesh(poses.reference_mesh(), poses, quad, q.embedding,
                                            DAQM::parameters::number_of_threads(threads));
    const double ours = since(t0);
    t0 = Clock::now();
    const auto one = DAQM::evaluate_quad_mesh(poses.reference_mesh(), poses, quad, q.embedding,
                                              DAQM::parameters::number_of_threads(1));
    const double ours_one = since(t0);
    const double diagonal = e.bounding_box_diagonal;
    const auto [cgal_worst, cgal_s] = cgal_hausdorff(poses, quad, q.embedding, 1e-4 * diagonal);
    std::printf("| %s | %zu | %zu | %zu | %.2f s | %.2f s | %.2f s | %.1f | %.4f / %.4f %% |\n", set, poses.number_of_poses(),
                poses.reference_mesh().number_of_faces(), quad.number_of_faces(), ours, ours_one, cgal_s, cgal_s / ours_one,
                100. * one.worst.hausdorff_relative, 100. * cgal_worst / diagonal);
    std::fflush(stdout);
  }
}
