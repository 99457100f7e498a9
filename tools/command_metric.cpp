// daqm metric: poses in, combined metric and guidance field out (FIELDS.ply).
#include "commands.h"
#include "output_paths.h"
#include "reports.h"

#include <CGAL/Deformation_aware_quad_meshing/deformation_metric.h>
#include <CGAL/Deformation_aware_quad_meshing/field_io.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <numeric>
#include <fstream>
#include <iomanip>
#include <iostream>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;

namespace daqm_tool {
namespace {

struct Metric_options : Metric_choices, Pose_input {
  std::string out, report;
  bool quiet = false, stream = false;
  int threads = 0;
};

/// sqrt(lambda_max / lambda_min) of a tangent world tensor: the aspect ratio of its unit quads.
double anisotropy(const Eigen::Matrix3d& g) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(g, Eigen::EigenvaluesOnly);
  const double l1 = es.eigenvalues()[1], l2 = es.eigenvalues()[2];  // the normal's 0 is the smallest
  return l1 > 0. ? std::sqrt(l2 / l1) : 0.;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.;
  const std::size_t k = std::min(v.size() - 1, std::size_t(p * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

using Clock = std::chrono::steady_clock;

template <typename PoseRange>
void run_metric(const Metric_options& o, PoseRange& poses, Clock::time_point t0) {
  const double load_s = std::chrono::duration<double>(Clock::now() - t0).count();
  using Mesh = DAQM::Pose_set<>::Mesh;
  Mesh& mesh = poses.reference_mesh();
  auto metric_map = mesh.add_property_map<Mesh::Face_index, Eigen::Matrix3d>("f:daqm_metric").first;
  auto guidance_map = mesh.add_property_map<Mesh::Face_index, DAQM::Guidance_direction>("f:daqm_guidance").first;

  const DAQM::Any_pose_metric metric = o.pose_metric();
  const DAQM::Any_guidance guidance = o.orientation_guidance();
  DAQM::Any_combiner combiner = o.combiner();
  Progress_line progress(!o.quiet);
  const auto np = DAQM::parameters::number_of_threads(o.threads)
                      .progress_callback(DAQM::Progress_callback(std::ref(progress)))
                      .guidance_salient_threshold(o.salient)
                      .guidance_poses(o.guidance_poses);

  DAQM::Reference_combiner reference;
  DAQM::compute_deformation_metric(mesh, poses, metric, reference, DAQM::No_guidance(), metric_map, guidance_map, np);
  const double reference_complexity = DAQM::metric_complexity(mesh, metric_map);
  const DAQM::Deformation_metric_report r =
      DAQM::compute_deformation_metric(mesh, poses, metric, combiner, guidance, metric_map, guidance_map, np);
  const double complexity = DAQM::metric_complexity(mesh, metric_map);
  progress.finish();

  std::vector<double> aniso;
  double guided = 0.;
  for (auto f : mesh.faces()) {
    aniso.push_back(anisotropy(metric_map[f]));
    guided += guidance_map[f].weight > 0. ? 1. : 0.;
  }
  const double mean_aniso = aniso.empty() ? 0. : std::accumulate(aniso.begin(), aniso.end(), 0.) / double(aniso.size());

  double write_s = 0.;
  if (!o.out.empty()) {
    const auto tw = Clock::now();
    DAQM::write_field_ply(o.out, mesh, metric_map, guidance_map);
    write_s = std::chrono::duration<double>(Clock::now() - tw).count();
  }
  const double total_s = std::chrono::duration<double>(Clock::now() - t0).count();

  if (!o.report.empty()) {
    nlohmann::json j;
    j["input"] = {{"poses", r.poses}, {"vertices", r.vertices}, {"faces", r.faces}};
    j["input"]["files"] = pose_files(poses);
    if (o.repair) j["input"]["repair"] = repair_json(o);
    j["options"] = choices_json(o);
    j["options"]["threads"] = o.threads;
    j["timings_s"] = {{"load", load_s}, {"metric", r.seconds_total}, {"curvature", r.seconds_curvature},
                      {"write", write_s}, {"total", total_s}};
    j["passes"] = r.passes;
    j["complexity_sqrt_det"] = {{o.combine, complexity}, {"reference", reference_complexity}};
    j["anisotropy"] = {{"mean", mean_aniso}, {"median", percentile(aniso, 0.5)}, {"p95", percentile(aniso, 0.95)},
                       {"max", aniso.empty() ? 0. : *std::max_element(aniso.begin(), aniso.end())}};
    j["guided_faces"] = guided;
    j["guided_poses"] = r.guided_poses;
    j["degenerate_reference_faces"] = r.pose_faces.empty() ? 0 : r.pose_faces[0].degenerate_reference;
    j["filled_faces"] = r.filled_faces;
    j["skipped_contributions"] = r.skipped_contributions;
    for (std::size_t i = 0; i < r.pose_faces.size(); ++i)
      j["poses"].push_back({{"index", i}, {"file", poses.pose_name(i)}, {"valid", r.pose_faces[i].valid},
                            {"degenerate", r.pose_faces[i].degenerate}, {"flipped", r.pose_faces[i].flipped}});
    write_report(o.report, j);
  }

  std::size_t degenerate = 0, flipped = 0;
  for (const auto& c : r.pose_faces) { degenerate += c.degenerate; flipped += c.flipped; }
  std::cout << std::left << std::setw(34) << "poses / vertices / faces" << r.poses << " / " << r.vertices << " / "
            << r.faces << '\n'
            << std::setw(34) << "metric / combine / guidance" << o.metric << " / " << o.combine << " / " << o.guidance << '\n'
            << std::setw(34) << "unit quads (int sqrt det g dA)" << complexity << "  (reference pose only: "
            << reference_complexity << ", ratio " << complexity / reference_complexity << ")\n"
            << std::setw(34) << "anisotropy mean / p95 / max" << mean_aniso << " / " << percentile(aniso, 0.95) << " / "
            << (aniso.empty() ? 0. : *std::max_element(aniso.begin(), aniso.end())) << '\n'
            << std::setw(34) << "skipped face-poses (degen/flip)" << degenerate << " / " << flipped
            << "   degenerate reference faces: " << (r.pose_faces.empty() ? 0 : r.pose_faces[0].degenerate_reference) << '\n'
            << std::setw(34) << "guided poses" << r.guided_poses << '\n'
            << std::setw(34) << "passes / time" << r.passes << " / " << total_s << " s\n";
  if (!o.out.empty()) std::cout << std::setw(34) << "fields written to" << o.out << '\n';
}

void run_metric(Metric_options& o) {
  const auto t0 = Clock::now();
  if (o.stream) {
    DAQM::Pose_file_sequence<> poses = o.pose_sequence();
    run_metric(o, poses, t0);
  } else {
    DAQM::Pose_set<> poses = o.read_poses(o.threads);
    run_metric(o, poses, t0);
  }
}

} // namespace

void add_metric_command(CLI::App& app) {
  auto o = std::make_shared<Metric_options>();
  auto* cmd = app.add_subcommand("metric", "Combine the pose metrics on pose 0 into an extremal metric and an "
                                           "orientation guidance field (paper sections 4 and 5)");
  add_pose_input_options(cmd, *o);
  add_metric_choice_options(cmd, *o);
  cmd->add_option("--out", o->out, "Field file (PLY) with per-face g_xx..g_zz and d_x d_y d_z d_w")->check(writable_file());
  cmd->add_option("--report", o->report, "JSON report")->check(writable_file());
  cmd->add_option("--threads", o->threads, "Worker threads (0 = all cores)")->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet", o->quiet, "No progress line");
  cmd->add_flag("--stream", o->stream, "Read each pose from its file when needed instead of loading all (for long animations)");
  cmd->callback([o] { run_metric(*o); });
}

} // namespace daqm_tool
