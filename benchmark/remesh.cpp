// Timed driver: the whole remesh per stage (metric, fields, extraction) on a
// generated 200k-face mesh at 10 000 quads and on every set of ../shared/data
// (skipped when absent), next to Instant Meshes when INSTANT_MESHES names its
// binary. Prints a Markdown table; run by hand, timings are noisy.
#include <CGAL/deformation_aware_quad_meshing.h>

#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;
using Mesh = DAQM::Pose_set<>::Mesh;
using Clock = std::chrono::steady_clock;

namespace {

long euler(const Mesh& m) { return long(m.number_of_vertices()) - long(m.number_of_edges()) + long(m.number_of_faces()); }

void row(const std::string& name, const DAQM::Pose_set<>& poses, double faces, const char* combine) {
  const Mesh& ref = poses.reference_mesh();
  Mesh quad;
  const auto t0 = Clock::now();
  const auto r = DAQM::quadrangulate_poses(
      ref, poses, quad,
      DAQM::parameters::extremal_combiner(DAQM::Any_combiner(combine),
                                          DAQM::parameters::number_of_output_faces(faces)));
  const double total = std::chrono::duration<double>(Clock::now() - t0).count();
  const DAQM::Mesh_element_counts c = DAQM::count_mesh_elements(quad);
  const bool valid = CGAL::is_valid_polygon_mesh(quad) && c.non_manifold_vertices == 0 &&
                     c.euler_characteristic == euler(ref) && c.quads == c.faces;
  std::printf("| %s | %zu x %zu | %s | %.0f | %zu | %zu | %s | %.2f | %.2f | %.2f | %.2f |", name.c_str(),
              ref.number_of_faces(), poses.number_of_poses(), combine, faces, c.faces, c.irregular_vertices, valid ? "yes" : "NO",
              r.report.seconds_metric, r.report.seconds_fields, r.report.seconds_extraction, total);
  if (const char* im = std::getenv("INSTANT_MESHES")) {
    const std::string in = "/tmp/daqm_bench_in.obj", out = "/tmp/daqm_bench_im.obj";
    CGAL::IO::write_polygon_mesh(in, ref, CGAL::parameters::stream_precision(17));
    const std::string cmd = std::string(im) + " -o " + out + " -f " + std::to_string(long(faces)) + " " + in + " > /dev/null 2>&1";
    const auto t1 = Clock::now();
    const int status = std::system(cmd.c_str());
    const double im_s = std::chrono::duration<double>(Clock::now() - t1).count();
    Mesh imq;
    if (status == 0 && CGAL::IO::read_polygon_mesh(out, imq)) {
      const DAQM::Mesh_element_counts ci = DAQM::count_mesh_elements(imq);
      std::printf(" IM %.2f s, %zu faces, %zu irregular, ratio %.2f |", im_s, ci.faces, ci.irregular_vertices, total / im_s);
    } else {
      std::printf(" IM failed |");
    }
  }
  std::printf("\n");
  std::fflush(stdout);
}

} // namespace

int main() {
  std::printf("| set | faces x poses | combine | target | quads | irregular | valid | metric s | fields s | extraction s | total s |%s\n",
              std::getenv("INSTANT_MESHES") ? " Instant Meshes |" : "");
  std::printf("|---|---|---|---:|---:|---:|---|---:|---:|---:|---:|%s\n", std::getenv("INSTANT_MESHES") ? "---|" : "");
  {
    // The generated case: the example arm, finer rings, two Loop subdivisions (213k faces), one pose.
    DAQM::Arm_example a;
    a.around = 64;
    a.along = 80;
    Mesh m = DAQM::make_arm_poses(1, a).reference_mesh();
    CGAL::Subdivision_method_3::Loop_subdivision(m, CGAL::parameters::number_of_iterations(2));
    const DAQM::Pose_set<> single(m, "loop arm");
    row("arm, Loop x2", single, 10000., "reference");
  }
  const char* env = std::getenv("DAQM_DATA_DIR");
  const std::string dir = env ? env : DAQM_DEFAULT_DATA_DIR;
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
