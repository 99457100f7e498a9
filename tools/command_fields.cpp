// daqm fields: the refined reference and the fields `daqm remesh` extracts its
// quad mesh from (the same pipeline call), for inspection.
#include "commands.h"
#include "output_paths.h"
#include "pipeline.h"
#include "reports.h"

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

using Mesh = DAQM::Pose_set<>::Mesh;
using V = Mesh::Vertex_index;
using F = Mesh::Face_index;

void write_fields_ply(const std::string& file, const DAQM::Quadrangulation_fields& s) {
  Mesh m;
  for (const Eigen::Vector3d& p : s.points) m.add_vertex(Mesh::Point(p.x(), p.y(), p.z()));
  for (const auto& t : s.triangles) m.add_face(V(t[0]), V(t[1]), V(t[2]));
  const char* names[6] = {"v:cross_x", "v:cross_y", "v:cross_z", "v:lattice_x", "v:lattice_y", "v:lattice_z"};
  std::array<Mesh::Property_map<V, double>, 6> vm;
  for (int k = 0; k < 6; ++k) vm[k] = m.add_property_map<V, double>(names[k], 0.).first;
  for (V v : m.vertices())
    for (int k = 0; k < 3; ++k) {
      vm[k][v] = s.cross[v][k];
      vm[3 + k][v] = s.lattice_point[v][k];
    }
  auto cross_singular = m.add_property_map<F, int>("f:cross_singular", 0).first;
  auto position_singular = m.add_property_map<F, int>("f:position_singular", 0).first;
  auto parent = m.add_property_map<F, int>("f:input_face", 0).first;
  for (F f : m.faces()) {
    cross_singular[f] = s.cross_singular[f];
    position_singular[f] = s.position_singular[f];
    parent[f] = int(s.parent[f]);
  }
  std::ofstream out(file, std::ios::binary);
  if (!out) throw DAQM::Input_error("cannot write " + file);
  CGAL::IO::set_binary_mode(out);
  if (!CGAL::IO::write_PLY(out, m)) throw DAQM::Input_error("failed writing " + file);
}

void run_fields(Fields_options& o) {
  const DAQM::Pose_set<> poses = o.read_poses(o.threads);
  Progress_line progress(!o.quiet);
  Mesh quad;
  const auto result = run_pipeline(o, poses.reference_mesh(), poses, quad, false, true, progress);
  progress.finish();
  const DAQM::Quadrangulation_report& r = result.report;
  const auto& c = r.cross_field;
  const auto& ip = r.integer_parametrization;
  if (!o.out.empty()) write_fields_ply(o.out, result.fields);
  nlohmann::json j;
  if (o.repair) j["repair"] = repair_json(o);
  j["lattice_scale"] = r.position_field.lattice_scale;
  j["refinement_levels"] = r.refinement_levels;
  j["coarse_reference_vertices"] = r.coarse_reference_vertices;
  j["levels"] = c.levels;
  j["index_sum_quarters"] = c.index_sum_quarters;
  for (const auto& s : c.singularities) j["cross_singularities"].push_back({{"face", s.face}, {"quarter_index", s.quarter_index}});
  j["position_singularities"] = r.position_field.singular_faces;
  j["position_singularities_after"] = ip.position_singularities_after;
  j["energy_before"] = c.energy_before;
  j["energy_after"] = c.energy_after;
  if (!o.report.empty()) write_report(o.report, j);
  std::cout << "cross singularities " << c.singularities.size() << " (index sum " << c.index_sum_quarters
            << "/4), position singularities " << ip.position_singularities_before << " before the integer step, "
            << ip.position_singularities_after << " after; lattice scale " << r.position_field.lattice_scale
            << ", levels " << c.levels << ", refined faces " << result.fields.triangles.size() << '\n';
  if (!o.out.empty()) std::cout << "fields written to " << o.out << '\n';
}

} // namespace

void add_fields_command(CLI::App& app) {
  auto o = std::make_shared<Fields_options>();
  auto* cmd = app.add_subcommand("fields", "The refined reference and the fields daqm remesh extracts from (per-vertex "
                                           "PLY properties) and their singularities");
  add_pipeline_options(cmd, *o);
  cmd->add_option("--out", o->out, "PLY: vertex cross_x/y/z and lattice_x/y/z, face cross_singular, position_singular, input_face")->check(writable_file());
  cmd->add_option("--report", o->report, "JSON with the singularity lists and energies")->check(writable_file());
  cmd->callback([o] { run_fields(*o); });
}

} // namespace daqm_tool
