// The fields between the metric and the quads, each in a property map of the
// mesh, written into one PLY that ParaView opens: per vertex the cross field's
// direction and the lattice point of the position field, per face the metric's
// density (unit quads per unit area). The cross vector is one of unit length in the metric (so
// its length shows the quads' size along it). Only CGAL's own PLY writer is used: a
// Surface_mesh writes its double-valued property maps as PLY properties.
//   build/examples/fields_for_paraview [arm-fields.ply [CELLS]]
// In ParaView: open the file; a Calculator with cross_x*iHat+cross_y*jHat+cross_z*kHat gives
// the cross as a vector for the Glyph filter (and its 90-degree turn, normal x cross, the other
// arm); colour by density to see where the poses ask for more quads.
// The example reads the file back and checks that every value came through, that the crosses
// are tangent, and that the lattice points lie within a cell of their vertices.
#include <CGAL/deformation_aware_quad_meshing.h>

#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Surface_mesh/IO/PLY.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <fstream>
#include <iostream>
#include <string>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;
using Mesh = DAQM::Pose_set<>::Mesh;

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : "arm-fields.ply";
  const double cells = argc > 2 ? std::atof(argv[2]) : 1000.;
  DAQM::Pose_set<> poses = DAQM::make_arm_poses(4);
  Mesh& mesh = poses.reference_mesh();

  // The stages' inputs and outputs, each a property map of the reference mesh.
  auto metric = mesh.add_property_map<Mesh::Face_index, Eigen::Matrix3d>("f:metric").first;
  auto guidance = mesh.add_property_map<Mesh::Face_index, DAQM::Guidance_direction>("f:guidance").first;
  auto cross = mesh.add_property_map<Mesh::Vertex_index, Eigen::Vector3d>("v:cross_vector").first;
  auto lattice = mesh.add_property_map<Mesh::Vertex_index, Eigen::Vector3d>("v:lattice_point").first;
  DAQM::Approximate_maximum_combiner g_max;
  DAQM::compute_deformation_metric(mesh, poses, DAQM::Euclidean_metric(), g_max, DAQM::Curvature_guidance(), metric, guidance,
                                   DAQM::parameters::number_of_threads(2));
  const auto [cross_report, position_report] =
      DAQM::compute_fields(mesh, metric, guidance, cross, lattice, cells, DAQM::parameters::number_of_threads(2));

  // What the PLY holds: double maps named v:... and f:... (the writer drops the prefix).
  const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    auto c = mesh.add_property_map<Mesh::Vertex_index, double>(std::string("v:cross_") + axes[k]).first;
    auto l = mesh.add_property_map<Mesh::Vertex_index, double>(std::string("v:lattice_") + axes[k]).first;
    for (Mesh::Vertex_index v : mesh.vertices()) {
      c[v] = cross[v][k];
      l[v] = lattice[v][k];
    }
  }
  auto density = mesh.add_property_map<Mesh::Face_index, double>("f:density").first;
  double smallest = std::numeric_limits<double>::infinity();  // the metric's smallest tangent eigenvalue, for the check
  for (Mesh::Face_index f : mesh.faces()) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e(metric[f]);  // a world tensor: 0 along the normal
    density[f] = std::sqrt(std::max(e.eigenvalues()(1), 0.) * std::max(e.eigenvalues()(2), 0.));
    smallest = std::min(smallest, e.eigenvalues()(1));
  }
  if (!CGAL::IO::write_PLY(file, mesh, CGAL::parameters::use_binary_mode(true))) {  // binary: every bit kept
    std::cerr << file << ": cannot be written\n";
    return 1;
  }
  std::cout << file << ": " << mesh.number_of_vertices() << " vertices with cross_x/y/z and lattice_x/y/z, "
            << mesh.number_of_faces() << " faces with density; lattice scale " << position_report.lattice_scale
            << ", " << cross_report.singularities.size() << " cross singularities\n";

  // Read back as ParaView would, and check.
  Mesh back;
  std::ifstream in(file, std::ios::binary);  // the stream overload reads the properties too
  if (!CGAL::IO::read_PLY(in, back) || back.number_of_vertices() != mesh.number_of_vertices()) {
    std::cerr << file << ": cannot be read back\n";
    return 1;
  }
  auto normals = mesh.add_property_map<Mesh::Vertex_index, CGAL::Epick::Vector_3>("v:n").first;
  CGAL::Polygon_mesh_processing::compute_vertex_normals(mesh, normals);
  double farthest_lattice_point = 0., worst_tangent = 0.;
  bool same = true;
  for (int k = 0; k < 3; ++k) {
    const auto [c, has_c] = back.property_map<Mesh::Vertex_index, double>(std::string("v:cross_") + axes[k]);
    const auto [l, has_l] = back.property_map<Mesh::Vertex_index, double>(std::string("v:lattice_") + axes[k]);
    if (!has_c || !has_l) {
      std::cerr << file << ": no property cross_" << axes[k] << " or lattice_" << axes[k] << '\n';
      return 1;
    }
    for (Mesh::Vertex_index v : mesh.vertices()) same = same && c[v] == cross[v][k] && l[v] == lattice[v][k];
  }
  const auto [d, has_d] = back.property_map<Mesh::Face_index, double>("f:density");
  for (Mesh::Face_index f : mesh.faces()) same = same && has_d && d[f] == density[f];
  for (Mesh::Vertex_index v : mesh.vertices()) {
    const Eigen::Vector3d n(normals[v].x(), normals[v].y(), normals[v].z());
    const Eigen::Vector3d p(mesh.point(v).x(), mesh.point(v).y(), mesh.point(v).z());
    if (!(cross[v].norm() > 0.)) worst_tangent = 1.;
    else worst_tangent = std::max(worst_tangent, std::abs(n.normalized().dot(cross[v].normalized())));
    farthest_lattice_point = std::max(farthest_lattice_point, (lattice[v] - p).norm());
  }
  // A cell of the lattice is h long in the metric; in space its longest side
  // is h over the square root of the metric's smallest eigenvalue.
  const double longest_cell = position_report.lattice_scale / std::sqrt(smallest);
  std::cout << "read back " << (same ? "identical" : "DIFFERENT") << "; crosses tangent within " << worst_tangent << "; lattice points at most " << farthest_lattice_point
            << " from their vertices (longest cell " << longest_cell << ")\n";
  return same && worst_tangent < 0.2 && farthest_lattice_point <= longest_cell ? 0 : 1;
}
