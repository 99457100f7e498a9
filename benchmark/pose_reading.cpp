// Throughput of reading a pose set: the example arm written as N OBJ frames
// into a temporary folder (deleted afterwards), read by read_pose_set() with
// 1 and 2 threads, and, for comparison, every frame through CGAL's polygon
// soup reader (the path of pose 0 and of OFF and PLY poses). Wall-clock, best
// of three runs; MB/s counts the files' bytes.
//
//   bench_pose_reading [--poses N]
#include <CGAL/deformation_aware_quad_meshing.h>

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

} // namespace

int main(int argc, char** argv) {
  std::size_t poses = 1000;
  for (int a = 1; a + 1 < argc; a += 2)
    if (!std::strcmp(argv[a], "--poses")) poses = std::size_t(std::atol(argv[a + 1]));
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
  fs::remove_all(dir);
  return 0;
}
