// daqm fields: the cross and position fields on pose 0, for inspection.
#include "commands.h"

#include <CGAL/Deformation_aware_quad_meshing/deformation_metric.h>
#include <CGAL/Deformation_aware_quad_meshing/position_field.h>
#include <CGAL/Deformation_aware_quad_meshing/runtime_selection.h>

#include <CGAL/Surface_mesh/IO/PLY.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;

namespace daqm_tool {
namespace {

struct Fields_options : Pipeline_options {
  std::string out, report;
};

void run_fields(const Fields_options& o) {
  using Mesh = DAQM::Pose_set<>::Mesh;
  using V = Mesh::Vertex_index;
  using F = Mesh::Face_index;
  DAQM::Pose_set<> poses = DAQM::read_pose_set(o.poses);
  Mesh& mesh = poses.reference_mesh();
  auto metric = mesh.add_property_map<F, Eigen::Matrix3d>("f:daqm_metric").first;
  auto guidance = mesh.add_property_map<F, DAQM::Guidance_direction>("f:daqm_guidance").first;
  auto cross = mesh.add_property_map<V, Eigen::Vector3d>("v:daqm_cross").first;
  auto lattice_point = mesh.add_property_map<V, Eigen::Vector3d>("v:daqm_lattice_point").first;
  Progress_line progress(!o.quiet);
  DAQM::Any_combiner combiner(o.combine);
  const auto np = DAQM::parameters::crease_angle(o.crease, DAQM::parameters::number_of_threads(
      o.threads, DAQM::parameters::progress_callback(DAQM::Progress_callback(std::ref(progress)),
                                                     CGAL::parameters::random_seed(o.seed).number_of_iterations(o.iterations))));
  DAQM::compute_deformation_metric(mesh, poses, DAQM::Any_pose_metric(o.metric), combiner, DAQM::Any_guidance(o.guidance),
                                   metric, guidance, np);
  // --faces counts final quads: one midpoint subdivision makes about four per lattice cell.
  const auto [c, p] = DAQM::compute_fields(mesh, metric, guidance, cross, lattice_point, o.faces / 4., np);
  progress.finish();

  if (!o.out.empty()) {
    Mesh out_mesh;
    out_mesh = mesh;  // a copy without the Eigen-typed maps the PLY writer cannot store
    for (const char* n : {"f:daqm_metric", "f:daqm_guidance", "v:daqm_cross", "v:daqm_lattice_point"}) {
      if (auto m = out_mesh.property_map<F, Eigen::Matrix3d>(n); m.second) out_mesh.remove_property_map(m.first);
      if (auto m = out_mesh.property_map<F, DAQM::Guidance_direction>(n); m.second) out_mesh.remove_property_map(m.first);
      if (auto m = out_mesh.property_map<V, Eigen::Vector3d>(n); m.second) out_mesh.remove_property_map(m.first);
    }
    const char* names[6] = {"v:cross_x", "v:cross_y", "v:cross_z", "v:lattice_x", "v:lattice_y", "v:lattice_z"};
    std::array<Mesh::Property_map<V, double>, 6> vm;
    for (int k = 0; k < 6; ++k) vm[k] = out_mesh.add_property_map<V, double>(names[k], 0.).first;
    for (V v : mesh.vertices())
      for (int k = 0; k < 3; ++k) {
        vm[k][v] = cross[v][k];
        vm[3 + k][v] = lattice_point[v][k];
      }
    auto cross_index = out_mesh.add_property_map<F, int>("f:cross_quarter_index", 0).first;
    auto position_singular = out_mesh.add_property_map<F, int>("f:position_singular", 0).first;
    for (const auto& s : c.singularities) cross_index[F(std::uint32_t(s.face))] = s.quarter_index;
    for (std::size_t f : p.singular_faces) position_singular[F(std::uint32_t(f))] = 1;
    std::ofstream out(o.out, std::ios::binary);
    if (!out) throw DAQM::Input_error("cannot write " + o.out);
    CGAL::IO::set_binary_mode(out);
    if (!CGAL::IO::write_PLY(out, out_mesh)) throw DAQM::Input_error("failed writing " + o.out);
  }
  nlohmann::json j;
  j["lattice_scale"] = p.lattice_scale;
  j["levels"] = c.levels;
  j["index_sum_quarters"] = c.index_sum_quarters;
  for (const auto& s : c.singularities) j["cross_singularities"].push_back({{"face", s.face}, {"quarter_index", s.quarter_index}});
  j["position_singularities"] = p.singular_faces;
  j["energy_before"] = c.energy_before;
  j["energy_after"] = c.energy_after;
  if (!o.report.empty()) {
    std::ofstream out(o.report);
    if (!out) throw DAQM::Input_error("cannot write report " + o.report);
    out << j.dump(2) << '\n';
  }
  std::cout << "cross singularities " << c.singularities.size() << " (index sum " << c.index_sum_quarters
            << "/4), position singularities " << p.singular_faces.size() << ", lattice scale " << p.lattice_scale
            << ", levels " << c.levels << '\n';
  if (!o.out.empty()) std::cout << "fields written to " << o.out << '\n';
}

} // namespace

void add_fields_command(CLI::App& app) {
  auto o = std::make_shared<Fields_options>();
  auto* cmd = app.add_subcommand("fields", "Cross field and position field on pose 0 (per-vertex PLY properties) and "
                                           "their singularities");
  add_pipeline_options(cmd, *o);
  cmd->add_option("--out", o->out, "PLY: vertex cross_x/y/z and lattice_x/y/z, face cross_quarter_index and position_singular");
  cmd->add_option("--report", o->report, "JSON with the singularity lists and energies");
  cmd->callback([o] { run_fields(*o); });
}

} // namespace daqm_tool
