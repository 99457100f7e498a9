// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_INTEGER_LATTICE_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_INTEGER_LATTICE_H

#include <CGAL/Deformation_aware_quad_meshing/internal/grouped.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/lattice_frame.h>

#include <algorithm>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// \ingroup PkgDAQMRef
/// What the integer parametrization did (`build_integer_lattice()`, `cancel_residuals()`,
/// `remove_flips()`, `count_lattice_defects()`).
struct Integer_parametrization_report {
  /// Non-singular faces whose edge offsets do not sum to zero (position
  /// singularities), before and after the correction.
  std::size_t position_singularities_before = 0, position_singularities_after = 0;
  std::size_t cross_singular_faces = 0;
  std::size_t combed_rotations = 0;  ///< edges whose matching stays a quarter turn after combing (cuts)
  std::size_t unit_moves = 0;        ///< unit corrections moved along dual paths
  std::size_t edge_changes = 0;      ///< edge offsets changed by one unit
  std::size_t vertex_moves = 0;      ///< single-vertex lattice moves that removed flips or long edges
  std::size_t islands_joined = 0;    ///< clusters moved onto the one lattice point all their outside neighbours share
  std::size_t unresolved_units = 0;  ///< residual units no path could cancel (left in place)
  /// Edges with an offset component beyond one cell, and faces whose integer
  /// triangle has negative area, before and after the correction.
  std::size_t long_edges_before = 0, long_edges = 0;
  std::size_t flipped_faces_before = 0, flipped_faces = 0;
  /// Cross-singular faces whose singular point (the fixed point of the
  /// lattice holonomy around the face) is not one of the face's corners: the
  /// quad mesh's irregular vertex there has no reference vertex to sit on, so
  /// the extraction leaves a non-quad to mend. Before and after the correction.
  std::size_t singularities_off_corners_before = 0, singularities_off_corners = 0;
  /// Lattice cells the offsets span, before and after the correction: half the
  /// integer triangle areas summed over the faces that are not cross-singular
  /// (a face with a residual counts by two of its edges, so the first is an
  /// estimate). After it, about the quads the extraction makes; the flow's
  /// change is where the first sizing attempt's count leaves the target.
  double lattice_cells_before = 0., lattice_cells = 0.;
  /// Unit moves made while the flow was steered toward a cell count (`Lattice_cell_target`), and the
  /// largest steering weight it used (positive: removals of cells cost more; negative: additions).
  std::size_t steered_moves = 0;
  double largest_steering = 0.;
};

namespace internal {

/// k quarter turns of lattice coordinates: (x, y) -> (-y, x) for k = 1.
inline Eigen::Matrix2i quarter_rotation(int k) {
  switch (((k % 4) + 4) % 4) {
    case 0: return Eigen::Matrix2i::Identity();
    case 1: return (Eigen::Matrix2i() << 0, -1, 1, 0).finished();
    case 2: return -Eigen::Matrix2i::Identity();
    default: return (Eigen::Matrix2i() << 0, 1, -1, 0).finished();
  }
}

/// The integer lattice offsets of the position field on the edges of a
/// triangle mesh, with the cross field combed (a spanning tree of edges gets the
/// identity matching) so that face sums are sums of rotated integer vectors.
/// Edge e = (a, b), a < b: `offset[e]` is t_ab in a's lattice coordinates,
/// `rotation[e]` k with (b's coordinates) -> (a's) = R^k.
struct Integer_lattice {
  std::vector<Eigen::Vector3d> cross;        // combed, one g-unit vector per vertex
  std::vector<Eigen::Matrix<double, 3, 2>> basis;  // per vertex, the combed lattice's steps h o, h o_perp (world)
  std::vector<std::array<std::uint32_t, 2>> edge_vertices;
  std::vector<std::int8_t> rotation;
  std::vector<Eigen::Vector2i> offset;
  std::vector<Eigen::Vector2d> continuous;   // t_ab before rounding
  std::vector<char> feature;                 // boundary or crease edge
  std::vector<std::array<std::uint32_t, 3>> face_edges;  // edge of slot k: t[k] -> t[k+1]
  std::vector<char> cross_singular;

  /// Map of edge e's offset to the offset from its end x to the other end, in
  /// x's coordinates: t_e itself from the first end, turned back and negated
  /// from the second.
  Eigen::Matrix2i seen_from(std::uint32_t e, std::uint32_t x) const {
    return edge_vertices[e][0] == x ? Eigen::Matrix2i::Identity() : Eigen::Matrix2i(-quarter_rotation(-rotation[e]));
  }
  /// Map of slot k of face f: its contribution to the face sum (in the
  /// coordinates of the face's first vertex) is A t_e.
  Eigen::Matrix2i slot_map(const std::vector<std::array<std::uint32_t, 3>>& triangles, std::size_t f, int k) const {
    const auto& t = triangles[f];
    const std::uint32_t x = t[k];
    return quarter_rotation(k == 0 ? 0 : to_first(t[0], x)) * seen_from(face_edges[f][k], x);
  }
  /// Rotation from x's coordinates to v0's, along the face edge between them.
  int to_first(std::uint32_t v0, std::uint32_t x) const {
    const std::uint32_t e = edge_between(v0, x);
    return edge_vertices[e][0] == v0 ? rotation[e] : -rotation[e];
  }
  std::uint32_t edge_between(std::uint32_t a, std::uint32_t b) const {
    const auto key = std::minmax(a, b);
    for (std::size_t k = vertex_edge_offsets[key.first]; k < vertex_edge_offsets[key.first + 1]; ++k)
      if (edge_vertices[vertex_edges[k]][1] == key.second) return vertex_edges[k];
    return std::uint32_t(-1);
  }
  Eigen::Vector2i residual(const std::vector<std::array<std::uint32_t, 3>>& triangles, std::size_t f) const {
    Eigen::Vector2i r = Eigen::Vector2i::Zero();
    for (int k = 0; k < 3; ++k) r += slot_map(triangles, f, k) * offset[face_edges[f][k]];
    return r;
  }
  /// Signed doubled area of face f's integer triangle (in its first vertex's coordinates).
  int integer_area(const std::vector<std::array<std::uint32_t, 3>>& triangles, std::size_t f) const {
    const Eigen::Vector2i u = slot_map(triangles, f, 0) * offset[face_edges[f][0]];
    const Eigen::Vector2i w = -(slot_map(triangles, f, 2) * offset[face_edges[f][2]]);
    return u.x() * w.y() - u.y() * w.x();
  }

  std::vector<std::size_t> vertex_edge_offsets;  // CSR: edges whose first vertex is v
  std::vector<std::uint32_t> vertex_edges;

  /// Frees what only the flow reads (offsets before rounding, matchings,
  /// face slots): the re-solve reads the bases and the offsets, the
  /// extraction the offsets, the features and edge_between().
  void release_flow_data() {
    std::vector<Eigen::Vector2d>().swap(continuous);
    std::vector<std::int8_t>().swap(rotation);
    std::vector<std::array<std::uint32_t, 3>>().swap(face_edges);
  }
};

/// The edges at each vertex, both ends, in edge order.
using Incident_edges = Grouped<std::uint32_t>;

inline Incident_edges incident_edges(const std::vector<std::array<std::uint32_t, 2>>& edge_vertices, std::size_t nv) {
  return Incident_edges(nv, [&](const auto& put) {
    for (std::uint32_t e = 0; e < edge_vertices.size(); ++e)
      for (std::uint32_t v : edge_vertices[e]) put(v, e);
  });
}

/// Rotation k (b's lattice coordinates -> a's = R^k) of the closest match of
/// b's cross, transported into a's plane, to a's.
inline int lattice_matching(const Lattice_frame& fa, const Lattice_frame& fb) {
  const Eigen::Matrix3d R = rotation_between_normals(fb.normal, fa.normal);
  Eigen::Matrix2d M;
  M << fa.coordinates(R * fb.basis.col(0)), fa.coordinates(R * fb.basis.col(1));
  int best = 0;
  double best_score = -1e300;
  for (int k = 0; k < 4; ++k) {
    const double score = (quarter_rotation(k).cast<double>().array() * M.array()).sum();
    if (score > best_score) { best_score = score; best = k; }
  }
  return best;
}

template <typename Domain>
Integer_lattice build_integer_lattice(const Domain& d, const Hierarchy_level& finest, std::vector<Eigen::Vector3d> cross,
                                      const std::vector<Eigen::Vector3d>& q, double h, Integer_parametrization_report& report,
                                      int threads = 0) {
  const std::size_t nv = d.number_of_vertices(), nf = d.number_of_faces();
  Integer_lattice L;
  // Edges, sorted by (a, b): deterministic ids. Temporaries here are freed
  // as soon as they are used: at 844k triangles the sides (40 MB) and the
  // adjacency lists (about 40 MB) were part of the pipeline's peak.
  {
    std::vector<std::array<std::uint32_t, 4>> half;  // a, b, face, slot
    half.reserve(3 * nf);
    for (std::size_t f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        const auto key = std::minmax(d.triangles[f][k], d.triangles[f][(k + 1) % 3]);
        half.push_back({key.first, key.second, std::uint32_t(f), std::uint32_t(k)});
      }
    parallel_sort_distinct(half.begin(), half.end(), threads);  // (a, b, face, slot) are distinct
    auto starts_edge = [&](std::size_t i) { return i == 0 || half[i][0] != half[i - 1][0] || half[i][1] != half[i - 1][1]; };
    std::size_t edges = 0;
    for (std::size_t i = 0; i < half.size(); ++i) edges += starts_edge(i);
    L.edge_vertices.reserve(edges);
    L.feature.assign(edges, 0);
    L.face_edges.assign(nf, {0u, 0u, 0u});
    for (std::size_t i = 0; i < half.size(); ++i) {
      if (starts_edge(i)) L.edge_vertices.push_back({half[i][0], half[i][1]});
      const std::uint32_t e = std::uint32_t(L.edge_vertices.size() - 1);
      L.face_edges[half[i][2]][half[i][3]] = e;
      if (d.is_feature_edge(half[i][2], int(half[i][3]))) L.feature[e] = 1;
    }
  }
  const std::size_t ne = L.edge_vertices.size();
  L.vertex_edge_offsets.assign(nv + 1, 0);
  for (const auto& ev : L.edge_vertices) ++L.vertex_edge_offsets[ev[0] + 1];
  for (std::size_t v = 0; v < nv; ++v) L.vertex_edge_offsets[v + 1] += L.vertex_edge_offsets[v];
  L.vertex_edges.resize(ne);
  {
    std::vector<std::size_t> fill(L.vertex_edge_offsets.begin(), L.vertex_edge_offsets.end() - 1);
    for (std::uint32_t e = 0; e < ne; ++e) L.vertex_edges[fill[L.edge_vertices[e][0]]++] = e;
  }

  // Comb: breadth first over vertices, each new vertex takes the member of
  // its cross that matches its parent's, so tree edges get the identity.
  // Only the steps are kept per vertex, the frames are rebuilt from them
  // when needed (all of them were 61 MB of the peak at 844k triangles).
  L.basis.resize(nv);
  parallel_for_each_index(nv, threads, [&](std::size_t v) { L.basis[v] = lattice_frame(finest, v, cross[v], h).basis; });
  auto frame = [&](std::uint32_t v) { return Lattice_frame(finest.position[v], finest.normal[v], L.basis[v]); };
  {
    const Incident_edges incident = incident_edges(L.edge_vertices, nv);
    std::vector<char> seen(nv, 0);
    std::vector<std::uint32_t> queue;
    for (std::uint32_t root = 0; root < nv; ++root) {
      if (seen[root]) continue;
      seen[root] = 1;
      queue.assign(1, root);
      for (std::size_t head = 0; head < queue.size(); ++head) {
        const std::uint32_t i = queue[head];
        const Lattice_frame fi = frame(i);
        for (std::uint32_t e : incident[i]) {
          const std::uint32_t j = L.edge_vertices[e][0] == i ? L.edge_vertices[e][1] : L.edge_vertices[e][0];
          if (seen[j]) continue;
          seen[j] = 1;
          // R^k maps j's coordinates to i's; j's member c = -k makes it the identity.
          const int k = lattice_matching(fi, frame(j));
          const Rosy_vertex rv = rosy_vertex(finest.normal[j], finest.metric[j].matrix());
          for (int c = 0; c < ((4 - k) % 4); ++c) cross[j] = quarter_turn(rv, cross[j]);
          L.basis[j] = lattice_frame(finest, j, cross[j], h).basis;
          queue.push_back(j);
        }
      }
    }
  }
  L.cross = std::move(cross);

  L.rotation.resize(ne);
  L.offset.resize(ne);
  L.continuous.resize(ne);
  // Per vertex (its edges to higher vertices) and per face in parallel: each
  // edge and face is written once, the counts are taken after.
  parallel_for_each_index(nv, threads, [&](std::size_t a) {
    const Lattice_frame fa = frame(std::uint32_t(a));
    for (std::size_t k = L.vertex_edge_offsets[a]; k < L.vertex_edge_offsets[a + 1]; ++k) {
      const std::uint32_t e = L.vertex_edges[k], b = L.edge_vertices[e][1];
      L.rotation[e] = lattice_matching(fa, frame(b));
      L.continuous[e] = fa.coordinates(fa.project(q[b]) - q[a]);
      L.offset[e] = Eigen::Vector2i(int(std::lround(L.continuous[e].x())), int(std::lround(L.continuous[e].y())));
    }
  });
  report.combed_rotations += std::size_t(std::count_if(L.rotation.begin(), L.rotation.end(), [](auto r) { return r != 0; }));
  L.cross_singular.assign(nf, 0);
  parallel_for_each_index(nf, threads, [&](std::size_t f) {
    const auto& t = d.triangles[f];
    const int s = L.to_first(t[0], t[1]) + L.to_first(t[1], t[2]) + L.to_first(t[2], t[0]);
    if (((s % 4) + 4) % 4 != 0 || d.degenerate[f]) L.cross_singular[f] = 1;
  });
  report.cross_singular_faces += std::size_t(std::count(L.cross_singular.begin(), L.cross_singular.end(), char(1)));
  return L;
}

/// Defects of an integer lattice: position-singular and flipped faces (cross-singular
/// faces are not counted), and edges with an offset component beyond one cell.
struct Lattice_defects {
  std::size_t position_singular = 0, flipped = 0, long_edges = 0, singular_off_corners = 0;
  double cells = 0.;  // half the integer area of the faces that are not cross-singular
};

/// Whether face f has a singular point: cross-singular and not degenerate
/// (degenerate faces are marked cross-singular too, so that they take any unit).
template <typename Domain>
bool has_singular_point(const Domain& d, const Integer_lattice& L, std::size_t f) {
  return L.cross_singular[f] && !d.degenerate[f];
}

/// How far the singular point of cross-singular face f is from the nearest of
/// its corners, in lattice units (L1 norm, 0 when it is a corner); the point
/// solves pos_A + R_A y = pos_B + R_B y for v2's coordinates y, where A goes
/// from v0 through v1 to v2 and B straight from v0 to v2.
template <typename Domain>
double singular_point_offset(const Domain& d, const Integer_lattice& L, std::size_t f) {
  const std::array<std::uint32_t, 3> v = d.triangles[f];
  const Eigen::Vector2i u = L.slot_map(d.triangles, f, 0) * L.offset[L.face_edges[f][0]];
  const Eigen::Vector2i pos_a = u + L.slot_map(d.triangles, f, 1) * L.offset[L.face_edges[f][1]];
  const Eigen::Vector2i pos_b = -(L.slot_map(d.triangles, f, 2) * L.offset[L.face_edges[f][2]]);
  const Eigen::Matrix2d ra = quarter_rotation(L.to_first(v[0], v[1]) + L.to_first(v[1], v[2])).cast<double>();
  const Eigen::Matrix2d rb = quarter_rotation(L.to_first(v[0], v[2])).cast<double>();
  const Eigen::Matrix2d m = ra - rb;
  if (std::abs(m.determinant()) < 0.5) return 0.;  // no holonomy (a degenerate face)
  const Eigen::Vector2d y = m.inverse() * (pos_b - pos_a).cast<double>();
  const Eigen::Vector2d x = pos_b.cast<double>() + rb * y;
  double best = x.lpNorm<1>();
  best = std::min(best, (x - u.cast<double>()).lpNorm<1>());
  best = std::min(best, (x - pos_b.cast<double>()).lpNorm<1>());
  return best;
}

template <typename Domain>
Lattice_defects lattice_defects(const Domain& d, const Integer_lattice& L) {
  Lattice_defects n;
  for (std::size_t f = 0; f < d.number_of_faces(); ++f) {
    if (L.cross_singular[f]) {
      if (has_singular_point(d, L, f) && singular_point_offset(d, L, f) > 1e-9) ++n.singular_off_corners;
      continue;
    }
    if (L.residual(d.triangles, f) != Eigen::Vector2i::Zero()) ++n.position_singular;
    const int area = L.integer_area(d.triangles, f);
    if (area < 0) ++n.flipped;
    n.cells += 0.5 * double(area);
  }
  for (const Eigen::Vector2i& t : L.offset)
    if (t.cwiseAbs().maxCoeff() > 1) ++n.long_edges;
  return n;
}

/// Faces (not cross-singular) around which the integer offsets do not sum to zero.
template <typename Domain>
std::vector<std::size_t> position_singular_faces(const Domain& d, const Integer_lattice& L) {
  std::vector<std::size_t> faces;
  for (std::size_t f = 0; f < d.number_of_faces(); ++f)
    if (!L.cross_singular[f] && L.residual(d.triangles, f) != Eigen::Vector2i::Zero()) faces.push_back(f);
  return faces;
}

} // namespace internal

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
