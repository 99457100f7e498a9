// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTEGER_PARAMETRIZATION_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTEGER_PARAMETRIZATION_H

#include <CGAL/Deformation_aware_quad_meshing/position_field.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <queue>
#include <unordered_map>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

namespace internal {

/// A lattice cell count for `cancel_residuals()` to end near: within
/// `cells` x (1 +- `band`). `cells` 0 leaves the flow unsteered.
struct Lattice_cell_target {
  double cells = 0.;
  double band = 0.;
};

/// Moves residual units of the face sums along cheapest dual paths until they
/// cancel: successive shortest paths of the min-cost flow of QuadriFlow
/// (Huang et al. 2018), searched on faces x 4 unit directions so that the
/// matchings (quarter turns on cut edges) are followed exactly, which a plain
/// network on u and v separately cannot do. A unit is absorbed by a face whose
/// residual it cancels, by a boundary edge along the boundary's lattice line,
/// or by a cross-singular face. The cost of changing an edge offset is the
/// increase of its squared rounding error in lattice units (the g-norm over h):
/// corrections land where the position field was least sure.
///
/// A cross-singular face is where the quad mesh gets an irregular vertex, and
/// the extraction can put that vertex only on one of the face's corners. So a
/// unit that brings the face's singular point nearer a corner is absorbed for
/// free; one that takes it away costs `singular_penalty` more (on the shared
/// sets, 30 gave the fewest irregular vertices: without the penalty 1.5 to 2.4 x
/// QuadriFlow's, with an infinite one a box whose side is not a whole number of
/// cells gets a sheared strip along its edges). Paths never pass through a
/// singular face. After the residuals, each singular face whose point is
/// still off its corners sends units of its own, to another such face or a
/// boundary. Every move lowers the sum of |residual| plus the singular
/// points' distances to their corners, so the loop ends.
///
/// Which partner a unit finds decides whether a half-row of cells is removed
/// or added along its path (a unit b moved by a lattice displacement d changes
/// the spanned area by b x d), and the long-edge penalty below falls on
/// additions: unsteered, the flow removes 2-9 % of the position field's cells
/// on organic shapes and none on smooth ones, with a noise of about 1.3 % (the
/// sizing's noise: doc/extraction.md, "Where the face count is decided").
/// With a `Lattice_cell_target`, each step also pays a weight per unit of
/// spanned area it takes away (or adds, when the count is above): the weight
/// follows, as the units are moved, how far the count is from a straight way
/// from where it started to the target's band (proportional, a dead zone of
/// 0.25 % of the target, at most 4 per half cell), so the count ends in the
/// band and the steering is spread over the whole surface. A count that starts
/// in the band and stays there is not steered at all.
template <typename Domain>
void cancel_residuals(const Domain& d, Integer_lattice& L, Integer_parametrization_report& report,
                      double singular_penalty = 30., std::size_t max_settled = 200000,
                      const Lattice_cell_target& count = Lattice_cell_target()) {
  const std::size_t nf = d.number_of_faces();
  const auto& T = d.triangles;
  const Lattice_defects before = lattice_defects(d, L);
  report.position_singularities_before = before.position_singular;
  report.flipped_faces_before = before.flipped;
  report.long_edges_before = before.long_edges;
  report.singularities_off_corners_before = before.singular_off_corners;
  report.lattice_cells_before = before.cells;
  std::vector<Eigen::Vector2i> r(nf, Eigen::Vector2i::Zero());
  for (std::size_t f = 0; f < nf; ++f)
    if (!L.cross_singular[f]) r[f] = L.residual(T, f);
  // Doubled integer area spanned by a face (0 for a cross-singular one or none), and the count as the flow goes.
  auto spanned = [&](std::int64_t f) { return f < 0 || L.cross_singular[std::size_t(f)] ? 0 : L.integer_area(T, std::size_t(f)); };
  double cells = before.cells;
  double steering = 0.;  // > 0: a step pays this per doubled unit of area it removes; < 0: per unit it adds
  const bool steered = count.cells > 0.;
  const double low = count.cells * (1. - count.band), high = count.cells * (1. + count.band);
  const double start_low = std::min(before.cells, low), start_high = std::max(before.cells, high);
  auto steer = [&](std::size_t i) {
    // The count may be anywhere between a floor and a ceiling that go
    // straight from where it started (or the band, if it started inside) to
    // the band's ends as the residuals are moved; singular points come after.
    const double progress = std::min(1., double(i + 1) / double(nf));
    const double floor = start_low + (low - start_low) * progress, ceiling = start_high + (high - start_high) * progress;
    const double dead = 0.0025 * count.cells, unit = std::max(1., 0.01 * count.cells);
    const double outside = cells < floor - dead ? floor - dead - cells : cells > ceiling + dead ? ceiling + dead - cells : 0.;
    steering = std::clamp(3. * outside / unit, -4., 4.);
    if (std::abs(steering) > std::abs(report.largest_steering)) report.largest_steering = steering;
  };
  auto steering_cost = [&](std::uint32_t e, const Eigen::Vector2i& delta, std::size_t f, std::int64_t g) {
    if (steering == 0.) return 0.;
    const int area_before = spanned(std::int64_t(f)) + spanned(g);
    L.offset[e] += delta;
    const int change = spanned(std::int64_t(f)) + spanned(g) - area_before;
    L.offset[e] -= delta;
    return steering > 0. ? steering * double(std::max(0, -change)) : -steering * double(std::max(0, change));
  };
  const Eigen::Vector2i units[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  auto unit_index = [&](const Eigen::Vector2i& w) { return w.x() == 1 ? 0 : w.y() == 1 ? 1 : w.x() == -1 ? 2 : 3; };
  // Along the lattice line of a feature edge only: the edge stays on it.
  auto along_feature = [&](std::uint32_t e, const Eigen::Vector2i& delta) {
    const Eigen::Vector2d& c = L.continuous[e];
    return std::abs(c.x()) >= std::abs(c.y()) ? delta.y() == 0 : delta.x() == 0;
  };
  // Changing an edge: the increase of its rounding error, plus a penalty
  // where the change alone would flip one of its faces or make it longer
  // than a cell (a path crosses two edges of every face it passes, so this
  // is a local estimate), plus a little per step for short paths.
  auto change_cost = [&](std::uint32_t e, const Eigen::Vector2i& delta, std::size_t f, std::int64_t g) {
    const Eigen::Vector2d now = L.offset[e].cast<double>() - L.continuous[e];
    const Eigen::Vector2d next = now + delta.cast<double>();
    double cost = std::max(next.squaredNorm() - now.squaredNorm(), 0.) + 0.1;
    L.offset[e] += delta;
    if ((L.offset[e]).cwiseAbs().maxCoeff() > 1) cost += 20.;
    if (!L.cross_singular[f] && L.integer_area(T, f) < 0) cost += 4.;
    if (g >= 0 && !L.cross_singular[std::size_t(g)] && L.integer_area(T, std::size_t(g)) < 0) cost += 4.;
    L.offset[e] -= delta;
    return cost;
  };
  // Neighbour face across slot k of f (and its slot), or -1.
  auto across = [&](std::size_t f, int k, int& slot) -> std::int64_t {
    const std::int32_t g = d.face_neighbours[f][k];
    if (g < 0) return -1;
    const std::uint32_t e = L.face_edges[f][k];
    for (int j = 0; j < 3; ++j)
      if (L.face_edges[std::size_t(g)][j] == e) { slot = j; return g; }
    return -1;
  };
  auto singular = [&](std::size_t f) { return has_singular_point(d, L, f); };
  auto offset_after = [&](std::size_t f, std::uint32_t e, const Eigen::Vector2i& delta) {
    L.offset[e] += delta;
    const double o = singular_point_offset(d, L, f);
    L.offset[e] -= delta;
    return o;
  };
  constexpr std::uint32_t no_edge = std::uint32_t(-1);
  struct Step { std::uint32_t state; std::uint32_t edge; Eigen::Vector2i delta; };
  // The states one search reached, hashed: dense arrays over every face slot
  // (four per face) were 81 MB at 844k triangles, for searches that reach few.
  struct Visit { double dist; Step from; };
  constexpr double unreached = std::numeric_limits<double>::infinity();
  std::unordered_map<std::uint32_t, Visit> visits;
  auto dist_of = [&](std::uint32_t s) {
    const auto it = visits.find(s);
    return it == visits.end() ? unreached : it->second.dist;
  };
  using Item = std::pair<double, std::uint32_t>;
  // The unit a residual sends first: along x while it has an x part.
  auto leading_unit = [](const Eigen::Vector2i& w) {
    return w.x() != 0 ? Eigen::Vector2i(w.x() > 0 ? 1 : -1, 0) : Eigen::Vector2i(0, w.y() > 0 ? 1 : -1);
  };
  auto needs_move = [&](std::size_t f, double& size) {
    if (singular(f)) { size = singular_point_offset(d, L, f); return size > 1e-9; }
    if (L.cross_singular[f]) return false;
    size = double(r[f].cwiseAbs().sum());
    return size > 0.;
  };
  for (std::size_t i = 0; i < 2 * nf; ++i) {  // residuals first, then singular points
    const std::size_t source = i % nf;
    double size = 0.;
    if ((i < nf) == singular(source) || !needs_move(source, size)) continue;
    const bool singular_source = singular(source);
    const int bound = int(4. * size) + 8;  // each move takes at least half a unit off; the bound only guards against a cycle
    for (int moves = 0; needs_move(source, size); ++moves) {
      if (moves > bound) { ++report.unresolved_units; break; }
      std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
      // A residual leaves in the direction of one of its units; a singular
      // point may leave in any direction that brings it nearer a corner.
      std::vector<std::uint32_t> starts;
      if (singular_source)
        for (std::uint32_t k = 0; k < 4; ++k) starts.push_back(std::uint32_t(4 * source + k));
      else
        starts.push_back(std::uint32_t(4 * source + unit_index(leading_unit(r[source]))));
      for (std::uint32_t st : starts) {
        visits[st] = {0., {st, no_edge, Eigen::Vector2i::Zero()}};
        heap.push({0., st});
      }
      std::int64_t goal = -1;        // state reached
      Step sink{0, no_edge, Eigen::Vector2i::Zero()};  // boundary edge absorbing at goal
      double goal_cost = std::numeric_limits<double>::infinity();
      std::size_t settled = 0;
      while (!heap.empty()) {
        const auto [c, s] = heap.top();
        heap.pop();
        if (c > dist_of(s) || c >= goal_cost) { if (c >= goal_cost) break; continue; }
        if (++settled > max_settled) break;
        const std::size_t f = s / 4;
        const Eigen::Vector2i w = units[s % 4];
        const bool at_start = f == source;
        if (!at_start) {
          bool absorbs = false;
          if (singular(f)) {
            const Step& came = visits.at(s).from;
            absorbs = offset_after(f, came.edge, came.delta) < singular_point_offset(d, L, f) - 1e-9;
          } else {
            absorbs = L.cross_singular[f] || (r[f] + w).cwiseAbs().sum() < r[f].cwiseAbs().sum();
          }
          if (absorbs) { goal = s; goal_cost = c; sink.edge = no_edge; break; }
          if (singular(f)) {
            if (!singular_source && c + singular_penalty < goal_cost) { goal = s; goal_cost = c + singular_penalty; sink.edge = no_edge; }
            continue;
          }
        }
        const double source_offset = singular_source && at_start ? singular_point_offset(d, L, f) : 0.;
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t e = L.face_edges[f][k];
          const Eigen::Matrix2i A = L.slot_map(T, f, k);
          const Eigen::Vector2i delta = -(A.transpose() * w);
          if (L.feature[e] && !along_feature(e, delta)) continue;
          if (singular_source && at_start && offset_after(f, e, delta) >= source_offset - 1e-9) continue;
          int slot = 0;
          const std::int64_t g = across(f, k, slot);
          const double cost = c + change_cost(e, delta, f, g) + steering_cost(e, delta, f, g);
          if (g < 0) {
            // A boundary edge absorbs the unit: only f's sum changes.
            if (cost < goal_cost) { goal = s; goal_cost = cost; sink = {s, e, delta}; }
            continue;
          }
          if (std::size_t(g) == source) continue;
          const Eigen::Vector2i w2 = L.slot_map(T, std::size_t(g), slot) * delta;  // added to g's sum
          const std::uint32_t s2 = std::uint32_t(4 * std::size_t(g) + unit_index(w2));
          Visit& v2 = visits.try_emplace(s2, Visit{unreached, Step{}}).first->second;
          if (cost < v2.dist) {
            v2 = {cost, {s, e, delta}};
            heap.push({cost, s2});
          }
        }
      }
      if (goal < 0) {
        ++report.unresolved_units;
        visits.clear();
        if (singular_source) break;
        r[source] -= leading_unit(r[source]);  // leave it: the extraction mends the face locally
        continue;
      }
      // Apply the path: every crossed edge changes by its delta; only the
      // faces on it change their sums and spanned areas.
      std::vector<std::size_t> faces_on_path{std::size_t(goal) / 4, source};
      for (std::uint32_t s = std::uint32_t(goal); visits.at(s).from.edge != no_edge; s = visits.at(s).from.state)
        faces_on_path.push_back(visits.at(s).from.state / 4);
      if (steered) {  // the running count, each face once; unsteered, nothing reads it
        std::sort(faces_on_path.begin(), faces_on_path.end());
        faces_on_path.erase(std::unique(faces_on_path.begin(), faces_on_path.end()), faces_on_path.end());
        for (std::size_t f : faces_on_path) cells -= 0.5 * spanned(std::int64_t(f));
      }
      if (sink.edge != no_edge) { L.offset[sink.edge] += sink.delta; ++report.edge_changes; }
      for (std::uint32_t s = std::uint32_t(goal);;) {
        const Step& step = visits.at(s).from;
        if (step.edge == no_edge) break;
        L.offset[step.edge] += step.delta;
        ++report.edge_changes;
        s = step.state;
      }
      for (std::size_t f : faces_on_path) r[f] = L.cross_singular[f] ? Eigen::Vector2i::Zero() : L.residual(T, f);
      ++report.unit_moves;
      if (steered) {
        for (std::size_t f : faces_on_path) cells += 0.5 * spanned(std::int64_t(f));
        if (steering != 0.) ++report.steered_moves;
        steer(i);
      }
      visits.clear();
    }
  }
}

/// The counts after the correction.
template <typename Domain>
void count_lattice_defects(const Domain& d, const Integer_lattice& L, Integer_parametrization_report& report) {
  const Lattice_defects after = lattice_defects(d, L);
  report.position_singularities_after = after.position_singular;
  report.flipped_faces = after.flipped;
  report.long_edges = after.long_edges;
  report.singularities_off_corners = after.singular_off_corners;
  report.lattice_cells = after.cells;
}

/// Joins islands of rounding to the cluster around them (see below), then
/// removes flips (faces whose integer triangle has negative area) and long
/// edges by moving single vertices to a neighbouring lattice point: a vertex
/// move changes the offsets of all its edges together, so every face sum stays
/// as it is (QuadriFlow removes flips by local offset changes too). A move is
/// kept when it lowers, around the vertex, the flipped faces and long edges
/// first, then the squared rounding error.
template <typename Domain>
void remove_flips(const Domain& d, Integer_lattice& L, Integer_parametrization_report& report, int passes = 8) {
  const std::size_t nv = d.number_of_vertices(), nf = d.number_of_faces();
  const auto& T = d.triangles;
  const Incident_edges vertex_edges = incident_edges(L.edge_vertices, nv);
  auto badness = [&](std::uint32_t v) {
    double b = 0.;
    for (std::size_t k = d.vertex_face_offsets[v]; k < d.vertex_face_offsets[v + 1]; ++k) {
      const std::size_t f = d.vertex_faces[k];
      if (!L.cross_singular[f] && L.integer_area(T, f) < 0) b += 100.;
      // A move must not take a singular point off the corners.
      if (has_singular_point(d, L, f)) b += 100. * singular_point_offset(d, L, f);
    }
    for (std::uint32_t e : vertex_edges[v]) {
      if (L.offset[e].cwiseAbs().maxCoeff() > 1) b += 100.;
      b += (L.offset[e].cast<double>() - L.continuous[e]).squaredNorm();
    }
    return b;
  };
  // Moves vertex v by delta (in v's lattice coordinates).
  auto shift = [&](std::uint32_t v, const Eigen::Vector2i& delta) {
    for (std::uint32_t e : vertex_edges[v])
      L.offset[e] += L.edge_vertices[e][0] == v ? Eigen::Vector2i(-delta) : Eigen::Vector2i(quarter_rotation(L.rotation[e]) * delta);
  };
  // A cluster (vertices at one lattice point) whose outside edges all lead to
  // one other lattice point is an island of rounding inside that point's
  // cluster: the extraction cannot collapse the ring around it (the link
  // condition fails) and leaves irregular vertices there. Moved onto the
  // point, it joins the cluster; face sums do not change. Measured on the cube,
  // shape metric, combine max, 4000 quads: 44 refused collapses and 44
  // irregular vertices before. Clusters are taken within one chart (no
  // quarter turn inside). Moving clusters that touch two or three others onto
  // the most connected one gave mixed results (cat 156 -> 145 -> 129,
  // cheburashka 64 -> 74 -> 89 irregular vertices at 4000 quads) and is not done.
  std::vector<std::uint32_t> cluster_of(nv);
  std::iota(cluster_of.begin(), cluster_of.end(), 0u);
  auto root = [&](std::uint32_t x) {
    while (cluster_of[x] != x) x = cluster_of[x] = cluster_of[cluster_of[x]];
    return x;
  };
  for (std::uint32_t e = 0; e < L.edge_vertices.size(); ++e)
    if (L.offset[e].isZero() && L.rotation[e] == 0)
      cluster_of[root(L.edge_vertices[e][0])] = root(L.edge_vertices[e][1]);
  const Grouped<std::uint32_t> members(nv, [&](const auto& put) {
    for (std::uint32_t v = 0; v < nv; ++v) put(root(v), v);
  });
  for (std::size_t cluster = 0; cluster < nv; ++cluster) {
    const Grouped<std::uint32_t>::Range c = members[cluster];
    bool keep = false, first = true, island = true;
    Eigen::Vector2i t = Eigen::Vector2i::Zero();
    for (std::uint32_t v : c) {
      for (std::size_t k = d.vertex_face_offsets[v]; k < d.vertex_face_offsets[v + 1]; ++k)
        keep = keep || L.cross_singular[d.vertex_faces[k]];
      for (std::uint32_t e : vertex_edges[v]) {
        keep = keep || L.feature[e];
        const std::uint32_t w = L.edge_vertices[e][0] == v ? L.edge_vertices[e][1] : L.edge_vertices[e][0];
        if (root(w) == root(v)) continue;
        const Eigen::Vector2i o = L.seen_from(e, v) * L.offset[e];
        if (first) { t = o; first = false; }
        island = island && o == t;
      }
    }
    if (keep || first || !island || t.isZero()) continue;
    for (std::uint32_t v : c) shift(v, t);
    ++report.islands_joined;
  }
  const Eigen::Vector2i moves[8] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}, {1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
  for (int pass = 0; pass < passes; ++pass) {
    std::vector<std::uint32_t> candidates;
    for (std::size_t f = 0; f < nf; ++f)
      if (!L.cross_singular[f] && L.integer_area(T, f) < 0)
        for (std::uint32_t v : T[f]) candidates.push_back(v);
    for (std::uint32_t e = 0; e < L.edge_vertices.size(); ++e)
      if (L.offset[e].cwiseAbs().maxCoeff() > 1)
        for (std::uint32_t v : L.edge_vertices[e]) candidates.push_back(v);
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    std::size_t improved = 0;
    for (std::uint32_t v : candidates) {
      // Boundary and crease vertices stay on their lattice line.
      bool on_feature = false;
      for (std::uint32_t e : vertex_edges[v]) on_feature = on_feature || L.feature[e];
      if (on_feature) continue;
      const double before = badness(v);
      double best = before;
      int best_move = -1;
      for (int m = 0; m < 8; ++m) {
        shift(v, moves[m]);
        const double b = badness(v);
        shift(v, -moves[m]);
        if (b < best - 1e-9) { best = b; best_move = m; }
      }
      if (best_move >= 0) { shift(v, moves[best_move]); ++improved; ++report.vertex_moves; }
    }
    if (improved == 0) break;
  }
}

/// The lattice points re-solved with the integer offsets fixed, each in its
/// own vertex's tangent plane: q_v = p_v + B_v d_v with two unknowns d_v (lattice
/// units) per vertex, least squares over edges of the offset's residual
/// P_e (q_b - q_a - B_a t_ab) in the plane of the edge's mean normal (P_e
/// projects it there), plus a weak pull (`anchor` times the squared distance)
/// to the position field's points, which fixes the phase. Unlike a solve for free
/// points in space, whose edge targets are tangent steps only, it does not
/// take chords: on a part a few cells around (a hand, an ear) free points sank
/// a cell into it and slid off its tip (QuadriFlow's fixed-offset solve also
/// keeps each point in a tangent plane, of a representative vertex).
/// Conjugate gradients on the normal matrix kept as its 2 x 2 blocks (one per
/// vertex, one per edge; no sparse matrix is assembled), preconditioned by the
/// vertex blocks; every product is a gather per vertex and every sum runs in
/// vertex order, so the result does not depend on the thread count.
template <typename Domain>
std::vector<Eigen::Vector3d> solve_positions_with_offsets(const Domain& d, const Integer_lattice& L,
                                                          const std::vector<Eigen::Vector3d>& q, double anchor = 0.01,
                                                          int iterations = 400, double tolerance = 1e-8) {
  using Vector2 = Eigen::Vector2d;
  using Matrix2 = Eigen::Matrix2d;
  const std::size_t nv = d.number_of_vertices(), ne = L.edge_vertices.size();
  const std::vector<Eigen::Vector3d>& p = d.reference_points;
  const Incident_edges vertex_edges = incident_edges(L.edge_vertices, nv);
  // The plane each edge's residual is measured in (the lattice's own normals:
  // the domain's are released by now); none across a fold whose two normals
  // cancel.
  auto normal = [&](std::uint32_t v) -> Eigen::Vector3d { return L.basis[v].col(0).cross(L.basis[v].col(1)).normalized(); };
  auto in_plane_of = [&](std::size_t e) {
    const Eigen::Vector3d m = normal(L.edge_vertices[e][0]) + normal(L.edge_vertices[e][1]);
    const double n = m.norm();
    const Eigen::Vector3d unit = n > 1e-3 ? Eigen::Vector3d(m / n) : Eigen::Vector3d::Zero();
    return [unit](const auto& x) { return (x - unit * (unit.transpose() * x)).eval(); };
  };
  // The normal matrix in 2 x 2 blocks: per vertex its diagonal block, per
  // edge (a, c) the block B_a^T P_e B_c that couples them.
  std::vector<Matrix2> coupling(ne);
  parallel_for_each_index(ne, 0, [&](std::size_t e) {
    const auto in_plane = in_plane_of(e);
    coupling[e] = in_plane(L.basis[L.edge_vertices[e][0]]).transpose() * in_plane(L.basis[L.edge_vertices[e][1]]);
  });
  std::vector<Matrix2> diagonal(nv), inverse_diagonal(nv);
  std::vector<Vector2> b(nv), x(nv);
  parallel_for_each_index(nv, 0, [&](std::size_t v) {
    const Matrix2 G = L.basis[v].transpose() * L.basis[v];
    const double floor = 1e-9 * (G.trace() > 0. ? G.trace() : 1.);  // a vertex without a lattice stays put
    Matrix2 D = anchor * G + floor * Matrix2::Identity();
    const Vector2 start = (G + floor * Matrix2::Identity()).ldlt().solve(L.basis[v].transpose() * (q[v] - p[v]));
    Vector2 rhs = anchor * G * start;
    for (std::uint32_t e : vertex_edges[v]) {
      const std::uint32_t a = L.edge_vertices[e][0], c = L.edge_vertices[e][1];
      const auto in_plane = in_plane_of(e);
      const Eigen::Matrix<double, 3, 2> PB = in_plane(L.basis[v]);
      D += PB.transpose() * PB;
      const Eigen::Vector3d c_e = in_plane(p[c] - p[a] - L.basis[a] * L.offset[e].cast<double>());
      rhs -= (v == a ? -1. : 1.) * (PB.transpose() * c_e);
    }
    diagonal[v] = D;
    inverse_diagonal[v] = D.inverse();
    b[v] = rhs;
    x[v] = start;
  });
  auto apply = [&](const std::vector<Vector2>& in, std::vector<Vector2>& out) {
    parallel_for_each_index(nv, 0, [&](std::size_t v) {
      Vector2 s = diagonal[v] * in[v];
      for (std::uint32_t e : vertex_edges[v]) {
        const std::uint32_t a = L.edge_vertices[e][0], c = L.edge_vertices[e][1];
        s -= v == a ? Vector2(coupling[e] * in[c]) : Vector2(coupling[e].transpose() * in[a]);
      }
      out[v] = s;
    });
  };
  auto dot = [&](const std::vector<Vector2>& u, const std::vector<Vector2>& w) {
    double s = 0.;
    for (std::size_t v = 0; v < nv; ++v) s += u[v].dot(w[v]);
    return s;
  };
  std::vector<Vector2> r(nv), z(nv), dir(nv), Ad(nv);
  apply(x, Ad);
  for (std::size_t v = 0; v < nv; ++v) { r[v] = b[v] - Ad[v]; z[v] = inverse_diagonal[v] * r[v]; dir[v] = z[v]; }
  const double threshold = std::max(tolerance * tolerance * dot(b, b), std::numeric_limits<double>::min());
  double rz = dot(r, z);
  for (int i = 0; i < iterations && dot(r, r) >= threshold; ++i) {
    apply(dir, Ad);
    const double dAd = dot(dir, Ad);
    if (!(dAd > 0.)) break;
    const double alpha = rz / dAd;
    parallel_for_each_index(nv, 0, [&](std::size_t v) {
      x[v] += alpha * dir[v];
      r[v] -= alpha * Ad[v];
      z[v] = inverse_diagonal[v] * r[v];
    });
    const double next = dot(r, z);
    const double beta = next / rz;
    rz = next;
    parallel_for_each_index(nv, 0, [&](std::size_t v) { dir[v] = z[v] + beta * dir[v]; });
  }
  std::vector<Eigen::Vector3d> points(nv);
  parallel_for_each_index(nv, 0, [&](std::size_t v) { points[v] = p[v] + L.basis[v] * x[v]; });
  return points;
}

} // namespace internal

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
