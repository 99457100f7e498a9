// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_MULTIRESOLUTION_HIERARCHY_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_MULTIRESOLUTION_HIERARCHY_H

#include <CGAL/Deformation_aware_quad_meshing/orientation_guidance.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/parallel.h>
#include <CGAL/Deformation_aware_quad_meshing/tangent_tensor.h>

#include <algorithm>
#include <complex>
#include <initializer_list>
#include <array>
#include <cstdint>
#include <numeric>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {
namespace internal {

/// Metric transport of section 6.1: the world tangent tensor g_j of plane n_j
/// seen in plane n_i, g_ji = R^T g_j R with R the rotation from n_i to n_j, so
/// that (R_ji o)^T g_ji (R_ji o') = o^T g_j o'.
inline Eigen::Matrix3d transport_metric(const Eigen::Matrix3d& g_j, const Eigen::Vector3d& n_j, const Eigen::Vector3d& n_i) {
  const Eigen::Matrix3d R = rotation_between_normals(n_i, n_j);
  const Eigen::Matrix3d t = R.transpose() * g_j * R;
  return 0.5 * (t + t.transpose());
}

/// Weighted 4-RoSy mean of guidance directions in the plane of normal n (the
/// representation-vector average of section 5).
inline Guidance_direction merge_guidance(std::initializer_list<const Guidance_direction*> g,
                                         std::initializer_list<double> w, const Eigen::Vector3d& n) {
  const Tangent_frame frame = Tangent_frame::from_normal_and_tangent(n, Tangent_frame::any_orthogonal(n));
  std::complex<double> z(0., 0.);
  auto wi = w.begin();
  for (const Guidance_direction* d : g) {
    const Eigen::Vector2d u = frame.local(d->direction);
    const double len = u.norm();
    if (len > 0.) {
      const std::complex<double> c(u.x() / len, u.y() / len);
      z += *wi * d->weight * (c * c) * (c * c);
    }
    ++wi;
  }
  const double theta = std::arg(z) / 4.;
  return {frame.world(Eigen::Vector2d(std::cos(theta), std::sin(theta))), std::abs(z)};
}

/// A symmetric 3x3 matrix by its upper triangle. The levels' metrics are
/// exactly symmetric (sums and quotients of symmetrized transports), so the
/// full matrix comes back as the same numbers, in two thirds of the memory
/// (20 MB less over the levels at 844k triangles).
struct Symmetric_matrix3 {
  double xx = 0., xy = 0., xz = 0., yy = 0., yz = 0., zz = 0.;

  Symmetric_matrix3() = default;
  explicit Symmetric_matrix3(const Eigen::Matrix3d& m)
      : xx(m(0, 0)), xy(m(0, 1)), xz(m(0, 2)), yy(m(1, 1)), yz(m(1, 2)), zz(m(2, 2)) {}
  Eigen::Matrix3d matrix() const { return (Eigen::Matrix3d() << xx, xy, xz, xy, yy, yz, xz, yz, zz).finished(); }
  // Entrywise, as Eigen's operators on the full matrix.
  Symmetric_matrix3& operator+=(const Eigen::Matrix3d& m) {
    xx += m(0, 0); xy += m(0, 1); xz += m(0, 2); yy += m(1, 1); yz += m(1, 2); zz += m(2, 2);
    return *this;
  }
  Symmetric_matrix3& operator/=(double s) {
    xx /= s; xy /= s; xz /= s; yy /= s; yz /= s; zz /= s;
    return *this;
  }
};

/// One level of the hierarchy: vertices with position, normal, area, metric
/// (world tangent tensor), guidance, and a symmetric adjacency in CSR form.
struct Hierarchy_level {
  std::vector<Eigen::Vector3d> position, normal;
  std::vector<double> area;
  std::vector<Symmetric_matrix3> metric;
  std::vector<Guidance_direction> guidance;
  std::vector<char> boundary;
  std::vector<std::size_t> offsets;       // adjacency of vertex v: neighbours[offsets[v] .. offsets[v+1])
  std::vector<std::uint32_t> neighbours;
  std::vector<std::array<std::int64_t, 2>> fine;  // the fine vertices this one merges (second = -1 if single); empty on the finest level
  std::vector<std::vector<std::uint32_t>> colours;  // independent sets for parallel Gauss-Seidel

  std::size_t size() const { return position.size(); }
};

/// Sorted, deduplicated adjacency lists into the level's CSR arrays.
inline void set_adjacency(Hierarchy_level& l, std::vector<std::vector<std::uint32_t>>& adj) {
  std::size_t total = 0;
  for (auto& a : adj) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
    total += a.size();
  }
  l.offsets.assign(1, 0);
  l.offsets.reserve(adj.size() + 1);
  l.neighbours.clear();
  l.neighbours.reserve(total);
  for (const auto& a : adj) {
    l.neighbours.insert(l.neighbours.end(), a.begin(), a.end());
    l.offsets.push_back(l.neighbours.size());
  }
}

/// Greedy colouring in index order: deterministic, and vertices of one colour
/// share no edge, so a colour can be updated in parallel.
inline void colour_level(Hierarchy_level& l) {
  const std::size_t n = l.size();
  std::vector<int> colour(n, -1);
  std::vector<char> used;
  int count = 0;
  for (std::size_t v = 0; v < n; ++v) {
    used.assign(std::size_t(count) + 1, 0);
    for (std::size_t k = l.offsets[v]; k < l.offsets[v + 1]; ++k) {
      const int c = colour[l.neighbours[k]];
      if (c >= 0) used[std::size_t(c)] = 1;
    }
    int c = 0;
    while (used[std::size_t(c)]) ++c;
    colour[v] = c;
    count = std::max(count, c + 1);
  }
  l.colours.assign(std::size_t(count), {});
  for (std::size_t v = 0; v < n; ++v) l.colours[std::size_t(colour[v])].push_back(std::uint32_t(v));
}

/// Coarsens by merging vertex pairs along edges (Instant Meshes' scheme, about
/// halving per level): edges are taken by decreasing normal agreement scaled by
/// area balance, each vertex merged at most once; merged metrics are
/// transported to the merged normal and averaged, g_v = (g_iv + g_jv) / 2.
inline Hierarchy_level coarsen(const Hierarchy_level& f) {
  struct Candidate { double score; std::uint32_t i, j; };
  std::vector<Candidate> c;
  for (std::uint32_t i = 0; i < f.size(); ++i)
    for (std::size_t k = f.offsets[i]; k < f.offsets[i + 1]; ++k) {
      const std::uint32_t j = f.neighbours[k];
      if (j <= i) continue;
      const double ratio = std::max(f.area[i] / f.area[j], f.area[j] / f.area[i]);
      c.push_back({f.normal[i].dot(f.normal[j]) / ratio, i, j});
    }
  std::stable_sort(c.begin(), c.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  // The merges first, so that the level's arrays are allocated once at their
  // size (grown by doubling, the levels held a third more than they used).
  std::vector<std::int64_t> to_coarse(f.size(), -1);
  Hierarchy_level l;
  auto merge = [&](std::int64_t i, std::int64_t j) {
    to_coarse[std::size_t(i)] = std::int64_t(l.fine.size());
    if (j >= 0) to_coarse[std::size_t(j)] = std::int64_t(l.fine.size());
    l.fine.push_back({i, j});
  };
  for (const Candidate& e : c)
    if (to_coarse[e.i] < 0 && to_coarse[e.j] < 0) merge(e.i, e.j);
  for (std::uint32_t i = 0; i < f.size(); ++i)
    if (to_coarse[i] < 0) merge(i, -1);
  l.fine.shrink_to_fit();
  const std::size_t coarse_size = l.fine.size();
  l.position.reserve(coarse_size);
  l.normal.reserve(coarse_size);
  l.area.reserve(coarse_size);
  l.metric.reserve(coarse_size);
  l.guidance.reserve(coarse_size);
  l.boundary.reserve(coarse_size);
  for (const auto& [i, j] : l.fine) {
    if (j < 0) {
      l.position.push_back(f.position[i]);
      l.normal.push_back(f.normal[i]);
      l.area.push_back(f.area[i]);
      l.metric.push_back(f.metric[i]);
      l.guidance.push_back(f.guidance[i]);
      l.boundary.push_back(f.boundary[i]);
      continue;
    }
    const double ai = f.area[i], aj = f.area[j], a = ai + aj;
    // A merged vertex with one boundary child sits on the boundary, where the
    // position field's boundary constraint applies at every level.
    if (f.boundary[i] != f.boundary[j]) l.position.push_back(f.boundary[i] ? f.position[i] : f.position[j]);
    else l.position.push_back((ai * f.position[i] + aj * f.position[j]) / a);
    Eigen::Vector3d n = ai * f.normal[i] + aj * f.normal[j];
    n = n.squaredNorm() > 0. ? Eigen::Vector3d(n.normalized()) : f.normal[i];
    l.normal.push_back(n);
    l.area.push_back(a);
    l.metric.emplace_back(Eigen::Matrix3d(0.5 * (transport_metric(f.metric[i].matrix(), f.normal[i], n) +
                                                 transport_metric(f.metric[j].matrix(), f.normal[j], n))));
    l.guidance.push_back(merge_guidance({&f.guidance[i], &f.guidance[j]}, {ai / a, aj / a}, n));
    l.boundary.push_back(f.boundary[i] || f.boundary[j]);
  }
  // Coarse adjacency: images of fine edges, deduplicated, sorted.
  std::vector<std::vector<std::uint32_t>> adj(l.size());
  for (std::uint32_t i = 0; i < f.size(); ++i)
    for (std::size_t k = f.offsets[i]; k < f.offsets[i + 1]; ++k) {
      const auto a = std::uint32_t(to_coarse[i]), b = std::uint32_t(to_coarse[f.neighbours[k]]);
      if (a != b) adj[a].push_back(b);
    }
  set_adjacency(l, adj);
  colour_level(l);
  return l;
}

/// `iterations` Gauss-Seidel sweeps of update(v) over the level, one colour
/// at a time, each colour in parallel.
template <typename Update>
void gauss_seidel(const Hierarchy_level& l, int iterations, int threads, const Update& update) {
  for (int it = 0; it < iterations; ++it)
    for (const auto& colour : l.colours)
      parallel_for_each_index(colour.size(), threads, [&](std::size_t k) { update(colour[k]); }, 512);
}

/// Vertices per lattice cell above which a level gets a quarter of the sweeps.
constexpr double overresolved_vertices_per_cell = 16.;

/// Gauss-Seidel sweeps per level: `iterations` on every level, except on
/// levels with more than 16 vertices per lattice cell (`lattice_cells`; 0: not
/// known), which get a quarter of them. Such a level resolves the lattice four
/// times over along each direction; the next coarser one, which the solve
/// starts from, already resolves it, and a sweep moves information by one
/// edge, a quarter of a cell side or less there, so 5 of 20 sweeps still
/// cross a cell.
/// At 844k triangles and 10 000 quads the two finest levels (42 and 22
/// vertices per cell) took 60 % of the smoothing. The shared sets at 4000
/// quads have at most 6 vertices per cell: they are not touched.
inline std::vector<int> sweeps_per_level(const std::vector<Hierarchy_level>& levels, int iterations, double lattice_cells) {
  std::vector<int> sweeps(levels.size(), iterations);
  if (lattice_cells > 0.)
    for (std::size_t k = 0; k < levels.size(); ++k)
      if (double(levels[k].size()) > overresolved_vertices_per_cell * lattice_cells) sweeps[k] = std::max(1, iterations / 4);
  return sweeps;
}

/// Coarse-to-fine solve: make_solver(k) builds the solver of level k, which
/// starts with init() on the coarsest level and prolong(coarser level, its
/// state) elsewhere, is shown to before(k, solver), smoothed, then handed to
/// finish(k, solver); its `state` vector seeds the next finer level.
template <typename MakeSolver, typename Finish, typename Before>
void coarse_to_fine(const std::vector<Hierarchy_level>& levels, const std::vector<int>& sweeps, int threads,
                    const MakeSolver& make_solver, const Finish& finish, const Before& before) {
  std::vector<Eigen::Vector3d> previous;
  for (std::size_t k = levels.size(); k-- > 0;) {
    auto solver = make_solver(k);
    if (k + 1 == levels.size()) solver.init();
    else solver.prolong(levels[k + 1], previous);
    before(k, solver);
    solver.smooth(sweeps[k], threads);
    finish(k, solver);
    previous = std::move(solver.state);
  }
}

/// The levels, finest first, down to a few vertices per component.
inline std::vector<Hierarchy_level> build_hierarchy(Hierarchy_level finest, std::size_t coarsest_size = 16) {
  colour_level(finest);
  std::vector<Hierarchy_level> levels;
  levels.push_back(std::move(finest));
  while (levels.back().size() > coarsest_size) {
    Hierarchy_level next = coarsen(levels.back());
    if (next.size() * 10 > levels.back().size() * 9) break;  // no real progress: isolated vertices
    levels.push_back(std::move(next));
  }
  return levels;
}

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
