// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_ROSY_FIELD_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_ROSY_FIELD_H

#include <CGAL/Deformation_aware_quad_meshing/internal/multiresolution_hierarchy.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/parallel.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/triangle_domain.h>
#include <CGAL/Deformation_aware_quad_meshing/jacobian_field.h>
#include <CGAL/Deformation_aware_quad_meshing/parameters.h>

#include <complex>
#include <random>

namespace CGAL {
namespace Deformation_aware_quad_meshing {


/// \ingroup PkgDAQMRef
/// A singularity of the cross field: a face of the reference mesh and its
/// index in quarter turns (+1 = +1/4, -1 = -1/4, 2 = 1/2).
struct Cross_field_singularity {
  std::size_t face;   ///< the face of the reference mesh
  int quarter_index;  ///< its index in quarter turns
};

/// What `compute_cross_field()` did.
struct Cross_field_report {
  std::size_t levels = 0;                     ///< levels of the multiresolution hierarchy
  std::vector<std::size_t> level_sizes;       ///< vertices per level, finest first
  std::vector<double> energy_before;          ///< smoothness energy per level before its sweeps, finest first
  std::vector<double> energy_after;           ///< and after them
  std::vector<Cross_field_singularity> singularities;  ///< every singular face of the finest level
  int index_sum_quarters = 0;  ///< sum of quarter indices (4 x Euler characteristic on closed meshes)
};

namespace internal {

/// Unit directions, away from a vertex, of (at most two) boundary or crease
/// edges at it; zero if none.
using Boundary_tangents = std::array<Eigen::Vector3d, 2>;

/// Whether two feature edges leaving a vertex in directions `away0`, `away1`
/// make a corner: they turn by more than about 45 degrees (a straight line has
/// away0 . away1 = -1; a cusp, nearly +1, is a corner too). The one rule of the
/// fields (corners pinned) and of the extraction (corners kept as vertices).
inline bool is_line_corner(const Eigen::Vector3d& away0, const Eigen::Vector3d& away1) {
  return away0.squaredNorm() > 0. && away1.squaredNorm() > 0. &&
         away0.dot(away1) > -0.7 * std::sqrt(away0.squaredNorm() * away1.squaredNorm());
}

/// Per-vertex geometry of the metric-aware 4-RoSy field of section 6.1: the
/// vertex frame F, S = sqrt(g) and its inverse. A cross is stored by one
/// g-unit world vector o; its members are R_g(o, n, k) = F S^-1 rot(k pi/2) S F^T o.
struct Rosy_vertex {
  Tangent_frame frame;
  Eigen::Matrix2d sqrt_g, inv_sqrt_g;
};

inline Rosy_vertex rosy_vertex(const Eigen::Vector3d& n, const Eigen::Matrix3d& g_world) {
  Rosy_vertex r;
  r.frame = vertex_tangent_frame(n);
  Tangent_tensor g = r.frame.local(g_world);
  if (!(g.determinant() > 0.) || !g.is_finite()) g = Tangent_tensor::identity();
  r.sqrt_g = g.sqrt().matrix();
  r.inv_sqrt_g = r.sqrt_g.inverse();
  return r;
}

/// Whitened unit complex number of a world tangent vector in vertex i's space.
inline std::complex<double> whitened(const Rosy_vertex& v, const Eigen::Vector3d& w) {
  const Eigen::Vector2d u = v.sqrt_g * v.frame.local(w);
  const double len = u.norm();
  return len > 0. ? std::complex<double>(u.x() / len, u.y() / len) : std::complex<double>(1., 0.);
}
inline Eigen::Vector3d from_whitened(const Rosy_vertex& v, double theta) {
  return v.frame.world(Eigen::Vector2d(v.inv_sqrt_g * Eigen::Vector2d(std::cos(theta), std::sin(theta))));
}
/// The g-quarter-turn of o: R_g(o, n, 1).
inline Eigen::Vector3d quarter_turn(const Rosy_vertex& v, const Eigen::Vector3d& o) {
  const Eigen::Vector2d u = v.sqrt_g * v.frame.local(o);
  return v.frame.world(Eigen::Vector2d(v.inv_sqrt_g * Eigen::Vector2d(-u.y(), u.x())));
}
inline std::complex<double> pow4(std::complex<double> z) { z *= z; return z * z; }

class Rosy_solver {
public:
  Rosy_solver(const Hierarchy_level& l, const std::vector<Boundary_tangents>* boundary_tangent, double guidance_weight,
              std::uint64_t seed)
      : m_l(l), m_boundary(boundary_tangent), m_guidance_weight(guidance_weight), m_seed(seed) {
    m_v.resize(l.size());
    parallel_for_each_index(l.size(), 0, [&](std::size_t i) { m_v[i] = rosy_vertex(l.normal[i], l.metric[i].matrix()); });
  }
  /// One g-unit world vector per vertex: the cross representative.
  std::vector<Eigen::Vector3d> state;

  /// Neighbour j's cross as a 4-RoSy representation vector in i's whitened space.
  std::complex<double> neighbour_term(std::size_t i, std::size_t j) const {
    const Eigen::Matrix3d R = rotation_between_normals(m_l.normal[j], m_l.normal[i]);
    const Eigen::Vector3d a = R * state[j], b = R * quarter_turn(m_v[j], state[j]);
    return 0.5 * (pow4(whitened(m_v[i], a)) + pow4(whitened(m_v[i], b)));
  }

  void update(std::size_t i) {
    std::complex<double> z(0., 0.);
    for (std::size_t k = m_l.offsets[i]; k < m_l.offsets[i + 1]; ++k) z += neighbour_term(i, m_l.neighbours[k]);
    const Guidance_direction& d = m_l.guidance[i];
    if (d.weight > 0.) z += m_guidance_weight * d.weight * pow4(whitened(m_v[i], d.direction));
    if (m_boundary && m_l.boundary[i]) {
      // Each boundary edge direction is a strong alignment term (not a hard
      // constraint): at a corner both edges are honoured in the 4-RoSy sense.
      const double w = 100. * double(m_l.offsets[i + 1] - m_l.offsets[i] + 1);
      for (const Eigen::Vector3d& t : (*m_boundary)[i])
        if (t.squaredNorm() > 0.) z += w * pow4(whitened(m_v[i], t));
    }
    if (std::abs(z) > 0.) state[i] = from_whitened(m_v[i], std::arg(z) / 4.);
  }

  void smooth(int iterations, int threads) {
    gauss_seidel(m_l, iterations, threads, [&](std::size_t v) { update(v); });
  }

  /// Sum over edges of 1 - Re(z_i conj(neighbour term)), in [0, 2] per edge.
  /// Per vertex in parallel, summed in index order: the same number from any
  /// thread count (sequential, the two energies per level were a sixth of the
  /// cross field's time at 844k triangles).
  double energy(int threads) const {
    std::vector<double> e(m_l.size(), 0.);
    parallel_for_each_index(m_l.size(), threads, [&](std::size_t i) {
      const std::complex<double> zi = pow4(whitened(m_v[i], state[i]));
      for (std::size_t k = m_l.offsets[i]; k < m_l.offsets[i + 1]; ++k)
        if (m_l.neighbours[k] > i) e[i] += 1. - std::real(zi * std::conj(neighbour_term(i, m_l.neighbours[k])));
    });
    return std::accumulate(e.begin(), e.end(), 0.);
  }

  /// The coarsest level's start: with seed 0 every cross is one world
  /// direction projected into its plane (the longest axis of the mesh's
  /// bounding box; where it is normal to the plane, the next one), a smooth
  /// start that random angles are not (on the open `cylinder` set random
  /// starts were left with 2 to 14 singularities, depending on the seed);
  /// other seeds start at random angles.
  void init() {
    state.resize(m_l.size());
    if (m_seed == 0) {
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
      for (const Eigen::Vector3d& p : m_l.position) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
      int axis[3] = {0, 1, 2};
      const Eigen::Vector3d extent = hi - lo;
      std::sort(axis, axis + 3, [&](int a, int b) { return extent[a] > extent[b] || (extent[a] == extent[b] && a < b); });
      for (std::size_t i = 0; i < m_l.size(); ++i) {
        const Eigen::Vector3d& n = m_l.normal[i];
        Eigen::Vector3d d = Eigen::Vector3d::Unit(axis[0]);
        if ((d - d.dot(n) * n).squaredNorm() < 0.1) d = Eigen::Vector3d::Unit(axis[1]);
        state[i] = from_whitened(m_v[i], std::arg(whitened(m_v[i], d - d.dot(n) * n)));
      }
      return;
    }
    std::mt19937_64 rng(m_seed);
    std::uniform_real_distribution<double> angle(0., 6.283185307179586);
    for (std::size_t i = 0; i < m_l.size(); ++i) state[i] = from_whitened(m_v[i], angle(rng));
  }
  /// From the coarser level's solution: project the parent's vector into this plane, g-normalise.
  void prolong(const Hierarchy_level& coarse, const std::vector<Eigen::Vector3d>& coarse_o) {
    state.assign(m_l.size(), Eigen::Vector3d::Zero());
    parallel_for_each_index(coarse.size(), 0, [&](std::size_t c) {  // each fine vertex has one parent
      for (std::int64_t f : coarse.fine[c]) {
        if (f < 0) continue;
        const Eigen::Matrix3d R = rotation_between_normals(coarse.normal[c], m_l.normal[f]);
        const std::complex<double> u = whitened(m_v[f], R * coarse_o[c]);
        state[f] = from_whitened(m_v[f], std::arg(u));
      }
    });
  }

  /// Period jump k from j to i by the summed angle over vector pairs (section 6.1):
  /// member l of i matches member l + k of j transported to i.
  int period_jump(std::size_t i, std::size_t j) const {
    const Eigen::Matrix3d R = rotation_between_normals(m_l.normal[j], m_l.normal[i]);
    const Eigen::Vector3d oj = R * state[j], pj = R * quarter_turn(m_v[j], state[j]);
    const std::complex<double> V[4] = {whitened(m_v[i], oj), whitened(m_v[i], pj), -whitened(m_v[i], oj),
                                       -whitened(m_v[i], pj)};
    const std::complex<double> u = whitened(m_v[i], state[i]), U[2] = {u, u * std::complex<double>(0., 1.)};
    int best = 0;
    double best_sum = 1e300;
    for (int k = 0; k < 4; ++k) {
      double sum = 0.;
      for (int l = 0; l < 2; ++l) sum += std::abs(std::arg(U[l] * std::conj(V[(l + k) % 4])));
      if (sum < best_sum) { best_sum = sum; best = k; }
    }
    return best;
  }

private:
  const Hierarchy_level& m_l;
  std::vector<Rosy_vertex> m_v;
  const std::vector<Boundary_tangents>* m_boundary;
  double m_guidance_weight;
  std::uint64_t m_seed;
};

/// Finest level from the reference mesh and the face metric and guidance maps:
/// vertex metrics are transported face metrics averaged with area weights,
/// vertex guidance the 4-RoSy mean of the incident faces'.
template <typename Domain, typename FaceMetricMap, typename FaceGuidanceMap>
Hierarchy_level finest_level(const Domain& d, FaceMetricMap face_metric, FaceGuidanceMap face_guidance,
                             std::vector<Boundary_tangents>& boundary_tangent) {
  Hierarchy_level l;
  const std::size_t nv = d.number_of_vertices();
  l.position = d.reference_points;
  l.normal = d.vertex_normals;
  l.area.assign(nv, 0.);
  l.metric.assign(nv, Symmetric_matrix3());
  l.guidance.assign(nv, Guidance_direction());
  l.boundary.assign(nv, 0);
  boundary_tangent.assign(nv, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
  std::vector<std::complex<double>> rosy(nv, {0., 0.});
  // Vertex frames are made where used, not stored (30 MB at 844k triangles,
  // at the pipeline's peak).
  for (std::size_t f = 0; f < d.number_of_faces(); ++f) {
    if (d.degenerate[f]) continue;
    const Eigen::Matrix3d g = get(face_metric, d.faces[f]);
    const Guidance_direction gd = get(face_guidance, d.faces[f]);
    for (int k = 0; k < 3; ++k) {
      const std::size_t v = d.triangles[f][k];
      const double a = d.areas[f] / 3.;
      l.area[v] += a;
      l.metric[v] += a * transport_metric(g, d.unit_normals[f], l.normal[v]);
      const Eigen::Vector3d dir = rotation_between_normals(d.unit_normals[f], l.normal[v]) * gd.direction;
      const Eigen::Vector2d u = vertex_tangent_frame(l.normal[v]).local(dir);
      if (u.norm() > 0. && gd.weight > 0.) rosy[v] += a * gd.weight * pow4(std::complex<double>(u.x(), u.y()) / u.norm());
    }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    if (l.area[v] > 0.) {
      l.metric[v] /= l.area[v];
      const double theta = std::arg(rosy[v]) / 4.;
      l.guidance[v] = {vertex_tangent_frame(l.normal[v]).world(Eigen::Vector2d(std::cos(theta), std::sin(theta))),
                       std::abs(rosy[v]) / l.area[v]};
    } else {
      l.metric[v] = Symmetric_matrix3(Eigen::Matrix3d(Eigen::Matrix3d::Identity() - l.normal[v] * l.normal[v].transpose()));
      l.area[v] = 1e-30;
    }
  }
  // Adjacency from the triangles around each vertex, sorted, straight into
  // the CSR arrays (lists per vertex were 30 MB at 844k triangles).
  std::vector<std::uint32_t> ring;
  auto ring_of = [&](std::size_t v) {
    ring.clear();
    for (std::size_t i = d.vertex_face_offsets[v]; i < d.vertex_face_offsets[v + 1]; ++i)
      for (std::uint32_t u : d.triangles[d.vertex_faces[i]])
        if (u != v) ring.push_back(u);
    std::sort(ring.begin(), ring.end());
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
  };
  l.offsets.assign(nv + 1, 0);
  for (std::size_t v = 0; v < nv; ++v) {
    ring_of(v);
    l.offsets[v + 1] = l.offsets[v] + ring.size();
  }
  l.neighbours.resize(l.offsets[nv]);
  for (std::size_t v = 0; v < nv; ++v) {
    ring_of(v);
    std::copy(ring.begin(), ring.end(), l.neighbours.begin() + std::ptrdiff_t(l.offsets[v]));
  }
  // Boundary edges and creases give the tangents the fields align to.
  for (std::size_t f = 0; f < d.number_of_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = d.triangles[f][k], b = d.triangles[f][(k + 1) % 3];
      if (d.is_feature_edge(f, k)) {
        l.boundary[a] = l.boundary[b] = 1;
        Eigen::Vector3d t = d.reference_points[b] - d.reference_points[a];
        if (t.squaredNorm() > 0.) t.normalize();
        for (std::uint32_t v : {a, b}) {
          const Eigen::Vector3d away = v == a ? t : Eigen::Vector3d(-t);
          Boundary_tangents& slots = boundary_tangent[v];
          if (slots[0].squaredNorm() == 0.) slots[0] = away;
          else if (slots[1].squaredNorm() == 0. || !is_line_corner(slots[0], slots[1])) slots[1] = away;
          // (Where three or more lines meet, two that make a corner are kept.)
        }
      }
    }
  for (std::size_t v = 0; v < nv; ++v) {
    for (Eigen::Vector3d& t : boundary_tangent[v]) {
      t -= t.dot(l.normal[v]) * l.normal[v];
      if (t.squaredNorm() > 0.) t.normalize();
    }
  }
  return l;
}

} // namespace internal

namespace internal {

/// The reference mesh prepared once for both fields: flat arrays, the
/// multiresolution hierarchy and the boundary tangents of every level.
template <typename TriangleMesh>
struct Field_problem {
  Triangle_domain<TriangleMesh> domain;
  std::vector<Hierarchy_level> levels;
  std::vector<std::vector<Boundary_tangents>> tangents;  // per level

  /// `crease_cosine`: see `Triangle_domain::crease_cosine`.
  template <typename VertexPointMap, typename FaceMetricMap, typename FaceGuidanceMap>
  Field_problem(const TriangleMesh& mesh, VertexPointMap vpm, FaceMetricMap face_metric_map,
                FaceGuidanceMap face_guidance_map, double crease_cosine = -2.)
      : Field_problem(Triangle_domain<TriangleMesh>(mesh, vpm), face_metric_map, face_guidance_map, crease_cosine) {}

  /// On a domain already built (metric and guidance keyed by its face descriptors).
  template <typename FaceMetricMap, typename FaceGuidanceMap>
  Field_problem(Triangle_domain<TriangleMesh>&& d, FaceMetricMap face_metric_map, FaceGuidanceMap face_guidance_map,
                double crease_cosine = -2.)
      : domain(std::move(d)) {
    domain.crease_cosine = crease_cosine;
    std::vector<Boundary_tangents> finest_tangents;
    Hierarchy_level finest = finest_level(domain, face_metric_map, face_guidance_map, finest_tangents);
    build_levels(std::move(finest), std::move(finest_tangents));
  }

  /// On a domain and its finest level already built (`finest_level()`, with
  /// the domain's `crease_cosine` set), so that the caller can free the face
  /// maps before the coarser levels are built.
  Field_problem(Triangle_domain<TriangleMesh>&& d, Hierarchy_level finest, std::vector<Boundary_tangents> finest_tangents)
      : domain(std::move(d)) {
    build_levels(std::move(finest), std::move(finest_tangents));
  }

private:
  void build_levels(Hierarchy_level finest, std::vector<Boundary_tangents> finest_tangents) {
    levels = build_hierarchy(std::move(finest));
    // Boundary tangents of coarse levels: those of a fine vertex on the boundary.
    tangents.resize(levels.size());
    tangents[0] = std::move(finest_tangents);
    for (std::size_t k = 1; k < levels.size(); ++k) {
      tangents[k].assign(levels[k].size(), {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
      for (std::size_t c = 0; c < levels[k].size(); ++c)
        for (std::int64_t f : levels[k].fine[c])
          if (f >= 0 && tangents[k - 1][f][0].squaredNorm() > 0. && tangents[k][c][0].squaredNorm() == 0.) {
            const Eigen::Vector3d& n = levels[k].normal[c];
            for (int s = 0; s < 2; ++s) {
              const Eigen::Vector3d t = tangents[k - 1][f][s] - tangents[k - 1][f][s].dot(n) * n;
              if (t.squaredNorm() > 0.) tangents[k][c][s] = t.normalized();
            }
          }
    }
    // The solvers read tangents at boundary vertices only: on a closed mesh
    // they were 40 MB of zeros at 844k triangles.
    for (std::size_t k = 0; k < levels.size(); ++k)
      if (std::none_of(levels[k].boundary.begin(), levels[k].boundary.end(), [](char b) { return b != 0; }))
        std::vector<Boundary_tangents>().swap(tangents[k]);
  }
};

/// Options of the cross-field solve, read from named parameters.
struct Cross_field_options {
  int threads = 0, iterations = 20;
  /// The lattice cell count the field is for (0: not known); see `sweeps_per_level()`.
  double lattice_cells = 0.;
  double guidance_weight = 1.;
  bool align_boundary = true;
  unsigned seed = 0;

  template <typename NamedParameters>
  explicit Cross_field_options(const NamedParameters& np) {
    using CGAL::parameters::choose_parameter;
    using CGAL::parameters::get_parameter;
    threads = choose(np, internal_np::number_of_threads_t{}, 0);
    iterations = choose_parameter(get_parameter(np, CGAL::internal_np::number_of_iterations), 20);
    guidance_weight = choose(np, internal_np::guidance_weight_t{}, 1.);
    align_boundary = choose(np, internal_np::boundary_alignment_t{}, true);
    seed = choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 0u);
  }
};

/// The cross field of the finest level (one g-unit world vector per vertex).
template <typename TriangleMesh>
Cross_field_report solve_cross_field(const Field_problem<TriangleMesh>& p, const Cross_field_options& o,
                                     std::vector<Eigen::Vector3d>& cross) {
  Cross_field_report report;
  report.levels = p.levels.size();
  for (const auto& l : p.levels) report.level_sizes.push_back(l.size());
  report.energy_before.assign(p.levels.size(), 0.);
  report.energy_after.assign(p.levels.size(), 0.);
  with_threads(o.threads, [&] {
    coarse_to_fine(
        p.levels, sweeps_per_level(p.levels, o.iterations, o.lattice_cells), o.threads,
        [&](std::size_t k) {
          return Rosy_solver(p.levels[k], o.align_boundary ? &p.tangents[k] : nullptr, o.guidance_weight, o.seed);
        },
        [&](std::size_t k, Rosy_solver& solver) {
          report.energy_after[k] = solver.energy(o.threads);
          if (k != 0) return;
          // Per face in parallel (sequential, this was half a second at 844k
          // triangles), collected in face order.
          std::vector<std::int8_t> index(p.domain.number_of_faces(), 0);
          parallel_for_each_index(index.size(), o.threads, [&](std::size_t f) {
            const auto& t = p.domain.triangles[f];
            index[f] = std::int8_t((solver.period_jump(t[0], t[1]) + solver.period_jump(t[1], t[2]) + solver.period_jump(t[2], t[0])) % 4);
          });
          for (std::size_t f = 0; f < index.size(); ++f) {
            const int s = index[f];
            if (s == 0) continue;
            const int q = s == 1 ? 1 : s == 3 ? -1 : 2;
            report.singularities.push_back({f, q});
            report.index_sum_quarters += q;
          }
          cross = solver.state;
        },
        [&](std::size_t k, Rosy_solver& solver) { report.energy_before[k] = solver.energy(o.threads); });
  });
  return report;
}

} // namespace internal

/// \ingroup PkgDAQMRef
/// The metric-aware 4-RoSy cross field of section 6.1 on the vertices of the
/// reference mesh: crosses orthonormal under the metric g (`face_metric_map`,
/// world tangent tensors, e.g. from `compute_deformation_metric()`), smooth in
/// the intrinsic sense (transport by rotation of tangent planes), softly aligned
/// to the guidance (`face_guidance_map`) and to boundary tangents. Solved coarse
/// to fine on a multiresolution hierarchy with colour-parallel Gauss-Seidel.
/// Writes one g-unit world vector per vertex to `vertex_cross_map`; the other
/// members are its g-quarter-turns.
///
/// \tparam TriangleMesh a model of `FaceListGraph` whose faces are triangles
/// \tparam FaceMetricMap a readable property map, face -> `Eigen::Matrix3d` (a world tangent tensor)
/// \tparam FaceGuidanceMap a readable property map, face -> `Guidance_direction`
/// \tparam VertexCrossMap a writable property map, vertex -> `Eigen::Vector3d`
/// \tparam NamedParameters a sequence of named parameters
///
/// \param mesh the reference mesh (pose 0)
/// \param face_metric_map the metric g of every face, as `compute_deformation_metric()` writes it
/// \param face_guidance_map the guidance of every face, as `compute_deformation_metric()` writes it
/// \param vertex_cross_map receives one g-unit member of the cross of every vertex
/// \param np optional named parameters among those below
///
/// \return the hierarchy's sizes, the smoothness energies and the singularities
///
/// \pre `face_metric_map` is positive definite on the tangent plane of every non-degenerate face
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{vertex_point_map} pose 0's points; default the mesh's points \cgalParamNEnd
///   \cgalParamNBegin{number_of_iterations} smoothing sweeps per hierarchy level, default 20 \cgalParamNEnd
///   \cgalParamNBegin{guidance_weight} weight of the guidance against smoothness, default 1 \cgalParamNEnd
///   \cgalParamNBegin{boundary_alignment} align to boundary edges, default `true` \cgalParamNEnd
///   \cgalParamNBegin{crease_angle} dihedral angle in degrees above which an edge is a crease the field follows, default 0 (none) \cgalParamNEnd
///   \cgalParamNBegin{random_seed} seed of the initial field, default 0 \cgalParamNEnd
///   \cgalParamNBegin{number_of_threads} worker threads, 0 = all cores (the result does not depend on it) \cgalParamNEnd
/// \cgalNamedParamsEnd
template <typename TriangleMesh, typename FaceMetricMap, typename FaceGuidanceMap, typename VertexCrossMap,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
Cross_field_report compute_cross_field(const TriangleMesh& mesh, FaceMetricMap face_metric_map,
                                       FaceGuidanceMap face_guidance_map, VertexCrossMap vertex_cross_map,
                                       const NamedParameters& np = CGAL::parameters::default_values()) {
  const internal::Field_problem<TriangleMesh> problem(mesh, internal::reference_point_map(mesh, np), face_metric_map,
                                                      face_guidance_map, internal::crease_cosine(np));
  std::vector<Eigen::Vector3d> cross;
  const Cross_field_report report = internal::solve_cross_field(problem, internal::Cross_field_options(np), cross);
  for (std::size_t v = 0; v < problem.domain.number_of_vertices(); ++v) put(vertex_cross_map, problem.domain.vertices[v], cross[v]);
  return report;
}

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
