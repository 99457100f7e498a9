// daqm evaluate: how well a quad mesh on pose 0 (made by daqm or any other tool) does in every pose.
#include "commands.h"
#include "reports.h"
#include "output_paths.h"

#include <CGAL/Deformation_aware_quad_meshing/field_io.h>

#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <filesystem>
#include <iostream>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;

namespace daqm_tool {
namespace {

struct Evaluate_options : Pose_input {
  std::string quad, report, csv, colors;
  double max_distance = 0.01, error_bound = 1e-4;
  std::size_t evaluated_poses = 0;  // 0: every pose
  int threads = 0;
  bool quiet = false;
};

using Mesh = DAQM::Pose_set<>::Mesh;

Mesh read_quad_mesh(const std::string& file) {
  if (!std::filesystem::is_regular_file(file)) throw DAQM::Input_error("quad mesh " + file + ": file not found");
  Mesh m;
  // read_polygon_mesh repairs and orients a soup that is not a valid mesh as read.
  if (!CGAL::IO::read_polygon_mesh(file, m) || m.is_empty())
    throw DAQM::Input_error("quad mesh " + file + ": not a readable polygon mesh (OBJ, OFF, PLY, STL, ...)");
  for (auto v : m.vertices())
    if (!std::isfinite(m.point(v).x()) || !std::isfinite(m.point(v).y()) || !std::isfinite(m.point(v).z()))
      throw DAQM::Input_error("quad mesh " + file + ": vertex " + std::to_string(std::size_t(v)) + " has a non-finite coordinate");
  return m;
}

/// k of the n poses, evenly spaced, the first and the last among them.
std::vector<std::string> evenly_spaced(const std::vector<std::string>& files, std::size_t k) {
  const std::size_t n = files.size();
  if (k >= n) return files;
  if (k == 1) return {files.front()};
  std::vector<std::string> kept;
  for (std::size_t j = 0; j < k; ++j) kept.push_back(files[(j * (n - 1) + (k - 1) / 2) / (k - 1)]);
  return kept;
}

void run_evaluate(Evaluate_options& o) {
  if (o.evaluated_poses > 0) {
    if (o.is_gltf()) throw DAQM::Input_error(o.poses[0] + ": --evaluate-poses takes pose files, not a glTF file");
    o.poses = evenly_spaced(DAQM::expand_pose_arguments(o.poses), o.evaluated_poses);
  }
  const DAQM::Pose_set<> poses = o.read_poses(o.threads);
  const Mesh quad = read_quad_mesh(o.quad);
  Progress_line progress(!o.quiet);
  const DAQM::Quad_mesh_evaluation e = DAQM::evaluate_quad_mesh(
      poses.reference_mesh(), poses, quad,
      DAQM::parameters::maximum_embedding_distance(o.max_distance)
          .hausdorff_error_bound(o.error_bound)
          .store_vertex_distances(!o.colors.empty())
          .number_of_threads(o.threads)
          .progress_callback(DAQM::Progress_callback(std::ref(progress))));
  progress.finish();
  const std::vector<std::string> files = pose_files(poses);

  if (!o.report.empty()) {
    nlohmann::json j;
    j["quad"] = counts_json(e.counts);
    j["quad"]["file"] = o.quad;
    if (o.repair) j["repair"] = repair_json(o);
    add_evaluation(j, e, files);
    write_report(o.report, j);
  }
  if (!o.csv.empty()) write_evaluation_csv(o.csv, e, files);
  if (!o.colors.empty()) {
    std::filesystem::create_directories(o.colors);
    double range = 0.;  // one scale for every pose, so colours compare across them
    for (const auto& p : e.poses)
      for (double d : p.input_vertex_distance) range = std::max(range, d);
    for (const auto& p : e.poses) {
      DAQM::write_vertex_scalar_ply((std::filesystem::path(o.colors) / DAQM::pose_file_name(p.index, e.poses.size(), ".ply")).string(), poses.reference_mesh(),
                                    poses.pose_point_map(p.index), p.input_vertex_distance, "distance", range, false);
    }
  }
  std::cout << "quad mesh " << o.quad << ": " << e.counts.faces << " faces (" << e.counts.quads << " quads), "
            << e.counts.vertices << " vertices, " << e.counts.irregular_vertices << " irregular, "
            << e.counts.boundary_edges << " boundary edges; off pose 0 by at most " << e.embedding_distance << '\n';
  print_evaluation(std::cout, e);
  if (!o.report.empty()) std::cout << "report written to " << o.report << '\n';
  if (!o.colors.empty()) std::cout << "input poses coloured by distance to the quad mesh written to " << o.colors << '\n';
}

} // namespace

void add_evaluate_command(CLI::App& app) {
  auto o = std::make_shared<Evaluate_options>();
  auto* cmd = app.add_subcommand("evaluate", "Distances and quad shape of a quad mesh on pose 0, deformed into every pose");
  cmd->add_option("--quad", o->quad, "Quad (or any polygon) mesh lying on pose 0; vertices are located by closest point")->required();
  add_pose_input_options(cmd, *o);
  cmd->add_option("--report", o->report, "JSON report")->check(writable_file());
  cmd->add_option("--csv", o->csv, "CSV, one row per pose")->check(writable_file());
  cmd->add_option("--colors", o->colors, "Folder for every input pose as PLY with its per-vertex distance to the quad mesh")->check(writable_folder());
  cmd->add_option("--max-distance", o->max_distance, "Largest accepted distance of a quad vertex from pose 0, relative to its bounding-box diagonal")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_option("--error-bound", o->error_bound, "Error bound of the Hausdorff distances, relative to the bounding-box diagonal")
      ->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--evaluate-poses", o->evaluated_poses,
                  "Only K of the pose files, evenly spaced, the first and the last among them (a preview of a long animation; "
                  "rows are numbered among those read, their files named in --report and --csv)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--threads", o->threads, "Worker threads (0 = all cores; the result does not depend on it)")->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet", o->quiet, "No progress line");
  cmd->callback([o] { run_evaluate(*o); });
}

} // namespace daqm_tool
