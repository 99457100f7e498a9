// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_FIELD_IO_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_FIELD_IO_H

#include <CGAL/Deformation_aware_quad_meshing/orientation_guidance.h>
#include <CGAL/Deformation_aware_quad_meshing/parameters.h>
#include <CGAL/Deformation_aware_quad_meshing/pose_set.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/triangle_domain.h>

#include <CGAL/boost/graph/iterator.h>

#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Surface_mesh/IO/PLY.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

namespace internal {
inline const std::array<const char*, 6>& tensor_property_names() {
  static const std::array<const char*, 6> n = {"g_xx", "g_xy", "g_xz", "g_yy", "g_yz", "g_zz"};
  return n;
}
inline const std::array<const char*, 4>& guidance_property_names() {
  static const std::array<const char*, 4> n = {"d_x", "d_y", "d_z", "d_w"};
  return n;
}

/// A `Surface_mesh` copy of any `FaceListGraph` at the points of `vpm`, for
/// CGAL's PLY writer, which writes a Surface_mesh's properties: its vertex i
/// is the graph's vertex of index i, its faces are the graph's in their order
/// (each from the same corner). Throws `Input_error` naming `file` when the
/// faces do not make a manifold oriented surface.
using Ply_mesh = CGAL::Surface_mesh<CGAL::Epick::Point_3>;
template <typename FaceListGraph, typename VertexPointMap>
Ply_mesh ply_copy(const FaceListGraph& mesh, VertexPointMap vpm, const std::string& file) {
  const auto vim = CGAL::get_initialized_vertex_index_map(mesh);
  Ply_mesh copy;
  std::vector<Ply_mesh::Vertex_index> copied(num_vertices(mesh));
  for (auto v : vertices(mesh)) {
    const Eigen::Vector3d p = to_eigen(get(vpm, v));
    copied[get(vim, v)] = copy.add_vertex(Ply_mesh::Point(p.x(), p.y(), p.z()));
  }
  std::vector<Ply_mesh::Vertex_index> corners;
  for (auto f : faces(mesh)) {
    corners.clear();
    for (auto v : CGAL::vertices_around_face(halfedge(f, mesh), mesh)) corners.push_back(copied[get(vim, v)]);
    if (copy.add_face(corners) == Ply_mesh::null_face())
      throw Input_error("cannot write " + file + ": the mesh is not a manifold oriented surface");
  }
  return copy;
}

inline void write_binary_ply(const std::string& file, const Ply_mesh& mesh) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw Input_error("cannot write " + file);
  CGAL::IO::set_binary_mode(out);
  if (!CGAL::IO::write_PLY(out, mesh) || !out) throw Input_error("failed writing " + file);
}
} // namespace internal

/// \ingroup PkgDAQMRef
/// Writes the frame-free field file: the reference mesh (binary PLY) with,
/// per face, the metric as a symmetric world tensor (`g_xx g_xy g_xz g_yy g_yz
/// g_zz`) and the guidance as a world direction and weight (`d_x d_y d_z d_w`).
/// Vertices and faces are written in the order the graph lists them.
///
/// \tparam FaceListGraph a model of `FaceListGraph` (a `CGAL::Surface_mesh`, a `CGAL::Polyhedron_3`, ...)
/// \tparam FaceMetricMap a readable property map, face -> `Eigen::Matrix3d`
/// \tparam FaceGuidanceMap a readable property map, face -> `Guidance_direction`
/// \tparam NamedParameters a sequence of named parameters
/// \param file the PLY file to write
/// \param mesh the reference mesh
/// \param metric the metric of every face
/// \param guidance the guidance of every face
/// \param np optional: `vertex_point_map`, the points written (default the mesh's)
/// \pre `file` can be written (else `Input_error`)
template <typename FaceListGraph, typename FaceMetricMap, typename FaceGuidanceMap,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
void write_field_ply(const std::string& file, const FaceListGraph& mesh, FaceMetricMap metric, FaceGuidanceMap guidance,
                     const NamedParameters& np = CGAL::parameters::default_values()) {
  using F = internal::Ply_mesh::Face_index;
  internal::Ply_mesh copy = internal::ply_copy(mesh, internal::reference_point_map(mesh, np), file);
  std::array<internal::Ply_mesh::Property_map<F, double>, 10> maps;
  const auto& tn = internal::tensor_property_names();
  const auto& gn = internal::guidance_property_names();
  for (int k = 0; k < 6; ++k) maps[k] = copy.add_property_map<F, double>(std::string("f:") + tn[k], 0.).first;
  for (int k = 0; k < 4; ++k) maps[6 + k] = copy.add_property_map<F, double>(std::string("f:") + gn[k], 0.).first;
  const int idx[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
  std::size_t i = 0;
  for (auto f : faces(mesh)) {
    const F g(static_cast<F::size_type>(i++));
    const Eigen::Matrix3d m = get(metric, f);
    for (int k = 0; k < 6; ++k) maps[k][g] = m(idx[k][0], idx[k][1]);
    const Guidance_direction d = get(guidance, f);
    for (int k = 0; k < 3; ++k) maps[6 + k][g] = d.direction[k];
    maps[9][g] = d.weight;
  }
  internal::write_binary_ply(file, copy);
}

/// \ingroup PkgDAQMRef
/// Writes `mesh` in the pose `pose_point_map` as binary PLY with one scalar per
/// vertex (property `name`, indexed by vertex index) and a colour for viewers
/// without colour maps: a diverging green-white-red ramp over [-range, range]
/// when `signed_values`, else white-to-red over [0, range].
///
/// \tparam FaceListGraph a model of `FaceListGraph`
/// \tparam PosePointMap a readable vertex point map on the mesh
/// \param file the PLY file to write
/// \param mesh the mesh
/// \param pose_point_map the points written
/// \param values one scalar per vertex, by the mesh's vertex index
/// \param name the PLY property's name
/// \param range the value at which the colour ramp saturates
/// \param signed_values whether the ramp is diverging
/// \pre one value per vertex (else `std::invalid_argument`); `file` can be written (else `Input_error`)
template <typename FaceListGraph, typename PosePointMap>
void write_vertex_scalar_ply(const std::string& file, const FaceListGraph& mesh, PosePointMap pose_point_map,
                             const std::vector<double>& values, const std::string& name, double range,
                             bool signed_values) {
  using V = internal::Ply_mesh::Vertex_index;
  if (values.size() != num_vertices(mesh))
    throw std::invalid_argument("write_vertex_scalar_ply: " + std::to_string(values.size()) + " values for " +
                                std::to_string(num_vertices(mesh)) + " vertices");
  internal::Ply_mesh copy = internal::ply_copy(mesh, pose_point_map, file);
  auto scalar = copy.add_property_map<V, double>("v:" + name, 0.).first;
  auto colour = copy.add_property_map<V, CGAL::IO::Color>("v:color").first;
  const double r = range > 0. ? range : 1.;
  for (V v : copy.vertices()) {
    const double x = values[std::size_t(v)];
    scalar[v] = x;
    const double t = std::clamp(std::abs(x) / r, 0., 1.);
    const auto fade = static_cast<unsigned char>(255. * (1. - t));
    colour[v] = !signed_values || x >= 0. ? CGAL::IO::Color(255, fade, fade) : CGAL::IO::Color(fade, 255, fade);
  }
  internal::write_binary_ply(file, copy);
}

/// \ingroup PkgDAQMRef
/// Reads a field file written by `write_field_ply()` into `mesh` and the two
/// face property maps (created on `mesh` as "f:metric" and "f:guidance").
///
/// \tparam Point the mesh's point type
/// \param file the PLY file to read
/// \param mesh receives the mesh and its two face properties (cleared first)
/// \pre `file` is a field file of a manifold oriented mesh (else `Input_error`, naming the file and face)
template <typename Point>
void read_field_ply(const std::string& file, CGAL::Surface_mesh<Point>& mesh) {
  using F = typename CGAL::Surface_mesh<Point>::Face_index;
  // DAQM's own PLY reader (internal/mesh_file_reader.h says why).
  const internal::Mesh_file m = internal::Ply_reader::read(internal::read_whole_file(file, file), file);
  mesh.clear();
  using V = typename CGAL::Surface_mesh<Point>::Vertex_index;
  for (const auto& p : m.points) mesh.add_vertex(Point(p[0], p[1], p[2]));
  std::vector<V> corners;
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    corners.clear();
    for (std::size_t v : m.faces[f]) corners.push_back(V(typename CGAL::Surface_mesh<Point>::size_type(v)));
    std::vector<V> sorted = corners;
    std::sort(sorted.begin(), sorted.end());
    if (corners.size() < 3 || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end() ||
        mesh.add_face(corners) == mesh.null_face())
      throw Input_error(file + ": face " + std::to_string(f) + " is not a valid face of a manifold oriented mesh");
  }
  const auto& tn = internal::tensor_property_names();
  const auto& gn = internal::guidance_property_names();
  std::array<const std::vector<double>*, 10> maps;
  for (int k = 0; k < 10; ++k) {
    const std::string name = k < 6 ? tn[k] : gn[k - 6];
    const auto found = m.face_scalars.find(name);
    if (found == m.face_scalars.end()) throw Input_error(file + ": face property " + name + " missing: not a DAQM field file");
    maps[k] = &found->second;
  }
  auto metric = mesh.template add_property_map<F, Eigen::Matrix3d>("f:metric", Eigen::Matrix3d::Zero()).first;
  auto guidance = mesh.template add_property_map<F, Guidance_direction>("f:guidance").first;
  const int idx[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
  for (F f : mesh.faces()) {
    Eigen::Matrix3d g;
    const std::size_t i = std::size_t(f);
    for (int k = 0; k < 6; ++k) g(idx[k][0], idx[k][1]) = g(idx[k][1], idx[k][0]) = (*maps[k])[i];
    metric[f] = g;
    guidance[f] = Guidance_direction{Eigen::Vector3d((*maps[6])[i], (*maps[7])[i], (*maps[8])[i]), (*maps[9])[i]};
  }
}

/// \ingroup PkgDAQMRef
/// The file name of pose `index` of `count` in a folder of them: 0000.obj,
/// 0001.obj, ... (`extension` with its dot), with as many digits as the last
/// index needs beyond four, so that `read_pose_set()`, which sorts a folder
/// by name, reads them back in order.
/// \param index the pose
/// \param count the poses in the folder
/// \param extension the extension, with its dot
/// \return the file name, without folder
inline std::string pose_file_name(std::size_t index, std::size_t count, const std::string& extension) {
  int digits = 4;
  for (std::size_t last = count > 0 ? count - 1 : 0; last >= 10000; last /= 10) ++digits;
  char name[32];
  std::snprintf(name, sizeof name, "%0*zu", digits, index);
  return name + extension;
}

/// Writes every pose of a set as DIR/0000.obj, DIR/0001.obj, ...; returns the paths.
template <typename Point>
std::vector<std::string> write_pose_set(const Pose_set<Point>& set, const std::string& dir) {
  std::filesystem::create_directories(dir);
  std::vector<std::vector<std::size_t>> faces;
  const auto& mesh = set.reference_mesh();
  for (auto f : mesh.faces()) {
    std::vector<std::size_t> t;
    for (auto v : vertices_around_face(mesh.halfedge(f), mesh)) t.push_back(std::size_t(v));
    faces.push_back(t);
  }
  std::vector<std::string> files;
  for (std::size_t i = 0; i < set.number_of_poses(); ++i) {
    const std::string file = (std::filesystem::path(dir) / pose_file_name(i, set.number_of_poses(), ".obj")).string();
    if (!CGAL::IO::write_polygon_soup(file, set.positions(i), faces, CGAL::parameters::stream_precision(17)))
      throw Input_error("cannot write " + file);
    files.push_back(file);
  }
  return files;
}

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
