// The commands' JSON reports and the CSV of an evaluation (`daqm evaluate`
// and `daqm remesh --evaluate` share it).
#ifndef DAQM_TOOLS_REPORTS_H
#define DAQM_TOOLS_REPORTS_H

#include "commands.h"

#include <CGAL/Deformation_aware_quad_meshing/evaluation.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

namespace daqm_tool {

/// Writes `report` to `file` (already checked writable by the option).
inline void write_report(const std::string& file, const nlohmann::json& report) {
  std::ofstream out(file);
  if (!out) throw CGAL::Deformation_aware_quad_meshing::Input_error("cannot write report " + file);
  out << report.dump(2) << '\n';
  if (!out) throw CGAL::Deformation_aware_quad_meshing::Input_error("failed writing report " + file);
}

/// The metric stage's choices as a report's "options" start.
inline nlohmann::json choices_json(const Metric_choices& o) {
  return {{"metric", o.metric},           {"combine", o.combine},           {"guidance", o.guidance},
          {"salient_threshold", o.salient}, {"guidance_poses", o.guidance_poses}, {"conservative", o.conservative}, {"regularization", o.regularization},
          {"uniform_scale", o.uniform_scale}, {"blend", o.blend}};
}

/// What `--repair` changed (written only when it was asked for).
inline nlohmann::json repair_json(const Pose_input& o) {
  const auto& r = o.repair_report;
  nlohmann::json j = {{"changed", r.changed()}, {"coincident_kept_apart", r.coincident_kept_apart}};
  for (const auto& c : r.changes()) j[c.key] = r.*c.count;
  return j;
}

inline nlohmann::json counts_json(const CGAL::Deformation_aware_quad_meshing::Mesh_element_counts& c) {
  return {{"faces", c.faces}, {"quads", c.quads}, {"triangles", c.triangles}, {"other_faces", c.other_faces},
          {"vertices", c.vertices}, {"irregular_vertices", c.irregular_vertices}, {"boundary_edges", c.boundary_edges},
          {"non_manifold_edges", c.non_manifold_edges}, {"non_manifold_vertices", c.non_manifold_vertices},
          {"euler_characteristic", c.euler_characteristic}};
}

inline nlohmann::json measures_json(const CGAL::Deformation_aware_quad_meshing::Pose_evaluation& p) {
  nlohmann::json j;
  for (const auto& [name, value] : CGAL::Deformation_aware_quad_meshing::named_measures(p)) j[name] = value;
  j["folded_quads"] = p.shape.folded_quads;  // counts as integers, not as the measures' doubles
  j["quads_below_0_2"] = p.shape.poor_quads;
  j["worst_quads"] = p.shape.worst_quads;
  return j;
}

/// The pose files of a pose range (`Pose_set`, `Pose_file_sequence`), in pose order.
template <typename PoseRange>
std::vector<std::string> pose_files(const PoseRange& poses) {
  std::vector<std::string> files;
  for (std::size_t i = 0; i < poses.number_of_poses(); ++i) files.push_back(poses.pose_name(i));
  return files;
}

/// Adds "poses", "worst" and the measuring conventions to `report`.
inline void add_evaluation(nlohmann::json& report, const CGAL::Deformation_aware_quad_meshing::Quad_mesh_evaluation& e,
                           const std::vector<std::string>& files) {
  nlohmann::json poses = nlohmann::json::array();
  for (const auto& p : e.poses) {
    nlohmann::json j = measures_json(p);
    j["index"] = p.index;
    j["file"] = p.index < files.size() ? files[p.index] : std::string();
    poses.push_back(j);
  }
  report["poses"] = poses;
  report["worst"] = measures_json(e.worst);
  report["worst"]["hausdorff_pose"] = e.worst_hausdorff_pose;
  report["worst"]["shape_pose"] = e.worst_shape_pose;
  report["evaluation"] = {{"bounding_box_diagonal", e.bounding_box_diagonal},
                          {"embedding_distance", e.embedding_distance},
                          {"hausdorff_error_bound", e.worst.distance.error_bound},
                          {"triangulation", "quads split along the shorter diagonal in each pose"}};
}

inline void write_evaluation_csv(const std::string& file, const CGAL::Deformation_aware_quad_meshing::Quad_mesh_evaluation& e,
                                 const std::vector<std::string>& files) {
  std::ofstream out(file);
  if (!out) throw CGAL::Deformation_aware_quad_meshing::Input_error("cannot write " + file);
  out << "index,file";
  for (const auto& measure : CGAL::Deformation_aware_quad_meshing::named_measures({})) out << ',' << measure.first;
  out << '\n';
  out.precision(10);
  for (const auto& p : e.poses) {
    out << p.index << ',' << (p.index < files.size() ? files[p.index] : std::string());
    for (const auto& measure : CGAL::Deformation_aware_quad_meshing::named_measures(p)) out << ',' << measure.second;
    out << '\n';
  }
}

/// The per-pose table a user reads first.
inline void print_evaluation(std::ostream& out, const CGAL::Deformation_aware_quad_meshing::Quad_mesh_evaluation& e) {
  char line[160];
  out << "pose  hausdorff/diag  mean/diag   angle dev mean / p95 (deg)  min angle  scaled jacobian min / p5  folded  < 0.2\n";
  auto row = [&](const std::string& label, const CGAL::Deformation_aware_quad_meshing::Pose_evaluation& p) {
    std::snprintf(line, sizeof line, "%-5s %14.3e  %9.3e   %8.2f / %-8.2f            %7.2f    %7.3f / %-5.3f        %6zu  %5zu\n",
                  label.c_str(), p.hausdorff_relative, p.mean_distance_relative, p.shape.corner_angle_deviation_mean_deg,
                  p.shape.corner_angle_deviation_p95_deg, p.shape.min_angle_deg, p.shape.scaled_jacobian_min,
                  p.shape.scaled_jacobian_p5, p.shape.folded_quads, p.shape.poor_quads);
    out << line;
  };
  for (const auto& p : e.poses) row(std::to_string(p.index), p);
  row("worst", e.worst);
}

} // namespace daqm_tool

#endif
