// Writes the reference pose of the bundled arm with its curvature-guided
// cross field (reference metric, so crosses are orthogonal in the picture) as small glyphs (two thin strips per vertex, lifted off the
// surface) into one PLY with vertex colours, ready for a renderer:
//   build/examples/cross_field_render arm-cross.ply
//   xvfb-run -a f3d arm-cross.ply --scalars --comp=-2 --output arm-cross.png --resolution 1200,800
// (Debian: apt-get install f3d xvfb.)
#include <CGAL/deformation_aware_quad_meshing.h>

#include <CGAL/Polygon_mesh_processing/compute_normal.h>

#include <fstream>
#include <iostream>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;
using Mesh = DAQM::Pose_set<>::Mesh;

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : "arm-cross.ply";
  DAQM::Pose_set<> poses = DAQM::make_arm_poses(4);
  Mesh& mesh = poses.reference_mesh();
  auto metric = mesh.add_property_map<Mesh::Face_index, Eigen::Matrix3d>("f:metric").first;
  auto guidance = mesh.add_property_map<Mesh::Face_index, DAQM::Guidance_direction>("f:guidance").first;
  auto cross = mesh.add_property_map<Mesh::Vertex_index, Eigen::Vector3d>("v:cross").first;
  auto lattice = mesh.add_property_map<Mesh::Vertex_index, Eigen::Vector3d>("v:lattice").first;
  DAQM::Reference_combiner g_0;
  DAQM::compute_deformation_metric(mesh, poses, DAQM::Euclidean_metric(), g_0, DAQM::Curvature_guidance(), metric, guidance);
  const auto [c, p] = DAQM::compute_fields(mesh, metric, guidance, cross, lattice, 500.);

  // One PLY with per-vertex colours: grey surface, dark glyphs.
  std::vector<std::pair<Eigen::Vector3d, int>> points;  // position, colour
  std::vector<std::vector<std::size_t>> polygons;
  for (auto v : mesh.vertices()) points.push_back({DAQM::internal::to_eigen(mesh.point(v)), 200});
  for (auto f : mesh.faces()) {
    polygons.emplace_back();
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) polygons.back().push_back(std::size_t(v));
  }
  // Glyph size: a quarter of the lattice cell, whatever the metric's scale.
  for (auto v : mesh.vertices()) {
    if (std::size_t(v) % 3) continue;  // every third vertex keeps the picture readable
    const Eigen::Vector3d n = DAQM::internal::to_eigen(CGAL::Polygon_mesh_processing::compute_vertex_normal(v, mesh));
    const Eigen::Vector3d x = DAQM::internal::to_eigen(mesh.point(v)) + 0.005 * n;
    const Eigen::Vector3d o = 0.25 * p.lattice_scale * cross[v];
    const Eigen::Vector3d o_perp = 0.25 * p.lattice_scale * n.cross(cross[v]).normalized() * cross[v].norm();
    for (const Eigen::Vector3d& a : std::array<Eigen::Vector3d, 2>{o, o_perp}) {
      const Eigen::Vector3d w = 0.08 * n.cross(a);
      polygons.push_back({points.size(), points.size() + 1, points.size() + 2, points.size() + 3});
      for (const Eigen::Vector3d& q : std::array<Eigen::Vector3d, 4>{x - a - w, x + a - w, x + a + w, x - a + w})
        points.push_back({q, 20});
    }
  }
  std::ofstream out(file);
  if (!out) { std::cerr << "cannot write " << file << '\n'; return 1; }
  out << "ply\nformat ascii 1.0\nelement vertex " << points.size()
      << "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      << "element face " << polygons.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& [q, grey] : points) out << q.transpose() << ' ' << grey << ' ' << grey << ' ' << (grey < 100 ? 160 : grey) << '\n';
  for (const auto& f : polygons) {
    out << f.size();
    for (std::size_t i : f) out << ' ' << i;
    out << '\n';
  }
  std::cout << "wrote " << file << ": " << c.singularities.size() << " cross singularities (index sum "
            << c.index_sum_quarters << "/4), lattice scale " << p.lattice_scale << '\n';
  return c.index_sum_quarters == 8 ? 0 : 1;  // the arm is a sphere: 8 quarter turns
}
