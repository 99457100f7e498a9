// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_POSE_SET_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_POSE_SET_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/Deformation_aware_quad_meshing/input_error.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/mesh_file_reader.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/obj_pose_reader.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/parallel.h>
#include <CGAL/Deformation_aware_quad_meshing/pose_repair.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

namespace internal {
/// Index of the first point with a non-finite coordinate, or points.size().
template <typename Point>
std::size_t first_non_finite(const std::vector<Point>& points) {
  for (std::size_t v = 0; v < points.size(); ++v)
    if (!std::isfinite(points[v].x()) || !std::isfinite(points[v].y()) || !std::isfinite(points[v].z())) return v;
  return points.size();
}
} // namespace internal

/// \ingroup PkgDAQMRef
/// A reference triangle mesh (pose 0) and the vertex positions of every pose,
/// all with the reference connectivity. Models the `PoseRange` concept: pose
/// `i` is handed out as a vertex point map on the reference mesh.
///
/// \tparam Point the point type of the poses
/// \tparam TriangleMesh the reference mesh's type, a model of `FaceListGraph`
///         with a vertex point map of `Point` (`CGAL::Surface_mesh`,
///         `CGAL::Polyhedron_3`, OpenMesh through CGAL's adapter); positions
///         are indexed by its initialized vertex index map
///         (`CGAL::get_initialized_vertex_index_map()`), which a copy of the
///         set makes again for its own mesh
template <typename Point = CGAL::Epick::Point_3, typename TriangleMesh = CGAL::Surface_mesh<Point>>
class Pose_set {
public:
  /// The point type of the poses.
  using Point_3 = Point;
  /// The reference mesh's type.
  using Mesh = TriangleMesh;
  /// Its vertex type, the key of every pose's point map.
  using vertex_descriptor = typename boost::graph_traits<Mesh>::vertex_descriptor;
  /// The reference's vertex index map: positions are indexed by it.
  using Vertex_index_map = typename CGAL::GetInitializedVertexIndexMap<Mesh>::const_type;

  /// Vertex point map of one pose (lvalue property map on the reference mesh).
  struct Pose_point_map {
    /// @{
    /// The property map's types.
    using key_type = vertex_descriptor;
    using value_type = Point;
    using reference = const Point&;
    using category = boost::readable_property_map_tag;
    /// @}
    /// The pose's positions, indexed like the reference's vertices.
    const std::vector<Point>* points = nullptr;
    /// The reference's vertex index map.
    Vertex_index_map index;
    /// The position of `v` in the pose.
    friend reference get(const Pose_point_map& m, key_type v) { return (*m.points)[std::size_t(get(m.index, v))]; }
  };

  /// An empty set (no reference, no pose).
  Pose_set() = default;
  /// Takes the reference mesh; its own points are pose 0.
  explicit Pose_set(Mesh reference, std::string reference_name = "pose 0")
      : m_mesh(std::move(reference)), m_index(index_map_of(m_mesh)) {
    std::vector<Point> p0(num_vertices(m_mesh));
    for (auto v : vertices(m_mesh)) p0[std::size_t(get(m_index, v))] = get(CGAL::vertex_point, m_mesh, v);
    m_positions.push_back(std::move(p0));
    m_names.push_back(std::move(reference_name));
  }
  /// @{
  /// Copies and moves: the vertex index map is made again for the mesh held
  /// (a `Polyhedron_3`'s is keyed by the vertices' handles).
  Pose_set(const Pose_set& other)
      : m_mesh(other.m_mesh), m_index(index_map_of(m_mesh)), m_positions(other.m_positions), m_names(other.m_names) {}
  Pose_set(Pose_set&& other) noexcept(std::is_nothrow_move_constructible<Mesh>::value)
      : m_mesh(std::move(other.m_mesh)), m_index(index_map_of(m_mesh)), m_positions(std::move(other.m_positions)),
        m_names(std::move(other.m_names)) {}
  Pose_set& operator=(Pose_set other) {
    using std::swap;
    swap(m_mesh, other.m_mesh);
    swap(m_positions, other.m_positions);
    swap(m_names, other.m_names);
    m_index = index_map_of(m_mesh);
    return *this;
  }
  /// @}

  /// Appends a pose given by positions indexed like the reference vertices.
  void add_pose(std::vector<Point> positions, std::string name) {
    if (positions.size() != m_positions.front().size())
      throw Input_error(name + ": " + std::to_string(positions.size()) + " vertices, the reference has " +
                        std::to_string(m_positions.front().size()));
    const std::size_t v = internal::first_non_finite(positions);
    if (v < positions.size()) throw Input_error(name + ": vertex " + std::to_string(v) + " has a non-finite coordinate");
    m_positions.push_back(std::move(positions));
    m_names.push_back(std::move(name));
  }

  /// The reference mesh (pose 0's connectivity and points).
  const Mesh& reference_mesh() const { return m_mesh; }
  /// Mutable for adding property maps; changing its connectivity or points invalidates the set.
  Mesh& reference_mesh() { return m_mesh; }
  /// Poses, the reference included.
  std::size_t number_of_poses() const { return m_positions.size(); }
  /// Name of pose `i` (its file, when read from files), for messages.
  const std::string& pose_name(std::size_t i) const { return m_names[i]; }
  /// Positions of pose `i`, indexed like the reference's vertices.
  const std::vector<Point>& positions(std::size_t i) const { return m_positions[i]; }
  /// Vertex point map of pose `i` on the reference mesh.
  Pose_point_map pose_point_map(std::size_t i) const { return point_map_of(m_positions[i]); }
  /// A vertex point map on the reference mesh reading `positions` (indexed
  /// like the reference's vertices, kept alive by the caller).
  Pose_point_map point_map_of(const std::vector<Point>& positions) const { return Pose_point_map{&positions, m_index}; }

  /// PoseRange: calls f(vertex_point_map) for pose i.
  template <typename F>
  void visit_pose(std::size_t i, F&& f) const { f(pose_point_map(i)); }

private:
  static Vertex_index_map index_map_of(const Mesh& mesh) { return CGAL::get_initialized_vertex_index_map(mesh); }

  Mesh m_mesh;
  Vertex_index_map m_index;
  std::vector<std::vector<Point>> m_positions;
  std::vector<std::string> m_names;
};

namespace internal {

template <typename Point>
struct Polygon_soup {
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> faces;
};

/// The extension of `p`, lower case, with its dot.
inline std::string lowercase_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

inline void require_file(const std::string& file, const std::string& what) {
  if (!std::filesystem::exists(file)) throw Input_error(what + " (" + file + "): file not found");
}

/// What the messages about repairable input add.
inline const char* repair_hint() {
  return "; reading with repair (daqm: --repair; the library: read_pose_set() with a Pose_repair_report) fixes that alike "
         "in every pose";
}

/// `repairing`: faces that use a vertex twice are let through (the repair removes them).
template <typename Point>
Polygon_soup<Point> read_soup(const std::string& file, const std::string& what, bool repairing = false) {
  Polygon_soup<Point> soup;
  require_file(file, what);
  const std::string extension = lowercase_extension(file);
  if (extension == ".off" || extension == ".ply") {
    // DAQM's own readers (internal/mesh_file_reader.h says why).
    const std::string where = what + " (" + file + ")";
    const std::string text = read_whole_file(file, where);
    Mesh_file m = extension == ".off" ? read_off(text, where) : Ply_reader::read(text, where);
    soup.points.reserve(m.points.size());
    for (const auto& p : m.points) soup.points.emplace_back(p[0], p[1], p[2]);
    soup.faces = std::move(m.faces);
  } else {
    bool ok = false;
    try {
      ok = CGAL::IO::read_polygon_soup(file, soup.points, soup.faces);
    } catch (const std::exception& e) {
      throw Input_error(what + " (" + file + "): cannot be read: " + e.what());
    }
    if (!ok) {
      // The text readers stop at "nan" or "inf"; say so rather than "malformed".
      std::ifstream in(file);
      std::string line;
      for (std::size_t n = 1; std::getline(in, line); ++n) {
        std::string lower(line);
        std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos)
          throw Input_error(what + " (" + file + "): line " + std::to_string(n) + " has a non-finite coordinate: " + line);
      }
      throw Input_error(what + " (" + file + "): cannot be read as OFF, OBJ or PLY (unknown extension or malformed file)");
    }
  }
  if (soup.faces.empty()) throw Input_error(what + " (" + file + "): contains no faces");
  const std::size_t v = first_non_finite(soup.points);
  if (v < soup.points.size())
    throw Input_error(what + " (" + file + "): vertex " + std::to_string(v) + " has a non-finite coordinate");
  for (std::size_t f = 0; f < soup.faces.size(); ++f) {
    const auto& face = soup.faces[f];
    if (face.size() != 3)
      throw Input_error(what + " (" + file + "): face " + std::to_string(f) + " has " + std::to_string(face.size()) +
                        " vertices; only triangle meshes are accepted (triangulate it first, e.g. with "
                        "CGAL::Polygon_mesh_processing::triangulate_faces)");
    for (std::size_t k = 0; k < 3; ++k) {
      if (face[k] >= soup.points.size())
        throw Input_error(what + " (" + file + "): face " + std::to_string(f) + " refers to vertex " +
                          std::to_string(face[k]) + " but the file has " + std::to_string(soup.points.size()) + " vertices");
      if (face[k] == face[(k + 1) % 3] && !repairing)
        throw Input_error(what + " (" + file + "): face " + std::to_string(f) + " uses vertex " +
                          std::to_string(face[k]) + " twice" + repair_hint());
    }
  }
  return soup;
}

/// Room for a triangle mesh of nv vertices and nf faces, edges counted as if
/// closed plus a margin for boundaries: grown by doubling instead, the arrays
/// of an 844k-triangle mesh held a third more than they used.
template <typename Point>
void reserve_for_triangles(CGAL::Surface_mesh<Point>& mesh, std::size_t nv, std::size_t nf) {
  using Size = typename CGAL::Surface_mesh<Point>::size_type;
  mesh.reserve(Size(nv), Size(3 * nf / 2 + nf / 32 + 16), Size(nf));
}

/// The reference Surface_mesh of a validated soup; vertex i is point i.
template <typename Point>
CGAL::Surface_mesh<Point> reference_mesh_from_soup(const Polygon_soup<Point>& ref, const std::string& where) {
  CGAL::Surface_mesh<Point> mesh;
  reserve_for_triangles(mesh, ref.points.size(), ref.faces.size());
  for (const Point& p : ref.points) mesh.add_vertex(p);
  for (std::size_t f = 0; f < ref.faces.size(); ++f) {
    using V = typename CGAL::Surface_mesh<Point>::Vertex_index;
    const auto& t = ref.faces[f];
    if (mesh.add_face(V(t[0]), V(t[1]), V(t[2])) == CGAL::Surface_mesh<Point>::null_face()) {
      std::ostringstream s;
      s << where << ": face " << f << " (" << t[0] << ' ' << t[1] << ' ' << t[2]
        << ") makes the mesh non-manifold or inconsistently oriented (an edge used by more than two faces, "
           "twice in one direction, or a duplicated face)"
        << repair_hint();
      throw Input_error(s.str());
    }
  }
  return mesh;
}

/// The reference as a `TriangleMesh` whose vertex `i` (in the order of
/// `vertices()`, so of index `i` once its index map is initialized) is point
/// `i` of `soup`; `validated` is `soup` made into a `Surface_mesh` by
/// `reference_mesh_from_soup()`, which has checked it. Made from the soup:
/// `copy_face_graph()` would number the vertices in the order of the edges.
template <typename TriangleMesh, typename Point>
TriangleMesh reference_mesh_as(const Polygon_soup<Point>& soup, CGAL::Surface_mesh<Point>&& validated) {
  if constexpr (std::is_same<TriangleMesh, CGAL::Surface_mesh<Point>>::value) {
    return std::move(validated);
  } else {
    TriangleMesh mesh;
    CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(soup.points, soup.faces, mesh);
    return mesh;
  }
}

/// Throws unless `soup` has the vertex count and the face list of the reference.
template <typename Point>
void check_same_connectivity(const Polygon_soup<Point>& ref, const std::string& ref_file, const Polygon_soup<Point>& soup,
                             const std::string& where) {
  if (soup.points.size() != ref.points.size())
    throw Input_error(where + ": " + std::to_string(soup.points.size()) + " vertices, but the reference (" + ref_file +
                      ") has " + std::to_string(ref.points.size()));
  if (soup.faces.size() != ref.faces.size())
    throw Input_error(where + ": " + std::to_string(soup.faces.size()) + " faces, but the reference (" + ref_file +
                      ") has " + std::to_string(ref.faces.size()));
  for (std::size_t f = 0; f < ref.faces.size(); ++f)
    if (soup.faces[f] != ref.faces[f]) {
      std::ostringstream s;
      s << where << ": face " << f << " is (" << soup.faces[f][0] << ' ' << soup.faces[f][1] << ' ' << soup.faces[f][2]
        << ") but in the reference it is (" << ref.faces[f][0] << ' ' << ref.faces[f][1] << ' ' << ref.faces[f][2]
        << "): poses must share the reference's face list";
      throw Input_error(s.str());
    }
}

/// The positions of pose `i` >= 1 from `file`, checked against the
/// reference's connectivity (see `check_same_connectivity`); OBJ files go
/// through the faster `Obj_pose_reader`.
template <typename Point>
std::vector<Point> read_pose_positions(const std::string& file, const Polygon_soup<Point>& ref, const std::string& ref_file,
                                       const std::string& what, bool repairing = false) {
  if (lowercase_extension(file) != ".obj") {
    Polygon_soup<Point> soup = read_soup<Point>(file, what, repairing);
    check_same_connectivity(ref, ref_file, soup, what + " (" + file + ")");
    return std::move(soup.points);
  }
  require_file(file, what);
  std::vector<Point> points;
  Obj_pose_reader::read(file, ref.points.size(), ref.faces, what + " (" + file + ")", ref_file, points);
  return points;
}

inline bool has_mesh_extension(const std::filesystem::path& p) {
  const std::string e = lowercase_extension(p);
  return e == ".off" || e == ".obj" || e == ".ply";
}

} // namespace internal

/// Expands pose arguments: mesh files stay as they are, a folder becomes its
/// mesh files sorted by name, a `.txt`/`.lst` file becomes the paths it lists
/// (one per line, `#` comments, relative to the list's folder).
inline std::vector<std::string> expand_pose_arguments(const std::vector<std::string>& args) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  for (const std::string& a : args) {
    const fs::path p(a);
    if (fs::is_directory(p)) {
      std::vector<std::string> files;
      for (const auto& entry : fs::directory_iterator(p))
        if (entry.is_regular_file() && internal::has_mesh_extension(entry.path())) files.push_back(entry.path().string());
      std::sort(files.begin(), files.end());
      if (files.empty()) throw Input_error("folder " + a + ": contains no .off, .obj or .ply file");
      out.insert(out.end(), files.begin(), files.end());
    } else if (p.extension() == ".txt" || p.extension() == ".lst") {
      std::ifstream in(a);
      if (!in) throw Input_error("pose list " + a + ": cannot be opened");
      std::string line;
      std::size_t before = out.size();
      while (std::getline(in, line)) {
        line.erase(0, line.find_first_not_of(" \t\r"));
        line.erase(line.find_last_not_of(" \t\r") + 1);
        if (line.empty() || line[0] == '#') continue;
        fs::path q(line);
        out.push_back((q.is_relative() ? p.parent_path() / q : q).string());
      }
      if (out.size() == before) throw Input_error("pose list " + a + ": lists no file");
    } else {
      out.push_back(a);
    }
  }
  if (out.empty()) throw Input_error("no pose given");
  return out;
}

namespace internal {
inline std::string pose_label(std::size_t i) { return i == 0 ? "reference pose 0" : "pose " + std::to_string(i); }

/// The repair of the reference soup, with `later_pose(i)` giving the input
/// positions of pose i >= 1 when they are needed (see `Pose_soup_repair`).
template <typename Point, typename LaterPose>
Pose_soup_repair repair_reference(const Polygon_soup<Point>& ref, const std::string& ref_file, std::size_t poses,
                                  const LaterPose& later_pose) {
  return Pose_soup_repair(ref.points, ref.faces, pose_label(0) + " (" + ref_file + ")", [&](const auto& f) {
    for (std::size_t i = 1; i < poses; ++i) f(later_pose(i));
  });
}

template <typename Point>
Polygon_soup<Point> repaired_soup(const Polygon_soup<Point>& ref, const Pose_soup_repair& r) {
  return {r.apply(ref.points), r.faces};
}

/// The set of a read reference soup and the later poses' positions
/// (`positions[0]` unused), repaired first with `repair`; `names[i]` names
/// pose i (a file, or a file and its morph target).
/// `reference`: pose 0's mesh when already built from `ref` (without repair).
template <typename Point>
Pose_set<Point> assemble_pose_set(Polygon_soup<Point> ref, std::vector<std::vector<Point>> positions,
                                  const std::vector<std::string>& names, Pose_repair_report* repair,
                                  std::optional<CGAL::Surface_mesh<Point>> reference = std::nullopt) {
  if (repair) {
    const Pose_soup_repair r =
        repair_reference(ref, names[0], names.size(), [&](std::size_t i) -> const std::vector<Point>& { return positions[i]; });
    ref = repaired_soup(ref, r);
    for (std::size_t i = 1; i < names.size(); ++i) positions[i] = r.apply(positions[i]);
    *repair = r.report;
  }
  if (!reference) reference.emplace(reference_mesh_from_soup(ref, pose_label(0) + " (" + names[0] + ")"));
  Pose_set<Point> set(std::move(*reference), names[0]);
  for (std::size_t i = 1; i < names.size(); ++i) set.add_pose(std::move(positions[i]), names[i]);
  return set;
}
} // namespace internal

/// \ingroup PkgDAQMRef
/// Reads pose files (pose 0 first) into a `Pose_set` and validates them:
/// readable, triangles only, finite coordinates, same vertex count and the
/// identical face list in every pose, and a manifold reference. Throws
/// `Input_error` naming the file, pose, face or vertex otherwise (of several
/// bad poses, the first). The poses after pose 0 are read on `threads`
/// worker threads (0: all cores); OBJ poses by a reader that takes only their
/// positions and compares their face lines with the reference's as it goes.
///
/// With `repair`, a reference that is not a manifold oriented mesh is
/// repaired instead of refused, and the same vertex map is applied to every
/// pose, so that the poses still correspond: vertices at the same point in
/// every pose are merged (coincident in pose 0 only, as the lips of a mouth
/// that opens later, they are kept apart), faces left with fewer than three
/// distinct vertices and repeated faces are removed, each connected piece is
/// oriented as most of its faces are, non-manifold vertices and edges are
/// split (`CGAL::Polygon_mesh_processing::orient_polygon_soup()`), and
/// vertices no face uses are dropped. What changed is written to `*repair`.
/// Every pose must still have the (unrepaired) face list of pose 0's file.
/// Faces of zero area on three distinct vertices are kept: the pipeline
/// takes their metric from their neighbours.
///
/// \tparam Point the point type of the pose set
/// \param pose_arguments pose files (OBJ, OFF, PLY), folders of them (sorted by name) or `.txt` lists of them
/// \param threads worker threads for the later poses (0: all cores; the result does not depend on it)
/// \param repair if not null, repair the reference and write what changed there
/// \return the poses, pose 0 first
template <typename Point = CGAL::Epick::Point_3>
Pose_set<Point> read_pose_set(const std::vector<std::string>& pose_arguments, int threads = 0,
                              Pose_repair_report* repair = nullptr) {
  const std::vector<std::string> files = expand_pose_arguments(pose_arguments);
  internal::Polygon_soup<Point> ref = internal::read_soup<Point>(files[0], internal::pose_label(0), repair != nullptr);
  // Without repair pose 0 is checked first: a bad reference is reported
  // before any later pose (with repair, the repair needs every pose).
  std::optional<CGAL::Surface_mesh<Point>> reference;
  if (!repair) reference.emplace(internal::reference_mesh_from_soup(ref, internal::pose_label(0) + " (" + files[0] + ")"));
  // The later poses in parallel, each into its own slot; the error reported
  // is that of the first bad pose, whatever the thread count.
  std::vector<std::vector<Point>> positions(files.size());
  std::vector<std::exception_ptr> errors(files.size());
  internal::with_threads(threads, [&] {
    internal::parallel_for_each_index(files.size(), threads, [&](std::size_t i) {
      if (i == 0) return;
      try {
        positions[i] = internal::read_pose_positions(files[i], ref, files[0], internal::pose_label(i), repair != nullptr);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }, 1);
  });
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return internal::assemble_pose_set(std::move(ref), std::move(positions), files, repair, std::move(reference));
}


/// \ingroup PkgDAQMRef
/// A `PoseRange` that reads pose i from its file at every visit, validated
/// like `read_pose_set()`: memory holds the reference and one pose, whatever
/// the number of frames (multi-pass combiners read the files once per pass).
/// With `repair`, repaired as `read_pose_set()` does; deciding which vertices
/// coincide in every pose then reads the later poses once more, if some
/// share a point in pose 0.
///
/// \tparam Point the point type of the poses
/// \tparam TriangleMesh the reference mesh's type, as for `Pose_set`: the
///         file's vertex `i` is the mesh's vertex of index `i`
template <typename Point = CGAL::Epick::Point_3, typename TriangleMesh = CGAL::Surface_mesh<Point>>
class Pose_file_sequence {
public:
  /// The reference mesh's type.
  using Mesh = TriangleMesh;
  /// Vertex point map of one pose on the reference mesh.
  using Pose_point_map = typename Pose_set<Point, TriangleMesh>::Pose_point_map;

  /// Reads and validates the reference (pose 0); `pose_arguments` as `read_pose_set()` takes them (files, a folder,
  /// a .txt list). With `repair`, the reference is repaired and the report written there. Throws `Input_error`
  /// naming the file and line of the first fault.
  explicit Pose_file_sequence(const std::vector<std::string>& pose_arguments, Pose_repair_report* repair = nullptr)
      : m_files(expand_pose_arguments(pose_arguments)),
        m_reference_soup(internal::read_soup<Point>(m_files[0], internal::pose_label(0), repair != nullptr)) {
    const std::string where = internal::pose_label(0) + " (" + m_files[0] + ")";
    if (!repair) {
      m_reference = Reference(internal::reference_mesh_as<TriangleMesh>(m_reference_soup, internal::reference_mesh_from_soup(m_reference_soup, where)),
                              m_files[0]);
      return;
    }
    m_repair.emplace(internal::repair_reference(m_reference_soup, m_files[0], m_files.size(), [&](std::size_t i) {
      return internal::read_pose_positions(m_files[i], m_reference_soup, m_files[0], internal::pose_label(i), true);
    }));
    *repair = m_repair->report;
    const internal::Polygon_soup<Point> repaired = internal::repaired_soup(m_reference_soup, *m_repair);
    m_reference = Reference(internal::reference_mesh_as<TriangleMesh>(repaired, internal::reference_mesh_from_soup(repaired, where)), m_files[0]);
  }

  /// Poses, the reference included.
  std::size_t number_of_poses() const { return m_files.size(); }
  /// File of pose `i`.
  const std::string& pose_name(std::size_t i) const { return m_files[i]; }
  /// The reference mesh.
  const Mesh& reference_mesh() const { return m_reference.reference_mesh(); }
  /// Mutable for adding property maps; changing its connectivity or points invalidates the sequence.
  Mesh& reference_mesh() { return m_reference.reference_mesh(); }

  template <typename F>
  /// PoseRange: reads pose `i` from its file (validated against the reference) and calls `f(vertex_point_map)`.
  void visit_pose(std::size_t i, F&& f) const {
    if (i == 0) return f(m_reference.pose_point_map(0));
    m_buffer = internal::read_pose_positions(m_files[i], m_reference_soup, m_files[0], internal::pose_label(i), m_repair.has_value());
    if (m_repair) m_buffer = m_repair->apply(m_buffer);
    f(m_reference.point_map_of(m_buffer));
  }

private:
  using Reference = Pose_set<Point, TriangleMesh>;
  std::vector<std::string> m_files;
  internal::Polygon_soup<Point> m_reference_soup;  // as read: the later poses are checked against it
  std::optional<internal::Pose_soup_repair> m_repair;
  Reference m_reference;
  mutable std::vector<Point> m_buffer;
};

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
