// The paper's experiments (section 7, Figs. 8-11) on the pose sets of
// ../shared/data: for each set, one quad mesh per combiner (reference,
// average, max, exact-max) and pose metric (euclidean, shape) at equal face
// count, each evaluated in every pose. Writes per set a CSV (one row per
// method and pose), a summary row per method (summary.md), the quad meshes,
// and per-vertex difference maps (reference minus max distance to the input)
// in three poses for plots and renders (run_experiments.sh draws them).
// When INSTANT_MESHES or QUADRIFLOW name binaries, their remesh of pose 0 at
// the same face count is evaluated through every pose as well.
#include <CGAL/deformation_aware_quad_meshing.h>

#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <CLI/CLI.hpp>

#include "peer_remesher.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;
namespace fs = std::filesystem;
using Mesh = DAQM::Pose_set<>::Mesh;
using Clock = std::chrono::steady_clock;

namespace {

struct Method_result {
  std::string name, metric, combine;
  DAQM::Quad_mesh_evaluation evaluation;
  double seconds = 0.;
};

struct Options {
  std::vector<std::string> sets = {"cube", "cylinder", "cheburashka", "cat-poses", "lion-poses", "horse-gallop", "samba"};
  std::string data, out = "experiments";
  double faces = 3000., crease = 0.;
  int threads = 0;
};

template <typename Measure>
double mean_over_poses(const DAQM::Quad_mesh_evaluation& e, const Measure& measure) {
  double s = 0.;
  for (const auto& p : e.poses) s += measure(p);
  return s / double(e.poses.size());
}

/// A peer remesher run on pose 0 as a user would, its output located on pose 0
/// by closest point and evaluated through every pose.
bool run_peer(const daqm_bench::Peer_remesher& p, const DAQM::Pose_set<>& poses, double faces, const fs::path& work,
              Method_result& r, int threads) {
  Mesh quad;
  if (!daqm_bench::run_peer_remesher(p, poses.reference_mesh(), faces, 0.01, work, quad, r.seconds)) return false;
  r.name = p.env;
  r.metric = "euclidean";
  r.combine = "pose 0 only";
  // Peers place vertices near, not on, the surface (QuadriFlow: up to 2 % of
  // the diagonal on horse-gallop): they are snapped onto pose 0 within 5 %.
  try {
    r.evaluation = DAQM::evaluate_quad_mesh(
        poses.reference_mesh(), poses, quad,
        DAQM::parameters::store_vertex_distances(true).number_of_threads(threads).maximum_embedding_distance(0.05));
  } catch (const DAQM::Input_error& e) {
    std::fprintf(stderr, "%s: not evaluated: %s\n", p.name, e.what());
    return false;
  }
  std::printf("%s: %zu faces, snapped onto pose 0 by at most %.4f of the diagonal, %.1f s\n", p.name,
              r.evaluation.counts.faces, r.evaluation.embedding_distance / r.evaluation.bounding_box_diagonal, r.seconds);
  return true;
}

void write_csv(const fs::path& file, const std::vector<Method_result>& results) {
  std::ofstream out(file);
  out << "method,metric,combine,faces,quads,irregular_vertices,pose";
  for (const auto& measure : DAQM::named_measures({})) out << ',' << measure.first;
  out << '\n';
  out.precision(8);
  for (const auto& r : results)
    for (const auto& p : r.evaluation.poses) {
      out << r.name << ',' << r.metric << ',' << r.combine << ',' << r.evaluation.counts.faces << ','
          << r.evaluation.counts.quads << ',' << r.evaluation.counts.irregular_vertices << ',' << p.index;
      for (const auto& measure : DAQM::named_measures(p)) out << ',' << measure.second;
      out << '\n';
    }
}

/// Reference-pose mesh minus extremal mesh, per input vertex, in three poses:
/// positive (red) where the mesh made for pose 0 alone is farther from the input.
void write_difference_maps(const fs::path& dir, const std::string& set, const DAQM::Pose_set<>& poses,
                           const Method_result& a, const Method_result& b) {
  const std::size_t n = poses.number_of_poses();
  std::vector<std::size_t> shown = {0, a.evaluation.worst_hausdorff_pose, n - 1};
  std::sort(shown.begin(), shown.end());
  shown.erase(std::unique(shown.begin(), shown.end()), shown.end());
  // Colours saturate at the 95th percentile of |difference|: a few extreme
  // vertices would otherwise wash every other region out to white.
  std::vector<double> magnitude;
  for (std::size_t i : shown)
    for (std::size_t v = 0; v < poses.reference_mesh().number_of_vertices(); ++v)
      magnitude.push_back(std::abs(a.evaluation.poses[i].input_vertex_distance[v] - b.evaluation.poses[i].input_vertex_distance[v]));
  const double range = DAQM::internal::percentile(magnitude, 0.95);
  for (std::size_t i : shown) {
    std::vector<double> diff(poses.reference_mesh().number_of_vertices());
    for (std::size_t v = 0; v < diff.size(); ++v)
      diff[v] = a.evaluation.poses[i].input_vertex_distance[v] - b.evaluation.poses[i].input_vertex_distance[v];
    char name[96];
    std::snprintf(name, sizeof name, "%s-diff-%s-%04zu.ply", set.c_str(), a.metric.c_str(), i);
    DAQM::write_vertex_scalar_ply((dir / name).string(), poses.reference_mesh(), poses.pose_point_map(i), diff,
                                  "distance_difference", range, true);
  }
}

void run_set(const Options& o, const std::string& set, std::ofstream& summary) {
  const fs::path path = fs::path(o.data) / set;
  if (!fs::is_directory(path)) {
    std::printf("%s: absent, skipped\n", path.string().c_str());
    return;
  }
  const DAQM::Pose_set<> poses = DAQM::read_pose_set({path.string()});
  const Mesh& ref = poses.reference_mesh();
  const fs::path dir = fs::path(o.out);
  std::vector<Method_result> results;
  for (const char* metric : {"euclidean", "shape"})
    for (const char* combine : {"reference", "average", "max", "exact-max"}) {
      Method_result r;
      r.name = std::string(combine) + "/" + metric;
      r.metric = metric;
      r.combine = combine;
      Mesh quad;
      const auto t0 = Clock::now();
      const auto q = DAQM::quadrangulate_poses(
          ref, poses, quad,
          DAQM::parameters::pose_metric(DAQM::Any_pose_metric(metric))
              .extremal_combiner(DAQM::Any_combiner(combine))
              .number_of_output_faces(o.faces)
              .face_count_tolerance(0.01)
              .crease_angle(o.crease)
              .number_of_threads(o.threads));
      r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      r.evaluation = DAQM::evaluate_quad_mesh(ref, poses, quad, q.embedding,
                                              DAQM::parameters::store_vertex_distances(true).number_of_threads(o.threads));
      CGAL::IO::write_polygon_mesh((dir / (set + "-" + combine + "-" + metric + ".obj")).string(), quad,
                                   CGAL::parameters::stream_precision(17));
      // The same mesh in the last pose, to render beside the other methods (Fig. 8, right).
      Mesh moved = quad;
      DAQM::deform_to_pose(q.embedding, ref, poses.pose_point_map(poses.number_of_poses() - 1), moved, moved.points());
      CGAL::IO::write_polygon_mesh((dir / (set + "-" + combine + "-" + metric + "-last.obj")).string(), moved,
                                   CGAL::parameters::stream_precision(17));
      std::printf("%-13s %-20s %5zu faces  worst H/diag %.4f  worst angle dev %.2f  %.1f s\n", set.c_str(), r.name.c_str(),
                  r.evaluation.counts.faces, r.evaluation.worst.hausdorff_relative,
                  r.evaluation.worst.shape.corner_angle_deviation_mean_deg, r.seconds);
      std::fflush(stdout);
      results.push_back(std::move(r));
    }
  for (const auto& p : daqm_bench::peer_remeshers) {
    Method_result peer;
    if (run_peer(p, poses, o.faces, dir, peer, o.threads)) results.push_back(std::move(peer));
  }

  write_csv(dir / (set + ".csv"), results);
  for (int m = 0; m < 2; ++m) write_difference_maps(dir, set, poses, results[4 * m], results[4 * m + 2]);

  std::size_t lo = results[0].evaluation.counts.faces, hi = lo;
  for (std::size_t k = 0; k < 8; ++k) {
    lo = std::min(lo, results[k].evaluation.counts.faces);
    hi = std::max(hi, results[k].evaluation.counts.faces);
  }
  for (const auto& r : results) {
    const auto& e = r.evaluation;
    char line[400];
    std::snprintf(line, sizeof line, "| %s | %zu | %s | %zu | %zu | %.4f | %.4f | %.5f | %.2f | %.2f | %.3f | %.1f |\n",
                  set.c_str(), poses.number_of_poses(), r.name.c_str(), e.counts.faces, e.counts.irregular_vertices,
                  e.worst.hausdorff_relative, mean_over_poses(e, [](const auto& p) { return p.hausdorff_relative; }),
                  mean_over_poses(e, [](const auto& p) { return p.mean_distance_relative; }),
                  e.worst.shape.corner_angle_deviation_mean_deg,
                  mean_over_poses(e, [](const auto& p) { return p.shape.corner_angle_deviation_mean_deg; }),
                  e.worst.shape.scaled_jacobian_p5,
                  r.seconds);
    summary << line;
  }
  summary << "| " << set << " | | face-count spread of the 8 meshes: " << 100. * (double(hi) / double(lo) - 1.)
          << " % | | | | | | | | | |\n";
  summary.flush();
}

} // namespace

int main(int argc, char** argv) {
  Options o;
  const char* env = std::getenv("DAQM_DATA_DIR");
  o.data = env ? env : DAQM_DEFAULT_DATA_DIR;
  CLI::App app{"The paper's experiments: every combiner and metric at equal face count, evaluated in every pose"};
  app.add_option("sets", o.sets, "Pose sets (folders of the data directory)")->capture_default_str();
  app.add_option("--data", o.data, "Data directory")->capture_default_str();
  app.add_option("--out", o.out, "Output folder")->capture_default_str();
  app.add_option("--faces", o.faces, "Faces of every quad mesh")->capture_default_str();
  app.add_option("--crease", o.crease, "Crease angle in degrees (0 = none, as in the paper)")->capture_default_str();
  app.add_option("--threads", o.threads, "Worker threads (0 = all cores)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (!fs::is_directory(o.data)) {
    std::printf("%s absent: nothing to do\n", o.data.c_str());
    return 0;
  }
  fs::create_directories(o.out);
  std::ofstream summary(fs::path(o.out) / "summary.md");
  summary << "| set | poses | method (combine/metric) | faces | irregular | worst H/diag | mean H/diag | mean dist/diag "
             "| worst angle dev (deg) | mean angle dev (deg) | worst SJ p5 | remesh s |\n"
             "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  try {
    for (const auto& set : o.sets) run_set(o, set, summary);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_experiments: %s\n", e.what());
    return 1;
  }
  std::printf("wrote %s\n", (fs::path(o.out) / "summary.md").string().c_str());
  return 0;
}
