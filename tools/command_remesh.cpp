// daqm remesh: poses in, one quad mesh with static connectivity out, in every pose.
#include "commands.h"
#include "reports.h"
#include "output_paths.h"
#include "pipeline.h"

#include <CGAL/Deformation_aware_quad_meshing/field_io.h>
#include <CGAL/Deformation_aware_quad_meshing/gltf_io.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;

namespace daqm_tool {
namespace {

struct Remesh_options : Pipeline_options {
  std::string out, poses_out, gltf, report;
  double gltf_fps = 24.;
  bool quad_dominant = false, evaluate = false;
};

using Mesh = DAQM::Pose_set<>::Mesh;
using Clock = std::chrono::steady_clock;

void write_mesh(const std::string& file, const Mesh& m) {
  if (!CGAL::IO::write_polygon_mesh(file, m, CGAL::parameters::stream_precision(17)))
    throw DAQM::Input_error("cannot write " + file);
}

void run_remesh(Remesh_options& o) {
  const auto t0 = Clock::now();
  const DAQM::Pose_set<> poses = o.read_poses(o.threads);
  const double load_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const Mesh& ref = poses.reference_mesh();

  Progress_line progress(!o.quiet);
  Mesh quad;
  const auto result = run_pipeline(o, ref, poses, quad, o.quad_dominant, false, progress);
  progress.finish();
  const DAQM::Quadrangulation_report& r = result.report;

  if (!o.out.empty()) write_mesh(o.out, quad);
  if (!o.poses_out.empty()) {
    std::filesystem::create_directories(o.poses_out);
    Mesh moved = quad;
    for (std::size_t i = 0; i < poses.number_of_poses(); ++i) {
      DAQM::deform_to_pose(result.embedding, ref, poses.pose_point_map(i), moved, moved.points());
      write_mesh((std::filesystem::path(o.poses_out) / DAQM::pose_file_name(i, poses.number_of_poses(), ".obj")).string(), moved);
    }
  }
  if (!o.gltf.empty()) {
    DAQM::Gltf_options g;
    g.frames_per_second = o.gltf_fps;
    for (std::size_t i = 1; i < poses.number_of_poses(); ++i)
      g.target_names.push_back(std::filesystem::path(poses.pose_name(i)).filename().string());
    DAQM::write_gltf(o.gltf, quad, DAQM::Transferred_poses(result.embedding, ref, poses, quad), g);
  }
  const double total_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const nlohmann::json counts = counts_json(DAQM::count_mesh_elements(quad));
  DAQM::Quad_mesh_evaluation evaluation;
  if (o.evaluate) {
    Progress_line evaluation_progress(!o.quiet);
    evaluation = DAQM::evaluate_quad_mesh(ref, poses, quad, result.embedding,
                                          DAQM::parameters::number_of_threads(o.threads).progress_callback(
                                              DAQM::Progress_callback(std::ref(evaluation_progress))));
  }
  const double evaluation_s = std::chrono::duration<double>(Clock::now() - t0).count() - total_s;
  if (!o.report.empty()) {
    nlohmann::json j;
    j["input"] = {{"poses", poses.number_of_poses()}, {"vertices", ref.number_of_vertices()}, {"faces", ref.number_of_faces()}};
    if (o.repair) j["input"]["repair"] = repair_json(o);
    j["options"] = choices_json(o);
    j["options"].update({{"faces", o.faces}, {"quad_dominant", o.quad_dominant}, {"crease", o.crease}, {"quads_around", o.quads_around}, {"max_stretch", o.max_stretch}, {"seed", o.seed},
                         {"threads", o.threads}});
    j["output"] = counts;
    j["fields"] = {{"refinement_levels", r.refinement_levels}, {"vertices", r.field_vertices},
                   {"coarse_reference_vertices", r.coarse_reference_vertices},
                   {"thin_part_faces", r.thin_part_faces}, {"thin_part_share", r.thin_part_share},
                   {"lattice_scale", r.position_field.lattice_scale}, {"sizing_attempts", r.sizing_attempts()},
                   {"attempt_faces", r.attempt_faces}, {"attempt_scales", r.attempt_scales},
                   {"cross_singularities", r.cross_field.singularities.size()},
                   {"position_singularities", r.position_field.singular_faces.size()}};
    const auto& ip = r.integer_parametrization;
    j["integer_parametrization"] = {{"position_singularities_before", ip.position_singularities_before},
                                    {"position_singularities_after", ip.position_singularities_after},
                                    {"cross_singular_faces", ip.cross_singular_faces}, {"cut_edges", ip.combed_rotations},
                                    {"unit_moves", ip.unit_moves}, {"edge_changes", ip.edge_changes},
                                    {"unresolved_units", ip.unresolved_units}, {"vertex_moves", ip.vertex_moves},
                                    {"islands_joined", ip.islands_joined}, {"long_edges_before", ip.long_edges_before},
                                    {"long_edges", ip.long_edges}, {"flipped_faces_before", ip.flipped_faces_before},
                                    {"flipped_faces", ip.flipped_faces},
                                    {"singularities_off_corners_before", ip.singularities_off_corners_before},
                                    {"singularities_off_corners", ip.singularities_off_corners},
                                    {"lattice_cells_before", ip.lattice_cells_before}, {"lattice_cells", ip.lattice_cells},
                                    {"steered_moves", ip.steered_moves}, {"largest_steering", ip.largest_steering}};
    const auto& x = r.extraction;
    j["extraction"] = {{"quads", x.quads}, {"triangles", x.triangles}, {"other_faces", x.other_faces},
                       {"collapsed_edges", x.collapsed_edges}, {"refused_collapses", x.refused_collapses},
                       {"cell_joins", x.cell_joins}, {"other_joins", x.other_joins}, {"mended_strips", x.mended_strips},
                       {"mended_at_boundary", x.mended_at_boundary}, {"unmended_triangles", x.unmended_triangles}};
    const auto& c = r.cleanup;
    j["cleanup"] = {{"doublets", c.doublets}, {"diagonal_collapses", c.diagonal_collapses},
                    {"edge_rotations", c.edge_rotations}, {"vertex_splits", c.vertex_splits}, {"passes", c.passes},
                    {"relaxed_vertices", c.relaxed_vertices}, {"settled_vertices", c.settled_vertices},
                    {"slid_boundary_vertices", c.slid_boundary_vertices},
                    {"boundary_vertices_put_on_their_lip", c.boundary_vertices_put_on_their_lip},
                    {"untangled_vertices", c.untangled_vertices},
                    {"mended_folds", c.mended_folds},
                    {"captured_points", c.captured_points},
                    {"valence_energy_before", c.valence_energy_before},
                    {"valence_energy_after", c.valence_energy_after}, {"reverted", c.reverted}};
    j["timings_s"] = {{"load", load_s}, {"metric", r.seconds_metric}, {"fields", r.seconds_fields},
                      {"extraction", r.seconds_extraction}, {"total", total_s}};
    if (o.evaluate) {
      add_evaluation(j, evaluation, pose_files(poses));
      j["timings_s"]["evaluation"] = evaluation_s;
    }
    write_report(o.report, j);
  }
  std::cout << std::left << std::setw(32) << "input poses / vertices / faces" << poses.number_of_poses() << " / "
            << ref.number_of_vertices() << " / " << ref.number_of_faces() << '\n'
            << std::setw(32) << "metric / combine / guidance" << o.metric << " / " << o.combine << " / " << o.guidance << '\n'
            << std::setw(32) << "quad mesh faces / target" << counts["faces"] << " / " << o.faces << "  (quads "
            << counts["quads"] << ", vertices " << counts["vertices"] << ", irregular " << counts["irregular_vertices"] << ")\n"
            << std::setw(32) << "boundary edges / euler" << counts["boundary_edges"] << " / " << counts["euler_characteristic"]
            << "  (input euler " << long(ref.number_of_vertices()) - long(ref.number_of_edges()) + long(ref.number_of_faces()) << ")\n"
            << std::setw(32) << "time metric / fields / extract" << r.seconds_metric << " / " << r.seconds_fields << " / "
            << r.seconds_extraction << " s (total " << total_s << " s)\n";
  if (o.evaluate) print_evaluation(std::cout, evaluation);
  if (!o.out.empty()) std::cout << std::setw(32) << "quad mesh written to" << o.out << '\n';
  if (!o.poses_out.empty()) std::cout << std::setw(32) << "every pose written to" << o.poses_out << '\n';
  if (!o.gltf.empty()) std::cout << std::setw(32) << "glTF with morph targets" << o.gltf << '\n';
}

} // namespace

void add_remesh_command(CLI::App& app) {
  auto o = std::make_shared<Remesh_options>();
  auto* cmd = app.add_subcommand("remesh", "One quad mesh with static connectivity for every pose (the whole pipeline)");
  add_pipeline_options(cmd, *o);
  cmd->add_flag("--quad-dominant", o->quad_dominant, "Keep the triangles left by the extraction (no local mending into quads)");
  cmd->add_option("--out", o->out, "Quad mesh on pose 0 (OBJ, PLY, OFF)")->check(writable_file({".obj", ".ply", ".off"}));
  cmd->add_option("--poses-out", o->poses_out, "Folder for the quad mesh in every pose (0000.obj, ...)")->check(writable_folder());
  cmd->add_option("--gltf", o->gltf, "Binary glTF: the quad mesh (quads split in two) with one morph target per pose "
                                     "and an animation playing them")->check(writable_file({".glb"}));
  cmd->add_option("--gltf-fps", o->gltf_fps, "Poses per second of the glTF animation")->capture_default_str()->check(CLI::Range(1e-3, 1e6));
  cmd->add_option("--report", o->report, "JSON report")->check(writable_file());
  cmd->add_flag("--evaluate", o->evaluate, "Evaluate the quad mesh in every pose (as daqm evaluate) and add it to the report");
  cmd->callback([o] { run_remesh(*o); });
}

} // namespace daqm_tool
