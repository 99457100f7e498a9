// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_QUAD_CLEANUP_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_QUAD_CLEANUP_H

#include <CGAL/Deformation_aware_quad_meshing/internal/parallel.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/sheet_projection.h>
#include <CGAL/Deformation_aware_quad_meshing/rosy_field.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// \ingroup PkgDAQMRef
/// What the local clean-up of the extracted quad mesh changed.
struct Quad_cleanup_report {
  std::size_t doublets = 0;            ///< interior valence-2 vertices removed (their two quads merged)
  std::size_t diagonal_collapses = 0;  ///< quads collapsed along a diagonal
  std::size_t edge_rotations = 0;      ///< edges turned inside their two quads
  std::size_t vertex_splits = 0;       ///< vertices of valence 5 or more split by a new quad
  std::size_t passes = 0;
  std::size_t relaxed_vertices = 0;    ///< vertices moved by the tangential relaxation
  std::size_t captured_points = 0;     ///< vertices moved onto surface points the quads missed (protrusions)
  std::size_t settled_vertices = 0;    ///< vertices moved by projecting them again (onto sharp edges and corners)
  std::size_t slid_boundary_vertices = 0;  ///< boundary vertices slid along the boundary (edges evened out)
  std::size_t boundary_vertices_put_on_their_lip = 0;  ///< boundary vertices moved, at the same point, onto the lip of a shut slit their boundary neighbours are on
  std::size_t untangled_vertices = 0;  ///< vertices moved to raise the worst quad around them (`untangling`)
  std::size_t mended_folds = 0;        ///< changes of connectivity at quads no move could unfold (`untangling`)
  long valence_energy_before = 0, valence_energy_after = 0;  ///< sum of (valence - 4)^2, interior vertices
  bool reverted = false;               ///< the result failed the topology check: the input was kept
};

namespace internal {

/// Local clean-up of a pure quad mesh on the reference surface, one member per
/// step: the extraction leaves pairs of valence-3/5 vertices and a few
/// valence-2 and high-valence vertices where the lattice is cut by rounding;
/// each step is a local change of connectivity that lowers the sum of squared
/// valence deviations (Tarini et al. 2010, "Practical quad mesh
/// simplification": doublet removal, diagonal collapse, edge rotation, and its
/// inverse for high valences, the vertex split), taken only where every new
/// quad is convex enough on the surface. Then a tangential relaxation: each
/// free vertex moves toward the mean of its edge neighbours (a fixed point on a
/// regular grid, even an anisotropic one), projected back onto the surface.
/// Boundary and feature vertices are never changed or moved, so closed stays
/// closed, boundaries and creases stay; the Euler characteristic is checked at
/// the end and the input kept if anything went wrong.
class Quad_cleanup {
public:
  using Mesh = CGAL::Surface_mesh<CGAL::Exact_predicates_inexact_constructions_kernel::Point_3>;
  /// Closest point on the reference surface and the surface normal there.
  /// `face` is a face on the sheet of the vertex being moved (the point must
  /// stay on it, see `Sheet_projector`) and becomes the face of the result;
  /// the faces come from the input's "v:face" property (none: -1).
  using Projection = std::function<void(const Eigen::Vector3d& p, std::uint32_t& face, Eigen::Vector3d& on_surface,
                                        Eigen::Vector3d& normal)>;

  Quad_cleanup(const Mesh& quads, Projection project) : m_input(quads), m_project(std::move(project)) {}
  /// A point of the reference surface and a face it lies on.
  struct Surface_point {
    Eigen::Vector3d point;
    std::uint32_t face;
  };
  /// Where a boundary vertex at `at` goes in one step of the relaxation,
  /// given its two neighbours along the quad boundary, all on the reference's
  /// boundary (see `slide_boundary()`); false: it stays.
  using Boundary_slide = std::function<bool(const Surface_point& previous, const Surface_point& at,
                                            const Surface_point& next, Surface_point& to)>;
  /// The face of a reference boundary point at `at` on the stretch of
  /// boundary of its two neighbours along the quad boundary, where `at.face`
  /// is on another (see `keep_boundary_on_neighbours_stretch()`); false: it
  /// stays.
  using Boundary_sheet = std::function<bool(const Surface_point& previous, const Surface_point& at,
                                            const Surface_point& next, std::uint32_t& face)>;
  /// The relaxation also slides boundary vertices along the boundary, each
  /// first put on its neighbours' stretch of it by `sheet`.
  Quad_cleanup& sliding_on_boundary(Boundary_slide slide, Boundary_sheet sheet = {}) {
    m_boundary_slide = std::move(slide);
    m_boundary_sheet = std::move(sheet);
    return *this;
  }

  /// Whether a point of the reference surface lies on the sheet of a face
  /// (reached from it over the surface, not only near it in space).
  using Same_sheet = std::function<bool(const Eigen::Vector3d& point, std::uint32_t face)>;

  /// `run()` ends by moving vertices onto those of `points` the quads miss by
  /// more than `min_distance` mean edges (see `capture()`), each only onto a
  /// point on its own sheet when `same_sheet` is given.
  Quad_cleanup& capturing(std::vector<Surface_point> points, double min_distance, int threads, Same_sheet same_sheet = {}) {
    m_capture = std::move(points);
    m_capture_distance = min_distance;
    m_threads = threads;
    m_same_sheet = std::move(same_sheet);
    return *this;
  }

  /// Where a point of the reference surface (on `face`) is in poses 1 to
  /// n - 1, written to `in_poses[k - 1]` for pose k: one call for every pose,
  /// since locating the point on its face costs more than each pose's sum.
  using Pose_positions = std::function<void(const Eigen::Vector3d& point, std::uint32_t face,
                                            std::vector<Eigen::Vector3d>& in_poses)>;
  /// `run()` ends by moving the free vertices of quads whose scaled Jacobian
  /// (as the evaluation measures it) is below `threshold`, in pose 0 or in
  /// any of poses 1 to `poses` - 1 given by `at` (see `untangle()`).
  Quad_cleanup& untangling(double threshold, std::size_t poses = 1, Pose_positions at = {}) {
    m_untangle_below = threshold;
    m_pose_count = at ? poses : 1;
    m_pose_at = std::move(at);
    return *this;
  }

  /// The changes of connectivity (unless `change_connectivity` is false),
  /// then `relaxation_iterations` relaxation steps.
  Mesh run(int relaxation_iterations, Quad_cleanup_report& report, bool change_connectivity = true) {
    if (!read_input()) return m_input;
    report.settled_vertices = settle();
    report.valence_energy_before = valence_energy();
    // Greedy descent first, then pairs of changes: a first change that does
    // not lower the energy (a valence-3/5 pair moved by a rotation), or raises
    // it by up to 2, kept only when a second one next to it then lowers the
    // pair's total (the 3/5 pair meets its opposite, or a singular vertex).
    // Measured over 3800/4000/4200 quads, irregular vertices summed, pairs
    // from gain 0 only -> from gain -2: cheburashka 486 -> 465, cat 945 ->
    // 910, samba 522 -> 481, horse 585 -> 592, lion 904 -> 912.
    for (int pass = 0; pass < 30 && change_connectivity; ++pass) {
      std::size_t changed = 0;
      for (int min_gain : {1, 0, -2})
        for (std::uint32_t v = 0; v < m_point.size(); ++v) {
          if (!m_vertex_alive[v] || m_fixed[v] || (min_gain <= 0 && valence(v) == 4)) continue;
          for (const Change& c : changes_around(v)) {
            const std::size_t mark = m_log.size();
            const int gain = apply(c, min_gain, report);
            if (gain == no_change) continue;
            if (gain <= 0 && !improve_after(mark, gain, report)) { undo(mark, report); continue; }
            m_log.clear();
            m_counted.clear();
            ++changed;
            break;
          }
        }
      ++report.passes;
      if (changed == 0) break;
    }
    report.valence_energy_after = valence_energy();
    report.boundary_vertices_put_on_their_lip = keep_boundary_on_neighbours_stretch();
    report.slid_boundary_vertices = slide_boundary(4 * relaxation_iterations);
    report.relaxed_vertices = relax(relaxation_iterations);
    // Untangled before the capture, which then keeps the quads as good (in
    // every pose untangled), and again around the vertices it did not move:
    // a captured vertex stays on its protrusion.
    begin_untangling();
    untangle();
    for (int pass = 0; pass < 3; ++pass) {  // points still far once their vertex moved take another one
      const std::size_t moved = capture();
      report.captured_points += moved;
      if (moved == 0) break;
    }
    untangle();
    for (int pass = 0; pass < 3; ++pass) {  // a change can leave a fold beside it that another mends
      const std::size_t mended = mend_folds(report);
      report.mended_folds += mended;
      if (mended == 0) break;
    }
    report.untangled_vertices = end_untangling();
    // Again at the end: a projection onto the surface from a face of one lip
    // can land on the other where the two coincide (next to a mouth corner).
    report.boundary_vertices_put_on_their_lip += keep_boundary_on_neighbours_stretch();
    Mesh out;
    if (!write_output(out)) {
      report = Quad_cleanup_report{};
      report.reverted = true;
      return m_input;
    }
    return out;
  }

private:
  using Quad = std::array<std::uint32_t, 4>;
  static constexpr std::uint32_t none = std::uint32_t(-1);
  static constexpr int no_change = -1000;

  enum class Kind : char { doublet, collapse, rotation, split };
  /// A candidate change: the vertex it is about and, for collapses and
  /// rotations, the face and corner (the diagonal from it, the edge after it).
  struct Change {
    Kind kind;
    std::uint32_t vertex, face;
    int corner;
  };
  /// One entry of the undo log.
  struct Undo {
    enum Type : char { face_added, face_removed, point_moved, vertex_added, vertex_removed } type;
    std::uint32_t index;
    Quad quad;
    Eigen::Vector3d point;
    std::uint32_t face = none;
  };

  // --- data ---------------------------------------------------------------
  const Mesh& m_input;
  Projection m_project;
  double m_mean_edge = 0.;
  std::vector<Eigen::Vector3d> m_point;
  std::vector<char> m_fixed, m_vertex_alive, m_inserted;
  std::vector<std::uint32_t> m_surface_face;  // reference face each vertex lies on
  std::vector<Quad> m_face;
  std::vector<char> m_face_alive;
  std::vector<std::vector<std::uint32_t>> m_faces_of;  // kept up to date by every change
  std::set<std::pair<std::uint32_t, std::uint32_t>> m_feature_edges;
  std::vector<Undo> m_log;
  Boundary_slide m_boundary_slide;
  Boundary_sheet m_boundary_sheet;
  std::vector<Surface_point> m_capture;
  double m_capture_distance = 0.;
  Same_sheet m_same_sheet;
  int m_threads = 1;
  double m_untangle_below = -2.;  // below every scaled Jacobian: no untangling
  std::size_t m_pose_count = 1;
  Pose_positions m_pose_at;
  mutable std::vector<Eigen::Vector3d> m_in_poses;  // m_pose_at's output, reused
  std::vector<std::vector<Eigen::Vector3d>> m_pose_point;  // [pose - 1][vertex], while untangling
  std::vector<Eigen::Vector3d> m_untangle_start;
  std::vector<double> m_pose_mean_edge;
  std::vector<std::vector<std::pair<std::uint32_t, double>>> m_watched;  // per quad: surface points nearest to it, their distance
  std::vector<char> m_captured;  // moved onto a protrusion by capture(): stays there

  bool read_input() {
    for (auto f : m_input.faces())
      if (degree(f, m_input) != 4) return false;  // only pure quad meshes are cleaned
    const std::size_t nv = m_input.number_of_vertices();
    if (nv != m_input.vertices().size() || m_input.has_garbage()) return false;
    m_point.resize(nv);
    m_fixed.assign(nv, 0);
    m_vertex_alive.assign(nv, 1);
    m_inserted.assign(nv, 0);
    m_surface_face.assign(nv, none);
    const auto surface_face = m_input.property_map<Mesh::Vertex_index, std::uint32_t>("v:face");
    const auto feature = m_input.property_map<Mesh::Edge_index, char>("e:feature");
    const auto inserted = m_input.property_map<Mesh::Vertex_index, char>("v:inserted");
    for (auto v : m_input.vertices()) {
      const auto& p = m_input.point(v);
      m_point[std::size_t(v)] = Eigen::Vector3d(p.x(), p.y(), p.z());
      if (m_input.is_border(v, false)) m_fixed[std::size_t(v)] = 1;
      if (inserted.second) m_inserted[std::size_t(v)] = inserted.first[v];
      if (surface_face.second) m_surface_face[std::size_t(v)] = surface_face.first[v];
    }
    for (auto e : m_input.edges()) {
      const std::uint32_t a = std::uint32_t(m_input.vertex(e, 0)), b = std::uint32_t(m_input.vertex(e, 1));
      if (m_input.is_border(e)) { m_fixed[a] = m_fixed[b] = 1; }
      if (feature.second && feature.first[e]) {
        m_fixed[a] = m_fixed[b] = 1;
        m_feature_edges.insert({std::min(a, b), std::max(a, b)});
      }
    }
    m_faces_of.assign(nv, {});
    for (auto f : m_input.faces()) {
      Quad q;
      int k = 0;
      for (auto v : CGAL::vertices_around_face(m_input.halfedge(f), m_input)) q[k++] = std::uint32_t(v);
      add_face(q);
    }
    m_log.clear();
    m_counted.clear();
    double length = 0.;
    for (const Quad& q : m_face)
      for (int k = 0; k < 4; ++k) length += (m_point[q[k]] - m_point[q[(k + 1) % 4]]).norm();
    m_mean_edge = m_face.empty() ? 0. : length / double(4 * m_face.size());
    return true;
  }

  static int position(const Quad& q, std::uint32_t v) {
    for (int k = 0; k < 4; ++k)
      if (q[k] == v) return k;
    return -1;
  }
  // An interior vertex has as many edges as quads.
  int valence(std::uint32_t v) const { return int(m_faces_of[v].size()); }
  static int deviation(int valence) { return (valence - 4) * (valence - 4); }

  long valence_energy() const {
    long e = 0;
    for (std::uint32_t v = 0; v < m_point.size(); ++v)
      if (m_vertex_alive[v] && !m_fixed[v]) e += deviation(valence(v));
    return e;
  }

  // --- elementary edits, logged --------------------------------------------
  std::uint32_t add_face(const Quad& q) {
    m_face.push_back(q);
    m_face_alive.push_back(1);
    const std::uint32_t f = std::uint32_t(m_face.size() - 1);
    for (std::uint32_t v : q) m_faces_of[v].push_back(f);
    m_log.push_back({Undo::face_added, f, q, {}});
    return f;
  }
  void remove_face(std::uint32_t f) {
    m_face_alive[f] = 0;
    for (std::uint32_t v : m_face[f]) {
      auto& l = m_faces_of[v];
      l.erase(std::find(l.begin(), l.end(), f));
    }
    m_log.push_back({Undo::face_removed, f, m_face[f], {}});
  }
  void move_point(std::uint32_t v, const Eigen::Vector3d& p, std::uint32_t face) {
    m_log.push_back({Undo::point_moved, v, {}, m_point[v], m_surface_face[v]});
    m_point[v] = p;
    m_surface_face[v] = face;
  }
  std::uint32_t add_vertex(const Eigen::Vector3d& p, std::uint32_t face) {
    m_point.push_back(p);
    m_surface_face.push_back(face);
    m_fixed.push_back(0);
    m_vertex_alive.push_back(1);
    m_inserted.push_back(0);
    m_faces_of.emplace_back();
    m_log.push_back({Undo::vertex_added, std::uint32_t(m_point.size() - 1), {}, {}});
    return std::uint32_t(m_point.size() - 1);
  }
  void remove_vertex(std::uint32_t v) {
    m_vertex_alive[v] = 0;
    m_log.push_back({Undo::vertex_removed, v, {}, {}});
  }
  /// Takes back every edit after `mark` (and the report's count of them).
  void undo(std::size_t mark, Quad_cleanup_report& report) {
    while (m_log.size() > mark) {
      const Undo u = m_log.back();
      m_log.pop_back();
      switch (u.type) {
        case Undo::face_added:
          for (std::uint32_t v : u.quad) { auto& l = m_faces_of[v]; l.erase(std::find(l.begin(), l.end(), u.index)); }
          m_face.pop_back();
          m_face_alive.pop_back();
          break;
        case Undo::face_removed:
          m_face_alive[u.index] = 1;
          for (std::uint32_t v : u.quad) m_faces_of[v].push_back(u.index);
          break;
        case Undo::point_moved: m_point[u.index] = u.point; m_surface_face[u.index] = u.face; break;
        case Undo::vertex_added:
          m_point.pop_back(); m_surface_face.pop_back(); m_fixed.pop_back(); m_vertex_alive.pop_back(); m_inserted.pop_back(); m_faces_of.pop_back();
          break;
        case Undo::vertex_removed: m_vertex_alive[u.index] = 1; break;
      }
    }
    for (std::size_t k = m_counted.size(); k-- > 0;)
      if (m_counted[k].first >= mark) { --count_of(report, m_counted[k].second); m_counted.erase(m_counted.begin() + long(k)); }
  }
  std::vector<std::pair<std::size_t, Kind>> m_counted;  // log position and kind of each counted change
  static std::size_t& count_of(Quad_cleanup_report& r, Kind k) {
    return k == Kind::doublet ? r.doublets : k == Kind::collapse ? r.diagonal_collapses : k == Kind::rotation ? r.edge_rotations : r.vertex_splits;
  }
  void count(Quad_cleanup_report& r, Kind k, std::size_t mark) {
    ++count_of(r, k);
    m_counted.push_back({mark, k});
  }

  /// Edge neighbours of v (each once).
  std::vector<std::uint32_t> neighbours(std::uint32_t v) const {
    std::vector<std::uint32_t> n;
    for (std::uint32_t f : m_faces_of[v]) {
      const Quad& q = m_face[f];
      const int k = position(q, v);
      n.push_back(q[(k + 1) % 4]);
      n.push_back(q[(k + 3) % 4]);
    }
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
    return n;
  }
  bool adjacent(std::uint32_t a, std::uint32_t b) const {
    const auto n = neighbours(a);
    return std::binary_search(n.begin(), n.end(), b);
  }

  /// The faces around interior vertex v in order (each face's successor is
  /// the face across the edge to its previous corner); empty if the fan is
  /// not a closed disc.
  std::vector<std::uint32_t> fan(std::uint32_t v) const {
    std::vector<std::uint32_t> order;
    const auto& around = m_faces_of[v];
    if (around.empty()) return order;
    std::uint32_t f = around.front();
    for (std::size_t step = 0; step < around.size(); ++step) {
      order.push_back(f);
      const Quad& q = m_face[f];
      const std::uint32_t prev = q[(position(q, v) + 3) % 4];
      std::uint32_t next = none;
      for (std::uint32_t g : around)
        if (g != f && m_face[g][(position(m_face[g], v) + 1) % 4] == prev) next = g;
      if (next == none) return {};
      f = next;
    }
    if (f != order.front()) return {};
    return order;
  }

  /// A new quad is acceptable when its corners turn the same way as the
  /// surface normal and none is nearly flat (a scaled Jacobian above 0.1),
  /// or, where the quads it replaces were worse already (folded by the
  /// extraction at a part thinner than a cell), when it is no worse than the
  /// worst of them: such a knot can then be untied.
  bool good_quad(const Quad& q, const Eigen::Vector3d& normal, double replaced_worst = 1.) const {
    return corner_jacobian(q, normal) >= std::min(0.1, replaced_worst);
  }
  double worst_corner_of(const std::vector<std::uint32_t>& faces, const Eigen::Vector3d& normal) const {
    double worst = 1.;
    for (std::uint32_t f : faces) worst = std::min(worst, corner_jacobian(m_face[f], normal));
    return worst;
  }
  /// Smallest scaled Jacobian of the corners of q against `normal` (-1 for a
  /// corner of zero length).
  double corner_jacobian(const Quad& q, const Eigen::Vector3d& normal) const {
    double worst = 1.;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d& p = m_point[q[k]];
      const Eigen::Vector3d a = m_point[q[(k + 1) % 4]] - p, b = m_point[q[(k + 3) % 4]] - p;
      const double l = a.norm() * b.norm();
      worst = std::min(worst, l > 0. ? a.cross(b).dot(normal) / l : -1.);
    }
    return worst;
  }
  /// Worst corner of the quads around v.
  double worst_corner_around(std::uint32_t v, const Eigen::Vector3d& normal) const { return worst_corner_of(m_faces_of[v], normal); }
  /// The surface a change removes (a vertex, an edge's midpoint) must stay
  /// within half an edge of the new quads: a doublet or a collapse at the tip
  /// of an ear would cut the tip off.
  bool keeps_shape(const Eigen::Vector3d& removed, const std::vector<Quad>& quads) const {
    using K = Kernel;
    const K::Point_3 r(removed.x(), removed.y(), removed.z());
    double best = std::numeric_limits<double>::infinity();
    for (const Quad& q : quads)
      for (int k = 0; k < 2; ++k) {
        const K::Triangle_3 t0(point(q[k]), point(q[k + 1]), point(q[(k + 2) % 4]));
        const K::Triangle_3 t1(point(q[(k + 2) % 4]), point(q[(k + 3) % 4]), point(q[k]));
        for (const K::Triangle_3& t : {t0, t1})
          if (!t.is_degenerate()) best = std::min(best, CGAL::squared_distance(r, t));
      }
    return best <= 0.25 * m_mean_edge * m_mean_edge;
  }
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  Kernel::Point_3 point(std::uint32_t v) const { return {m_point[v].x(), m_point[v].y(), m_point[v].z()}; }
  /// Moves v to p if no quad around it then has a corner below `threshold`
  /// (or worse than its worst before), against the normal of those quads.
  bool move_if_square(std::uint32_t v, const Eigen::Vector3d& p, double threshold) {
    const Eigen::Vector3d normal = normal_of(m_faces_of[v]);
    const double before = worst_corner_around(v, normal);
    const Eigen::Vector3d was = m_point[v];
    m_point[v] = p;
    if (worst_corner_around(v, normal) >= std::min(threshold, before)) return true;
    m_point[v] = was;
    return false;
  }
  Eigen::Vector3d normal_of(const std::vector<std::uint32_t>& faces) const {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    for (std::uint32_t f : faces) {
      const Quad& q = m_face[f];
      n += (m_point[q[2]] - m_point[q[0]]).cross(m_point[q[3]] - m_point[q[1]]);
    }
    return n.normalized();
  }

  // --- the changes -----------------------------------------------------------
  std::vector<Change> changes_around(std::uint32_t v) const {
    std::vector<Change> c;
    if (!m_vertex_alive[v] || m_fixed[v]) return c;
    c.push_back({Kind::doublet, v, none, 0});
    c.push_back({Kind::split, v, none, 0});
    for (std::uint32_t f : m_faces_of[v]) {
      const int k = position(m_face[f], v);
      c.push_back({Kind::collapse, v, f, k % 2});
      c.push_back({Kind::rotation, v, f, k});            // edge v -> next
      c.push_back({Kind::rotation, v, f, (k + 3) % 4});  // edge prev -> v
    }
    return c;
  }

  /// Applies change c if it lowers the energy by at least min_gain and
  /// passes the checks; returns the gain, or no_change.
  int apply(const Change& c, int min_gain, Quad_cleanup_report& report) {
    if (c.face != none && !m_face_alive[c.face]) return no_change;
    const std::size_t mark = m_log.size();
    int gain = no_change;
    switch (c.kind) {
      case Kind::doublet: gain = remove_doublet(c.vertex, min_gain); break;
      case Kind::collapse: gain = collapse_diagonal(c.face, c.corner, min_gain); break;
      case Kind::rotation: gain = rotate_edge(c.face, c.corner, min_gain); break;
      case Kind::split: gain = split_vertex(c.vertex, min_gain); break;
    }
    if (gain != no_change) count(report, c.kind, mark);
    return gain;
  }

  /// After a change of gain `first` (at most 0) logged from `mark`: the best
  /// following change around the vertices it touched that makes the pair
  /// lower the energy, applied; false if there is none.
  bool improve_after(std::size_t mark, int first, Quad_cleanup_report& report) {
    std::vector<std::uint32_t> touched;
    for (std::size_t k = mark; k < m_log.size(); ++k)
      if (m_log[k].type == Undo::face_added)
        for (std::uint32_t v : m_log[k].quad) touched.push_back(v);
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    for (std::uint32_t v : touched)
      for (const Change& c : changes_around(v)) {
        const int gain = apply(c, 1 - first, report);
        if (gain != no_change) return true;
      }
    return false;
  }

  /// Interior valence-2 vertex v: its two quads become one.
  int remove_doublet(std::uint32_t v, int min_gain) {
    if (valence(v) != 2) return no_change;
    const std::vector<std::uint32_t> fs = m_faces_of[v];
    const Quad q1 = m_face[fs[0]], q2 = m_face[fs[1]];
    const int i = position(q1, v), j = position(q2, v);
    const std::uint32_t a = q1[(i + 1) % 4], x = q1[(i + 2) % 4], b = q1[(i + 3) % 4], y = q2[(j + 2) % 4];
    if (q2[(j + 1) % 4] != b || q2[(j + 3) % 4] != a || x == y) return no_change;
    const int gain = deviation(2) + (m_fixed[a] ? 0 : deviation(valence(a)) - deviation(valence(a) - 1)) +
                     (m_fixed[b] ? 0 : deviation(valence(b)) - deviation(valence(b) - 1));
    if (gain < min_gain || !keeps_shape(m_point[v], {Quad{a, x, b, y}})) return no_change;
    remove_face(fs[0]);
    remove_face(fs[1]);
    add_face({a, x, b, y});
    remove_vertex(v);
    return gain;
  }

  /// Quad f = (a, b, c, d), a = corner k: a and c merged at their midpoint.
  int collapse_diagonal(std::uint32_t f, int k, int min_gain) {
    const Quad q = m_face[f];
    const std::uint32_t a = q[k], b = q[k + 1], c = q[k + 2], d = q[(k + 3) % 4];
    if (m_fixed[a] || m_fixed[b] || m_fixed[c] || m_fixed[d]) return no_change;
    const int va = valence(a), vb = valence(b), vc = valence(c), vd = valence(d);
    if (vb < 4 || vd < 4) return no_change;
    const int gain = deviation(va) + deviation(vc) + deviation(vb) + deviation(vd) - deviation(va + vc - 2) -
                     deviation(vb - 1) - deviation(vd - 1);
    if (gain < min_gain) return no_change;
    // Link condition: apart from this quad, the faces of a and of c share no vertex but b and d.
    std::vector<std::uint32_t> around, near_a, near_c;
    for (std::uint32_t g : m_faces_of[a]) if (g != f) { around.push_back(g); for (auto w : m_face[g]) near_a.push_back(w); }
    for (std::uint32_t g : m_faces_of[c]) if (g != f) { around.push_back(g); for (auto w : m_face[g]) near_c.push_back(w); }
    std::sort(near_a.begin(), near_a.end());
    std::sort(near_c.begin(), near_c.end());
    std::vector<std::uint32_t> common;
    std::set_intersection(near_a.begin(), near_a.end(), near_c.begin(), near_c.end(), std::back_inserter(common));
    if (std::any_of(common.begin(), common.end(), [&](std::uint32_t w) { return w != b && w != d; })) return no_change;
    Eigen::Vector3d m, normal;
    std::uint32_t on = m_surface_face[a];
    m_project(0.5 * (m_point[a] + m_point[c]), on, m, normal);
    const Eigen::Vector3d old_a = m_point[a], old_c = m_point[c];
    std::vector<Quad> changed;
    std::vector<std::uint32_t> replaced = around;
    replaced.push_back(f);
    const double replaced_worst = worst_corner_of(replaced, normal);
    m_point[a] = m;
    bool ok = true;
    for (std::uint32_t g : around) {
      Quad r = m_face[g];
      for (auto& w : r) if (w == c) w = a;
      ok = ok && good_quad(r, normal, replaced_worst);
      changed.push_back(r);
    }
    ok = ok && keeps_shape(old_a, changed) && keeps_shape(old_c, changed);
    m_point[a] = old_a;
    if (!ok) return no_change;
    for (std::uint32_t g : around) remove_face(g);
    remove_face(f);
    for (const Quad& r : changed) add_face(r);
    move_point(a, m, on);
    remove_vertex(c);
    m_inserted[a] = 0;
    return gain;
  }

  /// The edge from corner k to k+1 of quad f1 = (a, b, c, d), shared with
  /// f2 = (b, a, e, g), turned to c-e or d-g in the hexagon b c d a e g: a and
  /// b lose an edge, the new diagonal's ends gain one.
  int rotate_edge(std::uint32_t f1, int k, int min_gain) {
    const Quad q1 = m_face[f1];
    const std::uint32_t a = q1[k], b = q1[(k + 1) % 4], c = q1[(k + 2) % 4], d = q1[(k + 3) % 4];
    if (m_fixed[a] || m_fixed[b] || valence(a) <= 3 || valence(b) <= 3) return no_change;
    std::uint32_t f2 = none;
    for (std::uint32_t g : m_faces_of[a])
      if (g != f1) {
        const int i = position(m_face[g], b);
        if (i >= 0 && m_face[g][(i + 1) % 4] == a) f2 = g;
      }
    if (f2 == none) return no_change;
    const Quad q2 = m_face[f2];
    const int i = position(q2, b);
    const std::uint32_t e = q2[(i + 2) % 4], g = q2[(i + 3) % 4];
    std::array<std::uint32_t, 6> hex{b, c, d, a, e, g};
    std::sort(hex.begin(), hex.end());
    if (std::adjacent_find(hex.begin(), hex.end()) != hex.end()) return no_change;
    const int base = deviation(valence(a)) + deviation(valence(b)) - deviation(valence(a) - 1) - deviation(valence(b) - 1);
    int best_gain = no_change, best = -1;
    for (int option = 0; option < 2; ++option) {
      const std::uint32_t x = option == 0 ? c : d, y = option == 0 ? e : g;
      if (m_fixed[x] || m_fixed[y] || adjacent(x, y)) continue;
      const int gain = base + deviation(valence(x)) + deviation(valence(y)) - deviation(valence(x) + 1) - deviation(valence(y) + 1);
      if (gain >= min_gain && gain > best_gain) { best_gain = gain; best = option; }
    }
    if (best < 0) return no_change;
    const Quad n1 = best == 0 ? Quad{c, d, a, e} : Quad{d, a, e, g};
    const Quad n2 = best == 0 ? Quad{e, g, b, c} : Quad{g, b, c, d};
    const Eigen::Vector3d normal = normal_of({f1, f2});
    const double replaced_worst = worst_corner_of({f1, f2}, normal);
    if (!good_quad(n1, normal, replaced_worst) || !good_quad(n2, normal, replaced_worst) || !keeps_shape(0.5 * (m_point[a] + m_point[b]), {n1, n2}))
      return no_change;
    remove_face(f1);
    remove_face(f2);
    add_face(n1);
    add_face(n2);
    return best_gain;
  }

  /// Vertex v of valence n >= 5 split in two by a new quad (v, p_i, v', p_j):
  /// each half keeps about n/2 of the quads.
  int split_vertex(std::uint32_t v, int min_gain) {
    if (valence(v) < 5) return no_change;
    const std::vector<std::uint32_t> order = fan(v);
    if (order.empty()) return no_change;
    const int n = int(order.size()), half = n / 2;
    // p_k: the corner after v in face k (the edge between faces k-1 and k).
    auto p = [&](int k) { const Quad& q = m_face[order[std::size_t(k % n)]]; return q[(position(q, v) + 1) % 4]; };
    int best = -1, best_gain = no_change;
    for (int i = 0; i < n; ++i) {
      const std::uint32_t pi = p(i), pj = p(i + half);
      if (m_fixed[pi] || m_fixed[pj]) continue;
      const int gain = deviation(n) - deviation(half + 1) - deviation(n - half + 1) + deviation(valence(pi)) +
                       deviation(valence(pj)) - deviation(valence(pi) + 1) - deviation(valence(pj) + 1);
      if (gain >= min_gain && gain > best_gain) { best_gain = gain; best = i; }
    }
    if (best < 0) return no_change;
    std::vector<std::uint32_t> moved, kept;
    for (int k = 0; k < n; ++k) ((k - best + n) % n < half ? moved : kept).push_back(order[std::size_t(k)]);
    auto centre = [&](const std::vector<std::uint32_t>& fs) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (std::uint32_t f : fs) for (std::uint32_t w : m_face[f]) c += m_point[w];
      return Eigen::Vector3d(c / double(4 * fs.size()));
    };
    const Eigen::Vector3d normal = normal_of(order), old = m_point[v];
    const double replaced_worst = worst_corner_of(order, normal);
    Eigen::Vector3d pv, pw, nn;
    std::uint32_t on_v = m_surface_face[v], on_w = m_surface_face[v];
    m_project(0.5 * (old + centre(kept)), on_v, pv, nn);
    m_project(0.5 * (old + centre(moved)), on_w, pw, nn);
    const std::uint32_t pi = p(best), pj = p(best + half);
    const std::size_t mark = m_log.size();
    const std::uint32_t w = add_vertex(pw, on_w);
    move_point(v, pv, on_v);
    std::vector<Quad> changed;
    const Quad split{v, pi, w, pj};
    bool ok = good_quad(split, normal, replaced_worst);
    for (std::uint32_t f : order) {
      Quad r = m_face[f];
      if (std::find(moved.begin(), moved.end(), f) != moved.end()) for (auto& x : r) if (x == v) x = w;
      ok = ok && good_quad(r, normal, replaced_worst);
      changed.push_back(r);
    }
    if (!ok) {
      Quad_cleanup_report ignored;
      undo(mark, ignored);
      return no_change;
    }
    for (std::uint32_t f : order) remove_face(f);
    for (const Quad& r : changed) add_face(r);
    add_face(split);
    m_inserted[v] = 0;
    return best_gain;
  }

  /// Jacobi steps toward the mean of the edge neighbours, half way, projected
  /// onto the surface; a step is taken back where it would fold a quad (or a
  /// folded one get worse) or move a vertex farther than half an edge from
  /// where it started. Projections start from the vertex's face, so that a
  /// vertex never slides onto a sheet that touches its own.
  std::size_t relax(int iterations) {
    std::vector<char> moved(m_point.size(), 0);
    const std::vector<Eigen::Vector3d> start = m_point;
    std::vector<std::vector<std::uint32_t>> nbr(m_point.size());
    for (std::uint32_t v = 0; v < m_point.size(); ++v)
      if (m_vertex_alive[v] && !m_fixed[v]) nbr[v] = neighbours(v);
    for (int it = 0; it < iterations; ++it) {
      std::vector<Eigen::Vector3d> next = m_point;
      std::vector<Eigen::Vector3d> normal(m_point.size(), Eigen::Vector3d::Zero());
      std::vector<std::uint32_t> next_face = m_surface_face;
      for (std::uint32_t v = 0; v < m_point.size(); ++v) {
        if (nbr[v].empty()) continue;
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (std::uint32_t w : nbr[v]) mean += m_point[w];
        mean /= double(nbr[v].size());
        Eigen::Vector3d p, n;
        std::uint32_t on = m_surface_face[v];
        m_project(m_point[v] + 0.5 * (mean - m_point[v]), on, p, n);
        if ((p - start[v]).norm() > 0.5 * m_mean_edge) continue;
        next[v] = p;
        next_face[v] = on;
        normal[v] = n;
      }
      for (std::uint32_t v = 0; v < m_point.size(); ++v) {
        if (next[v] == m_point[v]) continue;
        // Taken if no quad around v ends below 0.1, or if the worst one
        // improves (a folded quad of the extraction is unfolded step by step).
        const double before = worst_corner_around(v, normal[v]);
        std::swap(m_point[v], next[v]);
        const double after = worst_corner_around(v, normal[v]);
        if (after >= std::min(0.1, before) && (after >= 0.1 || after > before)) {
          moved[v] = 1;
          m_surface_face[v] = next_face[v];
        } else {
          std::swap(m_point[v], next[v]);
        }
      }
    }
    return std::size_t(std::count(moved.begin(), moved.end(), 1));
  }

  /// Every free vertex projected again, which brings those next to a sharp
  /// edge or corner onto it (see `Projection`), kept where no quad around it
  /// gets a corner below 0.5 (or worse than it had): where the quads cross a
  /// sharp edge obliquely (a box under a shearing metric) a vertex put on it
  /// would fold them.
  std::size_t settle() {
    std::size_t moved = 0;
    for (std::uint32_t v = 0; v < m_point.size(); ++v) {
      if (!m_vertex_alive[v] || m_fixed[v] || m_faces_of[v].empty()) continue;
      Eigen::Vector3d p, n;
      std::uint32_t face = m_surface_face[v];
      m_project(m_point[v], face, p, n);
      if (p == m_point[v] || !move_if_square(v, p, 0.5)) continue;
      m_surface_face[v] = face;
      ++moved;
    }
    return moved;
  }

  /// Boundary vertices slid along the reference's boundary where
  /// `m_boundary_slide` says, in Jacobi steps as in `relax()`, so that the
  /// boundary edges even out. Near a mouth corner the extraction leaves one
  /// lip with a cell fewer than the other, its first edge up to 3.5 cells
  /// long, and in the open pose that edge cuts the corner off. Corners
  /// of the quad boundary (a turn of over 45 degrees in pose 0, see
  /// `is_line_corner`: a shut mouth's corners are cusps) and crease ends stay;
  /// a move is kept where no quad around the vertex gets a corner below 0.3
  /// (or worse than it had), and no vertex goes farther than 3 mean edges
  /// (1.5 stopped the vertex next to a 3.5-cell corner edge half way).
  std::size_t slide_boundary(int iterations) {
    if (!m_boundary_slide || iterations <= 0) return 0;
    const std::vector<std::array<std::uint32_t, 2>> along = boundary_neighbours();
    std::vector<char> slides(m_point.size(), 0);
    for (std::uint32_t v = 0; v < m_point.size(); ++v) slides[v] = on_straight_boundary(v, along);
    for (const auto& [a, b] : m_feature_edges)
      if (!is_border_edge(a, b)) slides[a] = slides[b] = 0;
    std::vector<char> moved(m_point.size(), 0);
    const std::vector<Eigen::Vector3d> start = m_point;
    for (int it = 0; it < iterations; ++it) {
      std::vector<Eigen::Vector3d> next = m_point;
      std::vector<std::uint32_t> next_face = m_surface_face;
      for (std::uint32_t v = 0; v < m_point.size(); ++v) {
        if (!slides[v]) continue;
        const auto [a, b] = along[v];
        Surface_point to;
        if (!m_boundary_slide({m_point[a], m_surface_face[a]}, {m_point[v], m_surface_face[v]},
                              {m_point[b], m_surface_face[b]}, to) ||
            (to.point - start[v]).norm() > 3. * m_mean_edge)
          continue;
        next[v] = to.point;
        next_face[v] = to.face;
      }
      for (std::uint32_t v = 0; v < m_point.size(); ++v) {
        if (next[v] == m_point[v] || !move_if_square(v, next[v], 0.3)) continue;
        moved[v] = 1;
        m_surface_face[v] = next_face[v];
      }
    }
    return std::size_t(std::count(moved.begin(), moved.end(), 1));
  }
  /// Each vertex's previous and next vertex along the boundary of the live
  /// quads, against their orientation (none where it is not on it, or on it
  /// more than once: a pinched boundary).
  std::vector<std::array<std::uint32_t, 2>> boundary_neighbours() const {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> sides;  // directed edges of the quads
    for (std::uint32_t f = 0; f < m_face.size(); ++f)
      if (m_face_alive[f])
        for (int k = 0; k < 4; ++k) ++sides[{m_face[f][k], m_face[f][(k + 1) % 4]}];
    std::vector<std::array<std::uint32_t, 2>> along(m_point.size(), {none, none});
    std::vector<int> border_in(m_point.size(), 0);
    for (const auto& [e, n] : sides)
      if (!sides.count({e.second, e.first})) {
        const std::uint32_t a = e.second, b = e.first;  // the border halfedge runs against the quad's edge
        along[b][0] = a;
        along[a][1] = b;
        ++border_in[b];
      }
    for (std::uint32_t v = 0; v < m_point.size(); ++v)
      if (border_in[v] > 1) along[v] = {none, none};
    return along;
  }
  /// A boundary vertex whose boundary goes straight on in pose 0 (not a
  /// corner of the quad boundary, see `is_line_corner`).
  bool on_straight_boundary(std::uint32_t v, const std::vector<std::array<std::uint32_t, 2>>& along) const {
    const auto [a, b] = along[v];
    return a != none && b != none && !m_faces_of[v].empty() &&
           !is_line_corner(m_point[a] - m_point[v], m_point[b] - m_point[v]);
  }

  /// Where the lips of a slit shut in pose 0 coincide (a mouth), a boundary
  /// vertex's face can be on either lip, and the extraction sometimes puts a
  /// vertex next to a mouth corner on the lip its quad boundary neighbours are
  /// not on: the boundary edge to its neighbour then crosses the mouth in
  /// every pose that opens it (a web across the corner, measured on a mouth
  /// opening wide: the open pose's Hausdorff distance 18 x pose 0's). Such a
  /// vertex is moved onto the other lip at the same point, before the slide.
  std::size_t keep_boundary_on_neighbours_stretch() {
    if (!m_boundary_sheet) return 0;
    const std::vector<std::array<std::uint32_t, 2>> along = boundary_neighbours();
    std::size_t moved = 0;
    for (std::uint32_t v = 0; v < m_point.size(); ++v) {
      if (!on_straight_boundary(v, along) || m_surface_face[v] == none) continue;
      const auto [a, b] = along[v];
      std::uint32_t face = m_surface_face[v];
      if (!m_boundary_sheet({m_point[a], m_surface_face[a]}, {m_point[v], m_surface_face[v]},
                            {m_point[b], m_surface_face[b]}, face) ||
          face == m_surface_face[v])
        continue;
      m_surface_face[v] = face;
      ++moved;
    }
    return moved;
  }
  bool is_border_edge(std::uint32_t a, std::uint32_t b) const {
    const auto h = m_input.halfedge(Mesh::Vertex_index(a), Mesh::Vertex_index(b));
    return h != Mesh::null_halfedge() && m_input.is_border(m_input.edge(h));
  }

  /// A protrusion of a cell or two (a hand, the tip of an ear) is cut off by
  /// quads whose vertices sit on the lattice around it. The surface points
  /// farthest from the quads (beyond `m_capture_distance` mean edges),
  /// farthest first, each take the nearest free vertex of the quad nearest to
  /// them, moved by at most 1.5 mean edges and only where no quad around it
  /// gets a corner below 0.3 (or worse than it had). A moved vertex stays for
  /// the rest of the pass, its neighbours do not: along a rim (the hem of a
  /// dress, a thin fold) a row of vertices must go onto it together. When the
  /// neighbours waited for the next pass, every other vertex of the row went
  /// down and the rim became a row of spikes (samba's hem at 4000 quads).
  /// Measured at 4000 quads, pose 0, passes 0 -> 3 (Hausdorff / diagonal,
  /// scaled Jacobian p5): samba 2.11 -> 1.36 %, 0.88 -> 0.83; horse 1.38 ->
  /// 1.07 %, 0.78; cube, cylinder unchanged (nothing that far).
  std::size_t capture() {
    if (m_capture.empty() || !(m_mean_edge > 0.)) return 0;
    std::vector<double> distance;
    std::vector<std::uint32_t> nearest_quad;
    if (!nearest_quads(distance, nearest_quad)) return 0;
    std::vector<std::uint32_t> order;
    for (std::uint32_t i = 0; i < m_capture.size(); ++i)
      if (distance[i] > m_capture_distance * m_mean_edge) order.push_back(i);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return distance[a] != distance[b] ? distance[a] > distance[b] : a < b;
    });
    std::vector<char> stays(m_point.size(), 0);
    std::size_t moved = 0;
    for (std::uint32_t i : order) {
      const Eigen::Vector3d& p = m_capture[i].point;
      std::uint32_t w = none;
      for (std::uint32_t v : m_face[nearest_quad[i]])
        if (!m_fixed[v] && !stays[v] && (w == none || (m_point[v] - p).norm() < (m_point[w] - p).norm())) w = v;
      if (w == none || (m_point[w] - p).norm() > 1.5 * m_mean_edge) continue;
      // The nearest quad may be of a part that only touches p's in pose 0 (a
      // paw against a leg): its vertex, embedded on p's sheet, would drag its
      // quads across the gap in the poses where the parts separate (the cat,
      // reference metric, 4200 quads: edges 25 times longer in pose 5).
      if (m_same_sheet && m_surface_face[w] != none && !m_same_sheet(p, m_surface_face[w])) continue;
      const Eigen::Vector3d was = m_point[w];
      const std::uint32_t was_face = m_surface_face[w];
      const std::vector<double> before = jacobians_around(w);
      if (!move_if_square(w, p, 0.3)) continue;
      place(w, p, m_capture[i].face);
      if (untangling() && jacobians_around(w).front() < std::min(m_untangle_below, before.front())) {
        place(w, was, was_face);
        continue;
      }
      m_captured[w] = 1;
      stays[w] = 1;
      ++moved;
    }
    return moved;
  }

  /// Scaled Jacobian of a quad as `quad_shape_statistics()` measures it: its
  /// corners against the normal of its diagonals (-1 where they are
  /// parallel). Moving one vertex cannot turn a convex quad over whole (the
  /// triangle of the other three keeps its side), so this test alone, with
  /// no surface normal, keeps the moves from folding a quad.
  template <typename Points>
  static double own_jacobian(const Quad& q, const Points& point) {
    const Eigen::Vector3d n = (point[q[2]] - point[q[0]]).cross(point[q[3]] - point[q[1]]);
    if (!(n.norm() > 0.)) return -1.;
    const Eigen::Vector3d u = n.normalized();
    double worst = 1.;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d& p = point[q[k]];
      const Eigen::Vector3d a = point[q[(k + 1) % 4]] - p, b = point[q[(k + 3) % 4]] - p;
      const double l = a.norm() * b.norm();
      worst = std::min(worst, l > 0. ? a.cross(b).dot(u) / l : 0.);
    }
    return worst;
  }
  /// The worst of it over pose 0 and the untangled poses.
  double worst_jacobian(const Quad& q) const {
    double worst = own_jacobian(q, m_point);
    for (const auto& pose : m_pose_point) worst = std::min(worst, own_jacobian(q, pose));
    return worst;
  }
  /// The scaled Jacobians of the quads around v in every untangled pose,
  /// worst first: moves are compared on the worst, then the next (leximin),
  /// so that a quad no move can mend, or a pose, does not stop the others
  /// around it from getting better.
  std::vector<double> jacobians_around(std::uint32_t v) const { return jacobians_of_faces(m_faces_of[v]); }
  /// The same for distinct quads `faces`.
  std::vector<double> jacobians_of_faces(const std::vector<std::uint32_t>& faces) const {
    std::vector<double> j;
    for (std::uint32_t f : faces) {
      j.push_back(own_jacobian(m_face[f], m_point));
      for (const auto& pose : m_pose_point) j.push_back(own_jacobian(m_face[f], pose));
    }
    std::sort(j.begin(), j.end());
    return j;
  }
  /// Whether a quad around v has a scaled Jacobian below `bound` in some
  /// untangled pose: most places tried fail on their worst quad, found here
  /// before every Jacobian is computed and sorted.
  bool some_jacobian_around_below(std::uint32_t v, double bound) const {
    for (std::uint32_t f : m_faces_of[v])
      if (own_jacobian(m_face[f], m_point) < bound) return true;
    for (const auto& pose : m_pose_point)
      for (std::uint32_t f : m_faces_of[v])
        if (own_jacobian(m_face[f], pose) < bound) return true;
    return false;
  }
  /// a raises b: better at the first place where they differ by more than rounding.
  static bool raises(const std::vector<double>& a, const std::vector<double>& b) {
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
      if (a[i] > b[i] + 1e-9) return true;
      if (a[i] < b[i] - 1e-9) return false;
    }
    return false;
  }
  /// Distance from p to the quads around v (each split both ways), at `point`.
  template <typename Points>
  double distance_to_quads_around(std::uint32_t v, const Eigen::Vector3d& p, const Points& point) const {
    double best = std::numeric_limits<double>::infinity();
    for (std::uint32_t f : m_faces_of[v]) {
      const Quad& q = m_face[f];
      for (int k = 0; k < 4; ++k)
        best = std::min(best, closest_on_triangle(p, point[q[k]], point[q[(k + 1) % 4]], point[q[(k + 2) % 4]]).distance);
    }
    return best;
  }
  /// A surface point near v in pose 0 and each untangled pose, and its
  /// distance there to the quads around v before v moves.
  struct Watched_point {
    std::vector<Eigen::Vector3d> at;
    std::vector<double> distance;
  };
  /// Where v is, and the surface points nearest to its quads (`watch_surface()`).
  std::vector<Watched_point> watched_around(std::uint32_t v) const {
    std::vector<std::pair<Eigen::Vector3d, std::uint32_t>> points{{m_point[v], m_surface_face[v]}};
    for (std::uint32_t f : m_faces_of[v])
      for (const auto& watched : m_watched[f]) points.push_back({m_capture[watched.first].point, m_capture[watched.first].face});
    std::vector<Watched_point> w(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      w[i].at.push_back(points[i].first);
      if (i == 0)
        for (const auto& pose : m_pose_point) w[i].at.push_back(pose[v]);
      else if (!m_pose_point.empty()) {
        m_pose_at(points[i].first, points[i].second, m_in_poses);
        w[i].at.insert(w[i].at.end(), m_in_poses.begin(), m_in_poses.end());
      }
      for (std::size_t k = 0; k < w[i].at.size(); ++k)
        w[i].distance.push_back(distance_to_quads_around(v, w[i].at[k], k == 0 ? m_point : m_pose_point[k - 1]));
    }
    return w;
  }
  /// No watched point gets farther from the quads around v than it was, or
  /// than `within` mean edges, in any untangled pose: a vertex at the tip of
  /// an ear or on a rim does not cut it off to mend a quad.
  bool keeps_surface(std::uint32_t v, const std::vector<Watched_point>& watched, double within) const {
    for (const Watched_point& w : watched)
      for (std::size_t k = 0; k < w.at.size(); ++k) {
        const double d = distance_to_quads_around(v, w.at[k], k == 0 ? m_point : m_pose_point[k - 1]);
        if (d > std::max(w.distance[k], within * (k == 0 ? m_mean_edge : m_pose_mean_edge[k - 1]))) return false;
      }
    return true;
  }
  void place(std::uint32_t v, const Eigen::Vector3d& p, std::uint32_t face) {
    m_point[v] = p;
    m_surface_face[v] = face;
    if (m_pose_point.empty()) return;
    m_pose_at(p, face, m_in_poses);
    for (std::size_t k = 0; k < m_pose_point.size(); ++k) m_pose_point[k][v] = m_in_poses[k];
  }

  /// The relaxation judges quads against the normal of the fan around each
  /// vertex and takes a step only where none falls below 0.1; the extraction
  /// leaves quads that are concave or folded against their own diagonals
  /// (at parts thinner than a cell, at irregular vertices), and a quad good
  /// in pose 0 can fold in a pose that shears it. Each free vertex of a quad
  /// below `m_untangle_below` in some pose tries the corners that would make
  /// each of its quads a parallelogram, their mean, the mean of its edge
  /// neighbours (fully, half and a quarter of the way) and a pattern of
  /// steps in its tangent plane, projected onto its sheet, and takes the one
  /// that most raises the sorted worst-pose Jacobians around it
  /// (Gauss-Seidel, in vertex order: the same mesh on any thread count).
  /// No vertex goes farther than one mean edge from where it started, and
  /// only vertices that know their surface face move (the projection and
  /// the poses start there).
  bool untangling() const { return m_untangle_below > -1. && m_mean_edge > 0.; }
  void begin_untangling() {
    m_captured.assign(m_point.size(), 0);
    if (!untangling()) return;
    m_pose_point.assign(m_pose_count - 1, std::vector<Eigen::Vector3d>(m_point.size()));
    for (std::uint32_t v = 0; v < m_point.size(); ++v)
      if (m_vertex_alive[v] && m_surface_face[v] != none) place(v, m_point[v], m_surface_face[v]);
    m_untangle_start = m_point;
    m_pose_mean_edge.assign(m_pose_point.size(), 0.);
    for (std::size_t k = 0; k < m_pose_point.size(); ++k) {
      double length = 0.;
      std::size_t edges = 0;
      for (std::uint32_t f = 0; f < m_face.size(); ++f)
        if (m_face_alive[f])
          for (int c = 0; c < 4; ++c, ++edges) length += (m_pose_point[k][m_face[f][c]] - m_pose_point[k][m_face[f][(c + 1) % 4]]).norm();
      m_pose_mean_edge[k] = edges ? length / double(edges) : 0.;
    }
  }
  /// The vertices the untangling moved.
  std::size_t end_untangling() {
    m_pose_point.clear();
    std::size_t moved = 0;
    for (std::uint32_t v = 0; v < m_untangle_start.size(); ++v)
      moved += !m_captured[v] && m_point[v] != m_untangle_start[v];
    m_untangle_start.clear();
    return moved;
  }
  void untangle() {
    if (!untangling()) return;
    watch_surface();
    // A vertex whose last try failed tries again only once a corner of its
    // quads has moved since: nothing else changes what it would find.
    std::vector<std::size_t> moved_at(m_point.size(), 0), failed_at(m_point.size(), 0);
    std::size_t tick = 0;
    const auto unchanged_since_failure = [&](std::uint32_t v) {
      if (failed_at[v] == 0) return false;
      for (std::uint32_t f : m_faces_of[v])
        for (std::uint32_t w : m_face[f])
          if (moved_at[w] > failed_at[v]) return false;
      return true;
    };
    for (int round = 0; round < 30; ++round) {
      std::vector<std::uint32_t> candidates;
      for (std::uint32_t f = 0; f < m_face.size(); ++f) {
        if (!m_face_alive[f]) continue;
        const Quad& q = m_face[f];
        if (worst_jacobian(q) >= m_untangle_below) continue;
        for (std::uint32_t v : q)
          if (!m_fixed[v] && !m_captured[v] && m_surface_face[v] != none) candidates.push_back(v);
      }
      std::sort(candidates.begin(), candidates.end());
      candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
      std::size_t improved = 0;
      for (std::uint32_t v : candidates) {
        if (unchanged_since_failure(v)) continue;
        ++tick;
        if (untangle_vertex(v, m_untangle_start[v])) {
          moved_at[v] = tick;
          ++improved;
        } else {
          failed_at[v] = tick;
        }
      }
      if (improved == 0) break;
    }
  }
  bool untangle_vertex(std::uint32_t v, const Eigen::Vector3d& origin) {
    const std::vector<double> before = jacobians_around(v);
    if (before.empty() || before.front() >= m_untangle_below) return false;
    Eigen::Vector3d here, normal;
    std::uint32_t face = m_surface_face[v];
    m_project(m_point[v], face, here, normal);
    std::vector<Eigen::Vector3d> targets;
    Eigen::Vector3d mean_ideal = Eigen::Vector3d::Zero();
    for (std::uint32_t f : m_faces_of[v]) {
      const Quad& q = m_face[f];
      const int k = position(q, v);
      targets.push_back(m_point[q[(k + 1) % 4]] + m_point[q[(k + 3) % 4]] - m_point[q[(k + 2) % 4]]);
      mean_ideal += targets.back();
    }
    targets.push_back(mean_ideal / double(m_faces_of[v].size()));
    const std::vector<std::uint32_t> around = neighbours(v);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::uint32_t w : around) mean += m_point[w];
    targets.push_back(mean / double(around.size()));
    const std::size_t aimed = targets.size();
    // The pattern, for where no such corner helps (a vertex between two
    // quads that pull it apart, or poses that shear its quads differently).
    const Eigen::Vector3d was = m_point[v], t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
    for (double length : {0.4, 0.2, 0.1, 0.05})
      for (int k = 0; k < 8; ++k) {
        const double a = 0.25 * CGAL_PI * k;
        targets.push_back(was + length * m_mean_edge * (std::cos(a) * t1 + std::sin(a) * t2));
      }
    const std::uint32_t was_face = m_surface_face[v];
    // In mean edges. A folded quad shows its surface inside out, which costs
    // more than a point left up to a mean edge away (doc/extraction.md,
    // "Untangling folded quads").
    const double keep_within = before.front() <= 0. ? 1. : 0.2;
    std::vector<Watched_point> watched;  // made on the first candidate that raises: most vertices find none
    bool watching = false;
    std::vector<double> best = before;
    Eigen::Vector3d best_point = was;
    std::uint32_t best_face = was_face;
    for (std::size_t i = 0; i < targets.size(); ++i)
      for (double step : {1., 0.5, 0.25}) {
        if (i >= aimed && step != 1.) continue;  // the pattern has its own lengths
        Eigen::Vector3d p, n;
        std::uint32_t on = was_face;
        m_project(was + step * (targets[i] - was), on, p, n);
        if ((p - origin).norm() > m_mean_edge) continue;
        place(v, p, on);
        if (some_jacobian_around_below(v, best.front() - 1e-9)) continue;  // cannot raise best (see raises())
        const std::vector<double> after = jacobians_around(v);
        if (!raises(after, best)) continue;
        if (!watching) {
          place(v, was, was_face);
          watched = watched_around(v);
          watching = true;
          place(v, p, on);
        }
        if (keeps_surface(v, watched, keep_within)) {
          best = after;
          best_point = p;
          best_face = on;
        }
      }
    place(v, best_point, best_face);
    return best_point != was;
  }

  /// Where no move of one vertex unfolds a quad (a region shaped like a
  /// triangle meshed by quads, where one corner must turn past 180 degrees;
  /// a sliver across a strip), a change of connectivity can: each folded quad
  /// tries collapsing either diagonal and turning each of its edges, the
  /// vertices of the new quads are untangled, and the change is kept where
  /// fewer quads around it are folded in the untangled poses (counted once
  /// per pose), or as many and the sorted scaled Jacobians are raised (as in
  /// `untangle_vertex()`), whatever it costs in valence: a
  /// folded quad is worse than an irregular vertex. The changes' own checks
  /// (link condition, fixed and boundary vertices untouched, the removed
  /// surface kept within half an edge) stay.
  std::size_t mend_folds(Quad_cleanup_report& report) {
    if (!untangling()) return 0;
    std::size_t mended = 0;
    const std::size_t faces_before = m_face.size();
    const auto refresh_poses = [&](std::uint32_t v) {  // where v is in the poses, after a change moved it
      if (m_surface_face[v] != none) place(v, m_point[v], m_surface_face[v]);
    };
    const auto folded = [](const std::vector<double>& j) { return std::lower_bound(j.begin(), j.end(), 1e-12) - j.begin(); };
    for (std::uint32_t f = 0; f < faces_before; ++f) {
      if (!m_face_alive[f] || worst_jacobian(m_face[f]) > 0.) continue;
      const Quad q = m_face[f];
      if (std::any_of(q.begin(), q.end(), [&](std::uint32_t v) { return m_captured[v] != 0; })) continue;
      std::vector<Change> tries;
      for (int k = 0; k < 2; ++k) tries.push_back({Kind::collapse, q[k], f, k});
      for (int k = 0; k < 4; ++k) tries.push_back({Kind::rotation, q[k], f, k});
      // The region: the vertices of the quads around the quad's vertices and
      // their neighbours (every vertex a change and its untangling move, and
      // the same for every try: a change not kept is taken back whole).
      std::vector<std::uint32_t> region;
      for (std::uint32_t v : q)
        for (std::uint32_t w : neighbours(v))
          for (std::uint32_t g : m_faces_of[w]) region.insert(region.end(), m_face[g].begin(), m_face[g].end());
      std::sort(region.begin(), region.end());
      region.erase(std::unique(region.begin(), region.end()), region.end());
      const std::vector<double> before = jacobians_of(region);
      for (const Change& c : tries) {
        const std::size_t mark = m_log.size();
        if (apply(c, no_change + 1, report) == no_change) continue;
        std::vector<std::uint32_t> touched;
        std::vector<std::pair<std::uint32_t, double>> watched;
        for (std::size_t k = mark; k < m_log.size(); ++k) {
          if (m_log[k].type == Undo::face_removed)
            for (const auto& w : m_watched[m_log[k].index]) watched.push_back(w);
          if (m_log[k].type == Undo::face_added)
            for (std::uint32_t v : m_log[k].quad) touched.push_back(v);
        }
        m_watched.resize(m_face.size());
        for (std::size_t k = mark; k < m_log.size(); ++k)
          if (m_log[k].type == Undo::face_added) m_watched[m_log[k].index] = watched;
        std::sort(touched.begin(), touched.end());
        touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
        // The untangling's moves are not logged: kept here, taken back first.
        std::vector<std::pair<Eigen::Vector3d, std::uint32_t>> applied;
        for (std::uint32_t v : touched) {
          refresh_poses(v);
          applied.push_back({m_point[v], m_surface_face[v]});
        }
        for (std::uint32_t v : touched)
          if (!m_fixed[v] && m_surface_face[v] != none) untangle_vertex(v, m_untangle_start[v]);
        std::vector<std::uint32_t> alive;
        for (std::uint32_t v : region)
          if (m_vertex_alive[v]) alive.push_back(v);
        const std::vector<double> after = jacobians_of(alive);
        if (folded(after) < folded(before) || (folded(after) == folded(before) && raises(after, before))) {
          m_log.clear();
          m_counted.clear();
          ++mended;
          break;
        }
        for (std::size_t i = 0; i < touched.size(); ++i) {
          m_point[touched[i]] = applied[i].first;
          m_surface_face[touched[i]] = applied[i].second;
        }
        undo(mark, report);
        for (std::uint32_t v : touched) refresh_poses(v);  // the only vertices moved
      }
    }
    return mended;
  }
  /// The scaled Jacobians of the quads around `vertices` (each quad once) in
  /// every untangled pose, worst first.
  std::vector<double> jacobians_of(const std::vector<std::uint32_t>& vertices) const {
    std::vector<std::uint32_t> faces;
    for (std::uint32_t v : vertices) faces.insert(faces.end(), m_faces_of[v].begin(), m_faces_of[v].end());
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    return jacobians_of_faces(faces);
  }

  /// The quad nearest to each of `m_capture`'s points, and its distance.
  bool nearest_quads(std::vector<double>& distance, std::vector<std::uint32_t>& nearest_quad) const {
    using K = Kernel;
    using Triangles = std::vector<K::Triangle_3>;
    using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>>>;
    Triangles triangles;
    std::vector<std::uint32_t> quad_of;
    for (std::uint32_t f = 0; f < m_face.size(); ++f) {
      if (!m_face_alive[f]) continue;
      const Quad& q = m_face[f];
      for (const K::Triangle_3& t : {K::Triangle_3(point(q[0]), point(q[1]), point(q[2])), K::Triangle_3(point(q[0]), point(q[2]), point(q[3]))})
        if (!t.is_degenerate()) { triangles.push_back(t); quad_of.push_back(f); }
    }
    if (triangles.empty()) return false;
    Tree tree(triangles.cbegin(), triangles.cend());
    tree.build();
    tree.accelerate_distance_queries();
    distance.resize(m_capture.size());
    nearest_quad.resize(m_capture.size());
    with_threads(m_threads, [&] {
      parallel_for_each_index(m_capture.size(), m_threads, [&](std::size_t i) {
        const Eigen::Vector3d& p = m_capture[i].point;
        const K::Point_3 x(p.x(), p.y(), p.z());
        const auto hit = tree.closest_point_and_primitive(x);
        distance[i] = std::sqrt(CGAL::squared_distance(x, hit.first));
        nearest_quad[i] = quad_of[std::size_t(hit.second - triangles.cbegin())];
      });
    });
    return true;
  }
  /// Each surface point of `m_capture` listed at its nearest quad, with its
  /// distance: what the untangling must not uncover.
  void watch_surface() {
    m_watched.assign(m_face.size(), {});
    std::vector<double> distance;
    std::vector<std::uint32_t> nearest_quad;
    if (m_capture.empty() || !nearest_quads(distance, nearest_quad)) return;
    for (std::uint32_t i = 0; i < m_capture.size(); ++i) m_watched[nearest_quad[i]].push_back({i, distance[i]});
  }

  bool write_output(Mesh& out) {
    std::vector<Mesh::Vertex_index> id(m_point.size());
    auto inserted = out.add_property_map<Mesh::Vertex_index, char>("v:inserted", 0).first;
    auto surface_face = out.add_property_map<Mesh::Vertex_index, std::uint32_t>("v:face", none).first;
    for (std::uint32_t v = 0; v < m_point.size(); ++v)
      if (m_vertex_alive[v] && !m_faces_of[v].empty()) {
        id[v] = out.add_vertex(Mesh::Point(m_point[v].x(), m_point[v].y(), m_point[v].z()));
        inserted[id[v]] = m_inserted[v];
        surface_face[id[v]] = m_surface_face[v];
      }
    for (std::uint32_t f = 0; f < m_face.size(); ++f) {
      if (!m_face_alive[f]) continue;
      const Quad& q = m_face[f];
      if (out.add_face(id[q[0]], id[q[1]], id[q[2]], id[q[3]]) == Mesh::null_face()) return false;
    }
    auto feature = out.add_property_map<Mesh::Edge_index, char>("e:feature", 0).first;
    for (const auto& [a, b] : m_feature_edges) {
      const auto h = out.halfedge(id[a], id[b]);
      if (h == Mesh::null_halfedge()) return false;
      feature[out.edge(h)] = 1;
    }
    const auto euler = [](const Mesh& m) {
      return long(m.number_of_vertices()) - long(m.number_of_edges()) + long(m.number_of_faces());
    };
    std::size_t border_in = 0, border_out = 0;
    for (auto h : m_input.halfedges()) border_in += m_input.is_border(h);
    for (auto h : out.halfedges()) border_out += out.is_border(h);
    // Every vertex one fan: as many faces around it as faces list it.
    std::vector<std::size_t> listed(out.number_of_vertices(), 0);
    for (auto f : out.faces())
      for (auto v : CGAL::vertices_around_face(out.halfedge(f), out)) ++listed[std::size_t(v)];
    for (auto v : out.vertices()) {
      std::size_t around = 0;
      for (auto f : CGAL::faces_around_target(out.halfedge(v), out)) around += f != Mesh::null_face();
      if (around != listed[std::size_t(v)]) return false;
    }
    return euler(out) == euler(m_input) && border_in == border_out && out.is_valid(false);
  }
};

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
