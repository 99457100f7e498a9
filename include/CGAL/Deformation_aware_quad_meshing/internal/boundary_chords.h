// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_BOUNDARY_CHORDS_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_BOUNDARY_CHORDS_H

#include <CGAL/Deformation_aware_quad_meshing/internal/sheet_projection.h>
#include <CGAL/Deformation_aware_quad_meshing/rosy_field.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {
namespace internal {

/// Visits the boundary edges after (`forward`) or before boundary edge k of
/// face f along its loop, at most `max_edges`, up to a corner of the loop
/// (see `is_line_corner`: the cusps where the lips of a shut mouth meet);
/// `visit(g, j)` for edge j of face g returns false to stop.
template <typename Visit>
void walk_boundary(const Triangle_geometry& d, std::uint32_t f, int k, bool forward, int max_edges, Visit visit) {
  for (int step = 0; step < max_edges; ++step) {
    std::uint32_t g;
    int j;
    if (!d.next_boundary_edge(f, k, forward, g, j)) return;
    const auto& t = d.triangles[f];
    const Eigen::Vector3d& shared = d.reference_points[forward ? t[(k + 1) % 3] : t[k]];
    const Eigen::Vector3d& before = d.reference_points[forward ? t[k] : t[(k + 1) % 3]];
    const Eigen::Vector3d& after = d.reference_points[forward ? d.triangles[g][(j + 1) % 3] : d.triangles[g][j]];
    if (is_line_corner(before - shared, after - shared) || !visit(g, j)) return;
    f = g;
    k = j;
  }
}

/// A point on the reference's boundary: on side `side` of `face` (a boundary
/// edge, from vertex `side` to `side + 1`), at `t` along it.
struct Boundary_point {
  std::uint32_t face = std::uint32_t(-1);
  int side = -1;
  double t = 0.;
};

/// The reference's boundary in every pose the metric combined, for the quad
/// mesh's boundary vertices, which lie on it. A quad boundary edge is a chord
/// of the boundary between its two ends; where a pose bends the boundary
/// (the lips of a mouth shut in pose 0 and open in another), the chord leaves
/// it by its sagitta, L^2 k / 8 for a chord of length L on a curve of
/// curvature k. `balance()` finds the point between two others where the two
/// chords' worst sagittas over the poses are equal, so that boundary vertices
/// crowd where some pose bends the boundary and spread where none does (see
/// `Quad_cleanup::slide_boundary`). The curvature is the reference polyline's
/// turning per length, interpolated along it: the polyline's own corners
/// would otherwise pull quad vertices onto the reference's vertices.
class Boundary_chords {
public:
  /// The boundary vertices of `g` (sorted), whose positions in each pose
  /// the constructor takes.
  static std::vector<std::uint32_t> boundary_vertices(const Triangle_geometry& g) {
    std::vector<std::uint32_t> v;
    for (std::size_t f = 0; f < g.number_of_faces(); ++f)
      for (int k = 0; k < 3; ++k)
        if (g.face_neighbours[f][k] < 0) v.push_back(g.triangles[f][k]);
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
  }

  /// The points of `vertices` (from `boundary_vertices()`) among a pose's.
  static std::vector<Eigen::Vector3d> positions_of(const std::vector<std::uint32_t>& vertices,
                                                   const std::vector<Eigen::Vector3d>& points) {
    std::vector<Eigen::Vector3d> p;
    p.reserve(vertices.size());
    for (std::uint32_t v : vertices) p.push_back(points[v]);
    return p;
  }

  /// `vertices` from `boundary_vertices(g)`; `poses[i][j]` is vertex
  /// `vertices[j]` in pose i (none: pose 0 alone, from g's points). Of many
  /// poses, the `max_poses` that bend the boundary most are kept (see
  /// `keep_bending_poses()`).
  Boundary_chords(const Triangle_geometry& g, std::vector<std::uint32_t> vertices,
                  std::vector<std::vector<Eigen::Vector3d>> poses, std::size_t max_poses = 16)
      : m_g(g), m_vertices(std::move(vertices)), m_poses(std::move(poses)) {
    if (m_poses.empty()) m_poses.push_back(positions_of(m_vertices, g.reference_points));
    const std::size_t n = m_vertices.size();
    m_along.assign(n, {n, n});
    for (std::size_t f = 0; f < g.number_of_faces(); ++f)
      for (int k = 0; k < 3; ++k)
        if (g.face_neighbours[f][k] < 0) {
          const std::size_t a = slot(g.triangles[f][k]), b = slot(g.triangles[f][(k + 1) % 3]);
          m_along[a][1] = b;
          m_along[b][0] = a;
        }
    m_corner.assign(n, 0);
    for (std::size_t v = 0; v < n; ++v) {
      const auto [a, b] = m_along[v];
      const Eigen::Vector3d& x = g.reference_points[m_vertices[v]];
      m_corner[v] = a == n || b == n || is_line_corner(g.reference_points[m_vertices[a]] - x, g.reference_points[m_vertices[b]] - x);
    }
    keep_bending_poses(max_poses);
    m_curvature.assign(m_poses.size(), std::vector<double>(n, 0.));
    for (std::size_t i = 0; i < m_poses.size(); ++i)
      for (std::size_t v = 0; v < n; ++v)
        if (!m_corner[v]) m_curvature[i][v] = turning_per_length(m_poses[i], v);
  }

  std::size_t number_of_poses() const { return m_poses.size(); }

  /// The nearest point to p on a boundary edge of `face`, or else of a face
  /// sharing a vertex with it; false if there is none.
  bool locate(const Eigen::Vector3d& p, std::uint32_t face, Boundary_point& out) const {
    if (face >= m_g.number_of_faces()) return false;
    double best = std::numeric_limits<double>::infinity();
    auto try_face = [&](std::uint32_t f) {
      for (int k = 0; k < 3; ++k)
        if (m_g.face_neighbours[f][k] < 0) try_edge(p, f, k, best, out);
    };
    try_face(face);
    if (best < std::numeric_limits<double>::infinity()) return true;
    for (std::uint32_t v : m_g.triangles[face])
      for (std::size_t i = m_g.vertex_face_offsets[v]; i < m_g.vertex_face_offsets[v + 1]; ++i) try_face(m_g.vertex_faces[i]);
    return best < std::numeric_limits<double>::infinity();
  }

  /// The nearest point to p on the boundary line through `from`, followed
  /// both ways over at most `max_edges` edges, never past a corner: a point
  /// of one lip of a shut mouth is found on that lip, though the other lies
  /// at the same place in pose 0.
  Boundary_point locate_along(const Eigen::Vector3d& p, const Boundary_point& from, int max_edges = 64) const {
    double best = std::numeric_limits<double>::infinity();
    Boundary_point out = from;
    try_edge(p, from.face, from.side, best, out);
    for (bool forward : {true, false})
      walk_boundary(m_g, from.face, from.side, forward, max_edges, [&](std::uint32_t f, int k) {
        try_edge(p, f, k, best, out);
        return true;
      });
    return out;
  }

  /// Whether a and b lie on one stretch of boundary (within `max_edges`, no
  /// corner between), or one is at a corner that the other's stretch ends in.
  bool joined(const Boundary_point& a, const Boundary_point& b, int max_edges = 64) const {
    std::vector<Step> path;
    if (shorter_path(a, b, max_edges, path)) return true;
    auto reaches = [&](const Boundary_point& from, const Boundary_point& corner) {
      return at_corner(corner) && (point(locate_along(point(corner), from, max_edges)) - point(corner)).norm() <= 1e-9 * m_g.mesh_scale;
    };
    return reaches(a, b) || reaches(b, a);
  }

  /// The point of p's boundary stretch that both `previous` and `next` (its
  /// neighbours along the quad boundary) are joined to (see `joined()`): `at`
  /// itself, or the point at the same place on the other lip of a slit shut
  /// in pose 0, where the two lips coincide and the vertex's face can name
  /// either; false if neither is joined to both.
  bool on_neighbours_stretch(const Boundary_point& previous, const Boundary_point& at, const Boundary_point& next,
                             Boundary_point& out, int max_edges = 64) const {
    out = at;
    if (joined(at, previous, max_edges) && joined(at, next, max_edges)) return true;
    const Eigen::Vector3d p = point(at);
    for (const Boundary_point& from : {next, previous}) {
      const Boundary_point twin = locate_along(p, from, max_edges);
      if ((point(twin) - p).norm() > 1e-9 * m_g.mesh_scale) continue;
      if (joined(twin, previous, max_edges) && joined(twin, next, max_edges)) {
        out = twin;
        return true;
      }
    }
    return false;
  }

  /// Pose 0 (reference) position of a boundary point.
  Eigen::Vector3d point(const Boundary_point& p) const {
    const auto& t = m_g.triangles[p.face];
    return (1. - p.t) * m_g.reference_points[t[p.side]] + p.t * m_g.reference_points[t[(p.side + 1) % 3]];
  }

  /// The worst sagitta over the poses of the chord from a to b; NaN if they
  /// are not on one stretch of boundary (within `max_edges`, no corner between).
  double sagitta(const Boundary_point& a, const Boundary_point& b, int max_edges = 64) const {
    std::vector<Step> path;
    return shorter_path(a, b, max_edges, path) ? sagitta_along(path) : std::nan("");
  }

  /// The point between `previous` and `next` where the two chords to them
  /// have equal sagittas, each plus its sagitta on a circle one diagonal in
  /// radius (its length squared over 8 diagonals), so that the point is the
  /// middle where no pose bends the boundary; false if the two are not on
  /// one stretch of boundary.
  bool balance(const Boundary_point& previous, const Boundary_point& next, Boundary_point& out,
               int max_edges = 64) const {
    std::vector<Step> path;
    if (!shorter_path(previous, next, max_edges, path)) return false;
    const double total = length(path), bend = 1. / (8. * m_g.mesh_scale);
    std::vector<Step> left, right;
    auto imbalance = [&](double s) {
      split(path, s, left, right);
      return sagitta_along(left) + bend * s * s - sagitta_along(right) - bend * (total - s) * (total - s);
    };
    double lo = 0., hi = total;
    for (int it = 0; it < 30 && hi - lo > 1e-6 * total; ++it) {
      const double mid = 0.5 * (lo + hi);
      (imbalance(mid) < 0. ? lo : hi) = mid;
    }
    split(path, 0.5 * (lo + hi), left, right);
    out = left.back().to;
    return true;
  }

  /// The point `fraction` of the way from a to b along the boundary (pose 0
  /// lengths); false if they are not on one stretch of it.
  bool between(const Boundary_point& a, const Boundary_point& b, double fraction, Boundary_point& out,
               int max_edges = 64) const {
    std::vector<Step> path;
    if (!shorter_path(a, b, max_edges, path)) return false;
    if (!same(path.front().from, a)) fraction = 1. - fraction;
    std::vector<Step> left, right;
    split(path, std::clamp(fraction, 0., 1.) * length(path), left, right);
    out = left.back().to;
    return true;
  }

private:
  /// A piece of one boundary edge, from `from` to `to` (same face and side).
  struct Step {
    Boundary_point from, to;
    double length;
  };

  static bool same(const Boundary_point& a, const Boundary_point& b) {
    return a.face == b.face && a.side == b.side && a.t == b.t;
  }
  static double length(const std::vector<Step>& path) {
    double l = 0.;
    for (const Step& s : path) l += s.length;
    return l;
  }
  double edge_length(std::uint32_t f, int k) const {
    const auto& t = m_g.triangles[f];
    return (m_g.reference_points[t[(k + 1) % 3]] - m_g.reference_points[t[k]]).norm();
  }
  void try_edge(const Eigen::Vector3d& p, std::uint32_t f, int k, double& best, Boundary_point& out) const {
    const auto& t = m_g.triangles[f];
    const Sheet_location l = closest_on_side(p, {m_g.reference_points[t[0]], m_g.reference_points[t[1]], m_g.reference_points[t[2]]}, k);
    if (l.distance < best) { best = l.distance; out = {f, k, l.barycentric[(k + 1) % 3]}; }
  }

  /// The pieces of boundary edges from a forward to b, over at most
  /// `max_edges` edges and no corner.
  bool walk(const Boundary_point& a, const Boundary_point& b, int max_edges, std::vector<Step>& path) const {
    path.clear();
    if (a.face == b.face && a.side == b.side && b.t >= a.t) {
      path.push_back({a, b, (b.t - a.t) * edge_length(a.face, a.side)});
      return true;
    }
    path.push_back({a, {a.face, a.side, 1.}, (1. - a.t) * edge_length(a.face, a.side)});
    bool reached = false;
    walk_boundary(m_g, a.face, a.side, true, max_edges, [&](std::uint32_t f, int k) {
      if (f == a.face && k == a.side) return false;  // around a loop without corners
      const double l = edge_length(f, k);
      reached = f == b.face && k == b.side;
      path.push_back({{f, k, 0.}, reached ? b : Boundary_point{f, k, 1.}, (reached ? b.t : 1.) * l});
      return !reached;
    });
    return reached;
  }

  /// The shorter of the walks from a to b and from b to a.
  bool shorter_path(const Boundary_point& a, const Boundary_point& b, int max_edges, std::vector<Step>& path) const {
    std::vector<Step> back;
    const bool forward = walk(a, b, max_edges, path), backward = walk(b, a, max_edges, back);
    if (backward && (!forward || length(back) < length(path))) path.swap(back);
    return forward || backward;
  }

  /// `path` cut at arc length s: the pieces before and after it.
  static void split(const std::vector<Step>& path, double s, std::vector<Step>& left, std::vector<Step>& right) {
    left.clear();
    right.clear();
    double done = 0.;
    for (const Step& p : path) {
      if (!right.empty()) { right.push_back(p); continue; }
      if (done + p.length < s) { left.push_back(p); done += p.length; continue; }
      const double u = p.length > 0. ? (s - done) / p.length : 0.;
      Boundary_point cut = p.from;
      cut.t = p.from.t + u * (p.to.t - p.from.t);
      left.push_back({p.from, cut, s - done});
      right.push_back({cut, p.to, p.length - (s - done)});
    }
    if (left.empty()) left.push_back({path.front().from, path.front().from, 0.});
    if (right.empty()) right.push_back({path.back().to, path.back().to, 0.});
  }

  /// Whether p is (within 1e-9 of the edge) at an end of its edge that is a
  /// corner of the loop.
  bool at_corner(const Boundary_point& p) const {
    const auto& t = m_g.triangles[p.face];
    return (p.t <= 1e-9 && m_corner[slot(t[p.side])]) || (p.t >= 1. - 1e-9 && m_corner[slot(t[(p.side + 1) % 3])]);
  }

  /// Turning angle over the mean of the two edges at boundary vertex v.
  double turning_per_length(const std::vector<Eigen::Vector3d>& x, std::size_t v) const {
    const auto [a, b] = m_along[v];
    const Eigen::Vector3d in = x[v] - x[a], out = x[b] - x[v];
    const double l = 0.5 * (in.norm() + out.norm());
    if (!(l > 0.)) return 0.;
    return std::atan2(in.cross(out).norm(), in.dot(out)) / l;
  }

  /// The curvature of pose i at t along edge k of face f, interpolated
  /// between its ends (a corner takes the other end's).
  double curvature_at(std::size_t i, const Boundary_point& p) const {
    const auto& t = m_g.triangles[p.face];
    const std::size_t a = slot(t[p.side]), b = slot(t[(p.side + 1) % 3]);
    const double ka = m_corner[a] ? m_curvature[i][b] : m_curvature[i][a];
    const double kb = m_corner[b] ? ka : m_curvature[i][b];
    return (1. - p.t) * ka + p.t * kb;
  }

  Eigen::Vector3d position(std::size_t i, const Boundary_point& p) const {
    const auto& t = m_g.triangles[p.face];
    return (1. - p.t) * m_poses[i][slot(t[p.side])] + p.t * m_poses[i][slot(t[(p.side + 1) % 3])];
  }

  /// The worst over the poses of the chord's length squared times the
  /// largest curvature along the path, over 8.
  double sagitta_along(const std::vector<Step>& path) const {
    double worst = 0.;
    for (std::size_t i = 0; i < m_poses.size(); ++i) {
      double k = 0.;
      for (const Step& s : path) k = std::max({k, curvature_at(i, s.from), curvature_at(i, s.to)});
      worst = std::max(worst, k * (position(i, path.back().to) - position(i, path.front().from)).squaredNorm() / 8.);
    }
    return worst;
  }

  /// Every chord is measured in every pose kept, for each edge it passes:
  /// with thousands of frames that is too slow. Kept: the poses in which
  /// some boundary vertex strays farthest from the chord of its two boundary
  /// neighbours, those that do so for the most vertices first (ties: the
  /// earlier pose).
  void keep_bending_poses(std::size_t max_poses) {
    if (m_poses.size() <= max_poses) return;
    const std::size_t n = m_vertices.size();
    std::vector<std::size_t> wins(m_poses.size(), 0);
    for (std::size_t v = 0; v < n; ++v) {
      const auto [a, b] = m_along[v];
      if (m_corner[v]) continue;
      std::size_t best = 0;
      double most = -1.;
      for (std::size_t i = 0; i < m_poses.size(); ++i) {
        const Eigen::Vector3d chord = m_poses[i][b] - m_poses[i][a], x = m_poses[i][v] - m_poses[i][a];
        const double c2 = chord.squaredNorm(), u = c2 > 0. ? std::clamp(x.dot(chord) / c2, 0., 1.) : 0.;
        if (const double d = (x - u * chord).norm(); d > most) { most = d; best = i; }
      }
      ++wins[best];
    }
    std::vector<std::size_t> order(m_poses.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return wins[i] > wins[j]; });
    order.resize(max_poses);
    std::sort(order.begin(), order.end());
    std::vector<std::vector<Eigen::Vector3d>> kept;
    for (std::size_t i : order) kept.push_back(std::move(m_poses[i]));
    m_poses = std::move(kept);
  }

  std::size_t slot(std::uint32_t v) const {
    return std::size_t(std::lower_bound(m_vertices.begin(), m_vertices.end(), v) - m_vertices.begin());
  }

  const Triangle_geometry& m_g;
  std::vector<std::uint32_t> m_vertices;                // sorted boundary vertices
  std::vector<std::vector<Eigen::Vector3d>> m_poses;     // per pose kept, per boundary vertex
  std::vector<std::array<std::size_t, 2>> m_along;       // previous and next boundary vertex (slots)
  std::vector<char> m_corner;                           // a corner of the boundary in pose 0 (or an end)
  std::vector<std::vector<double>> m_curvature;          // per pose kept, per boundary vertex
};

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
