// Timed driver: the whole remesh per stage (metric, fields, extraction) on a
// generated 200k-face mesh at 10 000 quads and on every set of ../shared/data
// (skipped when absent), next to Instant Meshes and QuadriFlow when
// INSTANT_MESHES / QUADRIFLOW name their programs (peer_remesher.h). Prints a
// Markdown table; run by hand, timings are noisy. `--large` adds the same arm
// after three subdivisions (850k faces, for growth with input size) and the
// scanned gargoyle of ../shared/data/scans (50k faces; Loop-subdivided here
// once and twice, 200k and 800k, never written), each also with the flow
// steered toward the count (`steered_face_count`), `--no-sets` skips the
// shared sets. Peak memory is this process's highest resident size so
// far, so rows go from small to large (a peer's would need its own process
// accounting: a child forked from here starts with this process's pages).
#include <CGAL/deformation_aware_quad_meshing.h>

#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "peer_remesher.h"
#include "../tools/malloc_tuning.h"

namespace DAQM = CGAL::Deformation_aware_quad_meshing;
using Mesh = DAQM::Pose_set<>::Mesh;
using Clock = std::chrono::steady_clock;

namespace {

double peak_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.;  // kilobytes on Linux
}

long euler(const Mesh& m) { return long(m.number_of_vertices()) - long(m.number_of_edges()) + long(m.number_of_faces()); }

void row(const std::string& name, const DAQM::Pose_set<>& poses, double faces, const char* combine, bool steered = false) {
  const Mesh& ref = poses.reference_mesh();
  Mesh quad;
  const auto t0 = Clock::now();
  const auto r = DAQM::quadrangulate_poses(
      ref, poses, quad,
      DAQM::parameters::extremal_combiner(DAQM::Any_combiner(combine),
                                          DAQM::parameters::number_of_output_faces(faces).steered_face_count(steered)));
  const double total = std::chrono::duration<double>(Clock::now() - t0).count();
  const DAQM::Mesh_element_counts c = DAQM::count_mesh_elements(quad);
  const bool valid = CGAL::is_valid_polygon_mesh(quad) && c.non_manifold_vertices == 0 &&
                     c.euler_characteristic == euler(ref) && c.quads == c.faces;
  std::printf("| %s | %zu x %zu | %s%s | %.0f | %zu | %zu | %s | %.2f | %.2f | %zu | %.2f | %.2f | %.0f |", name.c_str(),
              ref.number_of_faces(), poses.number_of_poses(), combine, steered ? ", steered" : "", faces, c.faces, c.irregular_vertices, valid ? "yes" : "NO",
              r.report.seconds_metric, r.report.seconds_fields, r.report.sizing_attempts(), r.report.seconds_extraction, total,
              peak_mb());
  for (const auto& p : daqm_bench::peer_remeshers) {
    if (!daqm_bench::peer_available(p)) continue;
    Mesh peer;
    double peer_s = 0.;
    if (daqm_bench::run_peer_remesher(p, ref, faces, 0.02, std::filesystem::temp_directory_path(), peer, peer_s)) {
      const DAQM::Mesh_element_counts cp = DAQM::count_mesh_elements(peer);
      std::printf(" %.2f s, %zu faces, %zu irregular; DAQM/peer time %.2f |", peer_s, cp.faces, cp.irregular_vertices,
                  total / peer_s);
    } else {
      std::printf(" failed |");
    }
  }
  std::printf("\n");
  std::fflush(stdout);
}

} // namespace

int main(int argc, char** argv) {
  daqm_tool::return_freed_blocks_promptly();  // as `daqm` does, so that the peak column is the tool's
  bool large = false, sets = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--large") large = true;
    else if (a == "--no-sets") sets = false;
    else { std::fprintf(stderr, "bench_remesh: unknown argument %s (--large, --no-sets)\n", argv[i]); return 2; }
  }
  std::string peer_columns, peer_rule;
  for (const auto& p : daqm_bench::peer_remeshers)
    if (daqm_bench::peer_available(p)) {
      peer_columns += std::string(" ") + p.name + " |";
      peer_rule += "---|";
    }
  std::printf("| set | faces x poses | combine | target | quads | irregular | valid | metric s | fields s | sizing attempts | extraction s | total s | peak MB |%s\n",
              peer_columns.c_str());
  std::printf("|---|---|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|%s\n", peer_rule.c_str());
  // The scanned gargoyle and its subdivisions, one pose, each count unsteered
  // and steered, before the arm: QuadriFlow does not finish the 850k arm
  // within the driver's 15 minutes.
  const char* env = std::getenv("DAQM_DATA_DIR");
  const std::string dir = env ? env : DAQM_DEFAULT_DATA_DIR;
  const std::string gargoyle_file = dir + "/scans/gargoyle.obj";
  Mesh gargoyle;
  const bool have_gargoyle = large && std::filesystem::exists(gargoyle_file) && CGAL::IO::read_polygon_mesh(gargoyle_file, gargoyle) &&
                             CGAL::is_triangle_mesh(gargoyle);
  if (large && !have_gargoyle) std::printf("(%s absent or not a triangle mesh: the gargoyle rows skipped)\n", gargoyle_file.c_str());
  auto gargoyle_rows = [&](int subdivisions, std::initializer_list<double> counts) {
    if (!have_gargoyle) return;
    Mesh m = gargoyle;
    if (subdivisions > 0) CGAL::Subdivision_method_3::Loop_subdivision(m, CGAL::parameters::number_of_iterations(subdivisions));
    const DAQM::Pose_set<> single(std::move(m), "gargoyle");
    for (double faces : counts)
      for (bool steered : {false, true}) row("gargoyle, Loop x" + std::to_string(subdivisions), single, faces, "reference", steered);
  };
  gargoyle_rows(0, {4000., 10000.});
  gargoyle_rows(1, {4000., 10000.});
  gargoyle_rows(2, {4000.});
  // The generated case: the example arm, finer rings, two Loop subdivisions
  // (213k faces; three: 850k), one pose, at the same output count.
  for (int iterations = 2; iterations <= (large ? 3 : 2); ++iterations) {
    DAQM::Arm_example a;
    a.around = 64;
    a.along = 80;
    Mesh m = DAQM::make_arm_poses(1, a).reference_mesh();
    CGAL::Subdivision_method_3::Loop_subdivision(m, CGAL::parameters::number_of_iterations(iterations));
    const DAQM::Pose_set<> single(m, "loop arm");
    row("arm, Loop x" + std::to_string(iterations), single, 10000., "reference");
  }
  if (!sets) return 0;
  if (!std::filesystem::is_directory(dir)) {
    std::printf("(%s absent: shared pose sets skipped)\n", dir.c_str());
    return 0;
  }
  for (const char* set : {"cube", "cylinder", "cheburashka", "cat-poses", "lion-poses", "horse-gallop", "samba"}) {
    const std::string path = dir + "/" + set;
    if (!std::filesystem::is_directory(path)) continue;
    const DAQM::Pose_set<> poses = DAQM::read_pose_set({path});
    for (const char* combine : {"reference", "max"}) row(set, poses, 5000., combine);
  }
  return 0;
}
