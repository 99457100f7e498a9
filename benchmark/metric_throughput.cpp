// Throughput of the metric stage (Jacobian + pullback + combine), in face-poses
// per second, for every combiner: on ../shared/data/samba when present and on
// a synthetic 1M-face mesh with 100 poses generated on the fly (streamed: one
// pose in memory at a time). Prints a table; timings are wall-clock, best of
// three runs. "reference" reads pose 0 only, so its rate counts poses it skips.
//
//   bench_metric_throughput [--faces-scale S] [--poses N] [--threads T]
#include <CGAL/deformation_aware_quad_meshing.h>

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;
using Poses = DAQM::Pose_set<>;
using Mesh = Poses::Mesh;

namespace {

double peak_rss_mib() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.;
}
double current_rss_mib() {
  std::ifstream in("/proc/self/statm");
  long pages = 0, resident = 0;
  in >> pages >> resident;
  return double(resident) * double(sysconf(_SC_PAGESIZE)) / (1024. * 1024.);
}

/// N poses of the reference mesh made on demand: a travelling bend-and-bulge
/// wave along x, so that every pose deforms every face differently.
struct Synthetic_poses {
  const Mesh& mesh;
  std::size_t poses;
  mutable std::vector<CGAL::Epick::Point_3> buffer;
  std::size_t number_of_poses() const { return poses; }
  template <typename F>
  void visit_pose(std::size_t i, F&& f) const {
    buffer.resize(mesh.number_of_vertices());
    const double phase = 0.37 * double(i), amp = i == 0 ? 0. : 0.3;
    // Generated in parallel, as a reader of pose files would decode them.
    DAQM::internal::parallel_for_each_index(buffer.size(), 0, [&](std::size_t v) {
      const auto& p = mesh.point(Mesh::Vertex_index(std::uint32_t(v)));
      const double s = 1. + amp * std::sin(2. * p.x() + phase);
      buffer[v] = {p.x() * (1. + 0.5 * amp * std::cos(p.x() + phase)), p.y() * s,
                   p.z() * s + amp * std::sin(p.x() + phase)};
    });
    f(CGAL::make_property_map(buffer));
  }
};

struct Row {
  std::string set, combiner;
  std::size_t faces, poses;
  int threads;
  unsigned passes;
  double seconds;
};

template <typename Range, typename Combiner>
Row run(const std::string& set, Mesh& mesh, const Range& range, Combiner combiner, int threads) {
  auto metric = mesh.add_property_map<Mesh::Face_index, Eigen::Matrix3d>("f:bench_metric").first;
  auto guidance = mesh.add_property_map<Mesh::Face_index, DAQM::Guidance_direction>("f:bench_guidance").first;
  // Best of three: the first run also pays for page faults of fresh allocations.
  double best = 1e300;
  DAQM::Deformation_metric_report r;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    r = DAQM::compute_deformation_metric(mesh, range, DAQM::Euclidean_metric(), combiner, DAQM::No_guidance(), metric,
                                         guidance, DAQM::parameters::number_of_threads(threads));
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return {set, Combiner::name(), r.faces, r.poses, threads, r.passes, best};
}

template <typename Range>
double streaming_only_seconds(const Range& range, const Mesh& mesh) {
  const auto t0 = std::chrono::steady_clock::now();
  double sink = 0.;
  for (std::size_t i = 0; i < range.number_of_poses(); ++i)
    range.visit_pose(i, [&](const auto& vpm) { sink += get(vpm, *mesh.vertices().begin()).x(); });
  if (sink == 12345.678) std::cout << ' ';
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void print(const std::vector<Row>& rows) {
  std::printf("| set | faces | poses | combiner | threads | passes | seconds | M face-poses/s |\n");
  std::printf("|---|---:|---:|---|---:|---:|---:|---:|\n");
  for (const Row& r : rows)
    std::printf("| %s | %zu | %zu | %s | %d | %u | %.3f | %.1f |\n", r.set.c_str(), r.faces, r.poses, r.combiner.c_str(),
                r.threads, r.passes, r.seconds, double(r.faces) * double(r.poses) / r.seconds * 1e-6);
  std::fflush(stdout);
}

template <typename Range>
void run_all(std::vector<Row>& rows, const std::string& set, Mesh& mesh, const Range& range, const std::vector<int>& threads) {
  for (int t : threads) {
    rows.push_back(run(set, mesh, range, DAQM::Reference_combiner(), t));
    rows.push_back(run(set, mesh, range, DAQM::Average_combiner(), t));
    rows.push_back(run(set, mesh, range, DAQM::Approximate_maximum_combiner(), t));
    rows.push_back(run(set, mesh, range, DAQM::Approximate_maximum_combiner(true), t));
    rows.back().combiner = "max (conservative)";
    rows.push_back(run(set, mesh, range, DAQM::Exact_maximum_combiner(), t));
    rows.push_back(run(set, mesh, range, DAQM::Minimum_combiner(), t));
  }
}

} // namespace

int main(int argc, char** argv) {
  double faces_scale = 1.;
  std::size_t poses = 100;
  std::vector<int> threads = {1, 2};
  for (int a = 1; a + 1 < argc; a += 2) {
    if (!std::strcmp(argv[a], "--faces-scale")) faces_scale = std::atof(argv[a + 1]);
    else if (!std::strcmp(argv[a], "--poses")) poses = std::size_t(std::atol(argv[a + 1]));
    else if (!std::strcmp(argv[a], "--threads")) threads = {std::atoi(argv[a + 1])};
  }
  std::vector<Row> rows;
  const char* env = std::getenv("DAQM_DATA_DIR");
  const std::string data = env ? env : DAQM_DEFAULT_DATA_DIR;
  if (std::filesystem::is_directory(data + "/samba")) {
    Poses samba = DAQM::read_pose_set({data + "/samba"});
    run_all(rows, "samba", samba.reference_mesh(), samba, threads);
    print(rows);
    rows.clear();
  } else {
    std::printf("(samba skipped: %s/samba not found)\n", data.c_str());
  }
  DAQM::Arm_example a;
  a.around = int(500 * std::sqrt(faces_scale));
  a.along = int(1000 * std::sqrt(faces_scale));
  a.length = 8.;
  Poses arm = DAQM::make_arm_poses(1, a);
  Mesh& mesh = arm.reference_mesh();
  const Synthetic_poses synthetic{mesh, poses, {}};
  const double gen = streaming_only_seconds(synthetic, mesh);
  run_all(rows, "synthetic", mesh, synthetic, threads);
  print(rows);
  std::printf("\nsynthetic pose generation alone (included above, once per streamed pass): %.3f s for %zu poses\n",
              gen, poses);
  std::printf("memory: current RSS %.0f MiB, peak RSS %.0f MiB (%zu faces, one pose buffer of %.0f MiB)\n",
              current_rss_mib(), peak_rss_mib(), mesh.number_of_faces(),
              double(mesh.number_of_vertices()) * 24. / (1024. * 1024.));
  return 0;
}
