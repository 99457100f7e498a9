// Throughput of reading a pose set: the example arm written as N OBJ frames
// into a temporary folder (deleted afterwards), read by read_pose_set() with
// 1 and 2 threads, and, for comparison, every frame through CGAL's polygon
// soup reader (the path of pose 0 and of OFF and PLY poses). Wall-clock, best
// of three runs; MB/s counts the files' bytes.
//
// Then the metric stage of `daqm metric --combine max` on the same frames,
// reading included: curvature guidance from 64 evenly spaced poses (the
// default `guidance_poses`) and from every pose, stretch guidance and none,
// 2 threads, and how far the sampled guidance is from the every-pose one.
//
// `--ply-frames N` (0: skipped) adds the long-animation case: the arm at
// about 50k faces written as N binary PLY frames (each made alone, so the
// generator never holds the animation), then read streamed by a
// Pose_file_sequence, once by itself and once under the metric stage
// (combine max, stretch guidance), with the peak resident size. The frames
// are deleted afterwards.
//
//   bench_pose_reading [--poses N] [--ply-frames N]
#include <CGAL/deformation_aware_quad_meshing.h>
#include <CGAL/IO/PLY.h>

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;

namespace {

template <typename F>
double best_of_three(F&& f) {
  double best = 1e300;
  for (int run = 0; run < 3; ++run) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

double peak_rss_mib() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.;
}

// Frame i of n of the 50k-face arm: the last pose of a two-pose arm bent and
// stretched by the fraction i / (n - 1) of the example's maximum.
std::vector<std::string> write_ply_frames(std::size_t n, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  DAQM::Arm_example a;
  a.around = 120;
  a.along = 184;
  const double bend = a.max_bend_degrees, stretch = a.max_stretch;
  std::vector<std::string> files;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = n > 1 ? double(i) / double(n - 1) : 0.;
    a.max_bend_degrees = bend * t;
    a.max_stretch = 1. + (stretch - 1.) * t;
    const DAQM::Pose_set<> pair = DAQM::make_arm_poses(2, a);
    DAQM::Pose_set<>::Mesh frame = pair.reference_mesh();
    for (auto v : frame.vertices()) frame.point(v) = pair.positions(1)[std::size_t(v)];
    files.push_back((dir / DAQM::pose_file_name(i, n, ".ply")).string());
    std::ofstream out(files.back(), std::ios::binary);
    CGAL::IO::set_binary_mode(out);
    if (!CGAL::IO::write_PLY(out, frame)) throw std::runtime_error("cannot write " + files.back());
  }
  return files;
}

template <typename Guidance>
double timed_metric(const std::string& dir, const Guidance& guidance, std::size_t guidance_poses,
                    std::vector<DAQM::Guidance_direction>& out, std::size_t& guided) {
  const auto t0 = std::chrono::steady_clock::now();
  DAQM::Pose_set<> poses = DAQM::read_pose_set({dir}, 2);
  using Mesh = DAQM::Pose_set<>::Mesh;
  Mesh& mesh = poses.reference_mesh();
  auto metric = mesh.add_property_map<Mesh::Face_index, Eigen::Matrix3d>("f:metric").first;
  auto field = mesh.add_property_map<Mesh::Face_index, DAQM::Guidance_direction>("f:guidance").first;
  DAQM::Approximate_maximum_combiner max;
  const auto r = DAQM::compute_deformation_metric(mesh, poses, DAQM::Euclidean_metric(), max, guidance, metric, field,
                                                  DAQM::parameters::number_of_threads(2).guidance_poses(guidance_poses));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  guided = r.guided_poses;
  out.clear();
  for (auto f : mesh.faces()) out.push_back(field[f]);
  return s;
}

// Read and metric stage of `daqm metric --combine max`, 2 threads.
void animation_metric(const std::string& dir, std::size_t frames) {
  std::vector<DAQM::Guidance_direction> every, sampled, unused;
  std::size_t guided = 0;
  std::printf("\n| %zu OBJ frames, read + metric (max, 2 threads) | guided poses | seconds | guidance vs every pose: "
              "mean / max angle, mean weight change |\n|---|---:|---:|---|\n", frames);
  const double all_s = timed_metric(dir, DAQM::Curvature_guidance(), 0, every, guided);
  const std::size_t all_guided = guided;
  const double sampled_s = timed_metric(dir, DAQM::Curvature_guidance(), 64, sampled, guided);
  double sum = 0., worst = 0., weight = 0.;
  std::size_t n = 0;
  for (std::size_t f = 0; f < every.size(); ++f) {
    if (!(every[f].weight > 0. && sampled[f].weight > 0.)) continue;
    // Angle between the two crosses, in [0, 45] degrees.
    const double c = std::min(1., std::abs(every[f].direction.dot(sampled[f].direction)));
    const double a = std::acos(c) * 180. / CGAL_PI;
    const double angle = std::min(a, 90. - a);
    sum += angle;
    worst = std::max(worst, angle);
    weight += std::abs(every[f].weight - sampled[f].weight);
    ++n;
  }
  std::printf("| curvature guidance, guidance_poses 64 (default) | %zu | %.2f | %.2f / %.2f degrees, %.4f (%zu guided faces) |\n",
              guided, sampled_s, n ? sum / double(n) : 0., worst, n ? weight / double(n) : 0., n);
  std::printf("| curvature guidance, every pose (guidance_poses 0) | %zu | %.2f | |\n", all_guided, all_s);
  std::printf("| stretch guidance, guidance_poses 64 | %zu | %.2f | |\n", guided,
              timed_metric(dir, DAQM::Stretch_guidance(), 64, unused, guided));
  std::printf("| no guidance | 0 | %.2f | |\n", timed_metric(dir, DAQM::No_guidance(), 64, unused, guided));
}

void long_binary_animation(std::size_t frames) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "daqm_bench_ply_frames";
  fs::remove_all(dir);
  auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::string> files = write_ply_frames(frames, dir);
  const double write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double bytes = 0.;
  for (const std::string& f : files) bytes += double(fs::file_size(f));
  const double mb = bytes * 1e-6;
  DAQM::Pose_file_sequence<> sequence({dir.string()});
  const std::size_t faces = sequence.reference_mesh().number_of_faces();
  t0 = std::chrono::steady_clock::now();
  double checksum = 0.;
  for (std::size_t i = 0; i < sequence.number_of_poses(); ++i)
    sequence.visit_pose(i, [&](const auto& map) { checksum += get(map, *sequence.reference_mesh().vertices().begin()).x(); });
  const double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  using Mesh = DAQM::Pose_file_sequence<>::Mesh;
  Mesh& mesh = sequence.reference_mesh();
  auto metric = mesh.add_property_map<Mesh::Face_index, Eigen::Matrix3d>("f:metric").first;
  auto guidance = mesh.add_property_map<Mesh::Face_index, DAQM::Guidance_direction>("f:guidance").first;
  DAQM::Approximate_maximum_combiner max;
  t0 = std::chrono::steady_clock::now();
  const auto r = DAQM::compute_deformation_metric(mesh, sequence, DAQM::Euclidean_metric(), max, DAQM::Stretch_guidance(),
                                                  metric, guidance, DAQM::parameters::number_of_threads(2));
  const double metric_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("\n| %zu binary PLY frames of %zu faces | MB | seconds | MB/s |\n|---|---:|---:|---:|\n", frames, faces);
  std::printf("| written (CGAL::IO::write_PLY) | %.0f | %.1f | %.0f |\n", mb, write_s, mb / write_s);
  std::printf("| read streamed, one pass | %.0f | %.2f | %.0f |\n", mb, read_s, mb / read_s);
  std::printf("| metric streamed (max, stretch guidance, %u passes, 2 threads) | %.0f | %.2f | %.0f |\n", r.passes, mb,
              metric_s, double(r.passes) * mb / metric_s);
  std::printf("peak resident size %.0f MiB (checksum %g)\n", peak_rss_mib(), checksum);
  fs::remove_all(dir);
}

} // namespace

int main(int argc, char** argv) {
  std::size_t poses = 1000, ply_frames = 0;
  for (int a = 1; a + 1 < argc; a += 2)
    if (!std::strcmp(argv[a], "--poses")) poses = std::size_t(std::atol(argv[a + 1]));
    else if (!std::strcmp(argv[a], "--ply-frames")) ply_frames = std::size_t(std::atol(argv[a + 1]));
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "daqm_bench_pose_reading";
  fs::remove_all(dir);
  const std::vector<std::string> files = DAQM::write_pose_set(DAQM::make_arm_poses(poses), dir.string());
  double bytes = 0.;
  for (const std::string& f : files) bytes += double(fs::file_size(f));
  const double mb = bytes * 1e-6;

  std::printf("| reader | threads | files | MB | seconds | MB/s |\n|---|---:|---:|---:|---:|---:|\n");
  for (int threads : {1, 2}) {
    const double s = best_of_three([&] { DAQM::read_pose_set({dir.string()}, threads); });
    std::printf("| read_pose_set | %d | %zu | %.1f | %.3f | %.0f |\n", threads, files.size(), mb, s, mb / s);
  }
  const double s = best_of_three([&] {
    for (const std::string& f : files) DAQM::internal::read_soup<CGAL::Epick::Point_3>(f, "pose");
  });
  std::printf("| CGAL::IO::read_polygon_soup | 1 | %zu | %.1f | %.3f | %.0f |\n", files.size(), mb, s, mb / s);
  animation_metric(dir.string(), files.size());
  fs::remove_all(dir);
  if (ply_frames > 0) long_binary_animation(ply_frames);
  return 0;
}
