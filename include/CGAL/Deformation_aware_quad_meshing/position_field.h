// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_POSITION_FIELD_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_POSITION_FIELD_H

#include <CGAL/Deformation_aware_quad_meshing/internal/integer_lattice.h>

#include <numeric>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// What `compute_position_field()` did.
struct Position_field_report {
  double lattice_scale = 0.;  ///< h: lattice edge length in the metric
  std::size_t levels = 0;     ///< levels of the multiresolution hierarchy
  /// Faces of the reference mesh around which the integer lattice offsets do
  /// not sum to zero (Instant Meshes' position singularities).
  std::vector<std::size_t> singular_faces;
};

namespace internal {

/// Normals of two faces (or two vertices) more than 30 degrees apart have a
/// sharp edge between them.
constexpr double sharp_edge_cosine = 0.8660254037844386;

/// The point x nearest to p and q in the least-squares sense (|x-p|^2 + |x-q|^2)
/// on both tangent planes (n.x = n.p, m.x = m.q): x = (p+q)/2 + a n + b m with
/// the 2x2 system of the two plane equations for (a, b); the small term added
/// to its determinant keeps it finite for parallel planes. Planes that meet
/// farther than |p - q| from the midpoint (nearly opposite normals, across a
/// thin part such as a finger) do not meet at an edge between p and q: the
/// midpoint then.
inline Eigen::Vector3d tangent_planes_meeting_point(const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                                                    const Eigen::Vector3d& q, const Eigen::Vector3d& m) {
  const Eigen::Vector3d c = 0.5 * (p + q);
  const double dn = n.dot(p - c), dm = m.dot(q - c), k = n.dot(m);
  const double det = 1. - k * k + 1e-4;
  const Eigen::Vector3d x = c + ((dn - k * dm) / det) * n + ((dm - k * dn) / det) * m;
  return (x - c).squaredNorm() <= (p - q).squaredNorm() ? x : c;
}

class Position_solver {
public:
  /// `near_sharp`: per vertex, whether it is over a sharp edge of the
  /// reference (see `near_sharp_edges()`; none if null).
  Position_solver(const Hierarchy_level& l, const std::vector<Eigen::Vector3d>& cross, double h,
                  const std::vector<Boundary_tangents>* boundary_tangent, const std::vector<char>* near_sharp = nullptr)
      : m_l(l), m_boundary(boundary_tangent), m_near_sharp(near_sharp), m_frames(lattice_frames(l, cross, h)) {}
  /// One world lattice point per vertex.
  std::vector<Eigen::Vector3d> state;

  /// Neighbour j's lattice point seen from i. The lattices are compared near
  /// m (i's lattice point nearest to m, then j's nearest to that one, each in
  /// its own tangent plane), so that rounding never works across a long
  /// projection (on coarse levels of a curved surface neighbours are cells
  /// apart) and a tie at m cannot pick points a cell apart. m is the edge
  /// midpoint, or where i or j is over a sharp edge of the reference the
  /// point where the tangent planes meet (both would leave the edge of the
  /// sharp region out, and its lattice a free phase there): on the edge, so that the two sides agree on a
  /// lattice line there and the quad mesh keeps the edge (Instant Meshes'
  /// extrinsic comparison, here kept off smooth parts, where on coarse levels
  /// it would compare a torus's tube along its circumscribed polygon).
  Eigen::Vector3d compatible(std::size_t i, std::size_t j) const {
    const Eigen::Vector3d m = meet_at_sharp_edge(i, j)
                                  ? tangent_planes_meeting_point(m_l.position[i], m_l.normal[i], m_l.position[j], m_l.normal[j])
                                  : Eigen::Vector3d(0.5 * (m_l.position[i] + m_l.position[j]));
    const Eigen::Vector3d qi_m = state[i] + m_frames[i].translation(state[i], m_frames[i].project(m));
    const Eigen::Vector3d qj_m = state[j] + m_frames[j].translation(state[j], m_frames[j].project(qi_m));
    const Eigen::Vector3d r = qj_m - qi_m;
    return state[i] + r - m_frames[i].normal.dot(r) * m_frames[i].normal;
  }
  /// Whether i or j is over a sharp edge of the reference and the line where
  /// their tangent planes meet runs along one of i's lattice directions
  /// (within 15 degrees). A lattice line can lie on such an edge; one that
  /// crosses it obliquely (a crease of a character the cross field does not
  /// follow) would only be sheared.
  bool meet_at_sharp_edge(std::size_t i, std::size_t j) const {
    if (!m_near_sharp || !((*m_near_sharp)[i] || (*m_near_sharp)[j])) return false;
    const Eigen::Vector3d line = m_l.normal[i].cross(m_l.normal[j]);
    const double length = line.norm();
    if (!(length > std::sqrt(1. - sharp_edge_cosine * sharp_edge_cosine))) return false;  // no sharp edge between them
    const Eigen::Matrix<double, 3, 2>& b = m_frames[i].basis;
    const double along = std::max(std::abs(line.dot(b.col(0))) / b.col(0).norm(), std::abs(line.dot(b.col(1))) / b.col(1).norm());
    return along >= 0.9659258262890683 * length;
  }
  void update(std::size_t i) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double w = 0.;
    for (std::size_t k = m_l.offsets[i]; k < m_l.offsets[i + 1]; ++k) {
      sum += compatible(i, m_l.neighbours[k]);
      w += 1.;
    }
    if (w == 0.) return;
    Eigen::Vector3d avg = m_frames[i].project(sum / w);
    if (m_boundary && m_l.boundary[i]) {
      // A lattice line runs along the boundary (Instant Meshes' boundary
      // constraint): the point slides on the boundary line, corners are pinned.
      const Boundary_tangents& t = (*m_boundary)[i];
      const Eigen::Vector3d& p = m_l.position[i];
      if (is_corner(t)) avg = p;
      else if (t[0].squaredNorm() > 0.) avg = p + t[0].dot(avg - p) * t[0];
    }
    // Stay at the lattice point nearest to the vertex: offsets are what matters.
    state[i] = avg + m_frames[i].translation(avg, m_l.position[i]);
  }
  void smooth(int iterations, int threads) {
    gauss_seidel(m_l, iterations, threads, [&](std::size_t v) { update(v); });
  }
  /// One consistent lattice on the coarsest level: breadth first from the
  /// lowest vertex of each component, each vertex taking its parent's lattice
  /// point moved nearest to itself. Independent starting phases would leave
  /// dislocations (position singularities) that smoothing cannot remove.
  void init() {
    state = m_l.position;
    std::vector<char> seen(m_l.size(), 0);
    std::vector<std::size_t> queue;
    // Start on a boundary corner, else on the boundary, so that the boundary
    // constraint agrees with the initial phase.
    std::vector<std::size_t> roots(m_l.size());
    std::iota(roots.begin(), roots.end(), std::size_t(0));
    auto rank = [&](std::size_t v) {
      if (!m_boundary || !m_l.boundary[v]) return 2;
      return is_corner((*m_boundary)[v]) ? 0 : 1;
    };
    std::stable_sort(roots.begin(), roots.end(), [&](std::size_t a, std::size_t b) { return rank(a) < rank(b); });
    for (std::size_t root : roots) {
      if (seen[root]) continue;
      seen[root] = 1;
      queue.assign(1, root);
      for (std::size_t head = 0; head < queue.size(); ++head) {
        const std::size_t i = queue[head];
        for (std::size_t k = m_l.offsets[i]; k < m_l.offsets[i + 1]; ++k) {
          const std::size_t j = m_l.neighbours[k];
          if (seen[j]) continue;
          seen[j] = 1;
          const Eigen::Vector3d p = m_frames[j].project(state[i]);
          state[j] = p + m_frames[j].translation(p, m_l.position[j]);
          queue.push_back(j);
        }
      }
    }
  }
  void prolong(const Hierarchy_level& coarse, const std::vector<Eigen::Vector3d>& coarse_q) {
    state.assign(m_l.size(), Eigen::Vector3d::Zero());
    parallel_for_each_index(coarse.size(), 0, [&](std::size_t c) {  // each fine vertex has one parent
      for (std::int64_t f : coarse.fine[c])
        if (f >= 0) {
          const Eigen::Vector3d p = m_frames[f].project(coarse_q[c]);
          state[f] = p + m_frames[f].translation(p, m_l.position[f]);
        }
    });
  }
  const Lattice_frame& frame(std::size_t i) const { return m_frames[i]; }

private:
  const Hierarchy_level& m_l;
  const std::vector<Boundary_tangents>* m_boundary;
  const std::vector<char>* m_near_sharp;
  std::vector<Lattice_frame> m_frames;
};

/// Per level, the vertices over a sharp edge of the reference: on the finest
/// level those of the two faces of an edge whose normals are more than
/// 30 degrees apart, on a coarse level those merging one.
template <typename Domain>
std::vector<std::vector<char>> near_sharp_edges(const Domain& d, const std::vector<Hierarchy_level>& levels) {
  std::vector<std::vector<char>> sharp(levels.size());
  if (levels.empty()) return sharp;
  sharp[0].assign(levels[0].size(), 0);
  for (std::size_t f = 0; f < d.number_of_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const std::int32_t g = d.face_neighbours[f][k];
      if (g < std::int64_t(f) || d.degenerate[f] || d.degenerate[std::size_t(g)] ||
          d.unit_normals[f].dot(d.unit_normals[std::size_t(g)]) >= sharp_edge_cosine)
        continue;
      for (std::uint32_t v : d.triangles[f]) sharp[0][v] = 1;
      for (std::uint32_t v : d.triangles[std::size_t(g)]) sharp[0][v] = 1;
    }
  for (std::size_t k = 1; k < levels.size(); ++k) {
    sharp[k].assign(levels[k].size(), 0);
    for (std::size_t c = 0; c < levels[k].size(); ++c)
      for (std::int64_t f : levels[k].fine[c])
        if (f >= 0 && sharp[k - 1][std::size_t(f)]) sharp[k][c] = 1;
  }
  return sharp;
}

/// The position field on the finest level for the fine cross field and lattice
/// scale h (coarse levels take a fine child's cross, projected and g-normalised).
/// `singular_faces` is left empty: see `with_position_singularities()`.
template <typename TriangleMesh>
Position_field_report solve_position_field(const Field_problem<TriangleMesh>& p, const std::vector<Eigen::Vector3d>& fine_cross,
                                           double h, const Cross_field_options& o,
                                           std::vector<Eigen::Vector3d>& position) {
  const auto& levels = p.levels;
  Position_field_report report;
  report.lattice_scale = h;
  report.levels = levels.size();
  std::vector<std::vector<Eigen::Vector3d>> cross(levels.size());
  cross[0] = fine_cross;
  const std::vector<std::vector<char>> near_sharp = near_sharp_edges(p.domain, levels);
  with_threads(o.threads, [&] {
    for (std::size_t k = 1; k < levels.size(); ++k) {
      cross[k].resize(levels[k].size());
      parallel_for_each_index(levels[k].size(), o.threads, [&](std::size_t c) {
        const Rosy_vertex rv = rosy_vertex(levels[k].normal[c], levels[k].metric[c].matrix());
        const std::int64_t f = levels[k].fine[c][0];
        const Eigen::Matrix3d R = rotation_between_normals(levels[k - 1].normal[f], levels[k].normal[c]);
        cross[k][c] = from_whitened(rv, std::arg(whitened(rv, R * cross[k - 1][f])));
      });
    }
    coarse_to_fine(
        levels, sweeps_per_level(levels, o.iterations, o.lattice_cells), o.threads,
        [&](std::size_t k) {
          return Position_solver(levels[k], cross[k], h, o.align_boundary ? &p.tangents[k] : nullptr, &near_sharp[k]);
        },
        [&](std::size_t k, Position_solver& solver) { if (k == 0) position = solver.state; },
        [](std::size_t, Position_solver&) {});
  });
  return report;
}

/// Fills `singular_faces` of a position-field report: faces around which the
/// rounded lattice offsets (in one combed frame) do not sum to zero.
template <typename TriangleMesh>
Position_field_report with_position_singularities(Position_field_report report, const Field_problem<TriangleMesh>& p,
                                                  const std::vector<Eigen::Vector3d>& cross,
                                                  const std::vector<Eigen::Vector3d>& position) {
  Integer_parametrization_report unused;
  report.singular_faces =
      position_singular_faces(p.domain, build_integer_lattice(p.domain, p.levels[0], cross, position, report.lattice_scale, unused));
  return report;
}

} // namespace internal

/// \ingroup PkgDAQMRef
/// The position field of section 6.1 (Instant Meshes' local parametrization
/// under g): per vertex a point of the oblique lattice spanned by h times the
/// g-cross of `vertex_cross_map`, h the lattice edge length in the metric,
/// chosen so that the lattice has about `number_of_faces` cells over the
/// g-area of the mesh (sqrt(det g) dA). Coarse to fine on the same hierarchy
/// as the cross field. Writes the world lattice point of every vertex to
/// `vertex_position_map`.
///
/// \tparam TriangleMesh a model of `FaceListGraph` whose faces are triangles
/// \tparam FaceMetricMap a readable property map, face -> `Eigen::Matrix3d` (a world tangent tensor)
/// \tparam FaceGuidanceMap a readable property map, face -> `Guidance_direction`
/// \tparam VertexCrossMap a readable property map, vertex -> `Eigen::Vector3d`
/// \tparam VertexPositionMap a writable property map, vertex -> `Eigen::Vector3d`
/// \tparam NamedParameters a sequence of named parameters
///
/// \param mesh the reference mesh (pose 0)
/// \param face_metric_map the metric g of every face, as `compute_deformation_metric()` writes it
/// \param face_guidance_map the guidance of every face, as `compute_deformation_metric()` writes it
/// \param vertex_cross_map the cross field, as `compute_cross_field()` writes it
/// \param vertex_position_map receives the lattice point of every vertex (world coordinates)
/// \param number_of_faces the lattice cells wanted over the mesh
/// \param np optional named parameters among those below (the same as `compute_cross_field()`'s)
///
/// \return the lattice scale h, the hierarchy's depth and the position-singular faces
///
/// \pre `number_of_faces > 0` (else `std::invalid_argument`)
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
          typename VertexPositionMap, typename NamedParameters = CGAL::parameters::Default_named_parameters>
Position_field_report compute_position_field(const TriangleMesh& mesh, FaceMetricMap face_metric_map,
                                             FaceGuidanceMap face_guidance_map, VertexCrossMap vertex_cross_map,
                                             VertexPositionMap vertex_position_map, double number_of_faces,
                                             const NamedParameters& np = CGAL::parameters::default_values()) {
  if (!(number_of_faces > 0.)) throw std::invalid_argument("compute_position_field: number_of_faces must be positive");
  internal::Cross_field_options o(np);
  o.lattice_cells = number_of_faces;
  const internal::Field_problem<TriangleMesh> problem(mesh, internal::reference_point_map(mesh, np), face_metric_map,
                                                      face_guidance_map, internal::crease_cosine(np));
  std::vector<Eigen::Vector3d> cross, position;
  for (std::size_t v = 0; v < problem.domain.number_of_vertices(); ++v)
    cross.push_back(get(vertex_cross_map, problem.domain.vertices[v]));
  const double h = std::sqrt(internal::g_area(problem.domain, face_metric_map) / number_of_faces);
  const Position_field_report report = internal::with_position_singularities(
      internal::solve_position_field(problem, cross, h, o, position), problem, cross, position);
  for (std::size_t v = 0; v < problem.domain.number_of_vertices(); ++v) put(vertex_position_map, problem.domain.vertices[v], position[v]);
  return report;
}

/// \ingroup PkgDAQMRef
/// Both fields at once on one hierarchy: `compute_cross_field()` then
/// `compute_position_field()` without building the hierarchy twice.
///
/// \tparam TriangleMesh, FaceMetricMap, FaceGuidanceMap, VertexCrossMap, VertexPositionMap, NamedParameters as for
///   `compute_position_field()`, but `VertexCrossMap` is writable
///
/// \param mesh, face_metric_map, face_guidance_map, number_of_faces, np as for `compute_position_field()`
/// \param vertex_cross_map receives the cross field
/// \param vertex_position_map receives the lattice point of every vertex
///
/// \return the reports of `compute_cross_field()` and `compute_position_field()`
///
/// \pre `number_of_faces > 0` (else `std::invalid_argument`)
template <typename TriangleMesh, typename FaceMetricMap, typename FaceGuidanceMap, typename VertexCrossMap,
          typename VertexPositionMap, typename NamedParameters = CGAL::parameters::Default_named_parameters>
std::pair<Cross_field_report, Position_field_report>
compute_fields(const TriangleMesh& mesh, FaceMetricMap face_metric_map, FaceGuidanceMap face_guidance_map,
               VertexCrossMap vertex_cross_map, VertexPositionMap vertex_position_map, double number_of_faces,
               const NamedParameters& np = CGAL::parameters::default_values()) {
  if (!(number_of_faces > 0.)) throw std::invalid_argument("compute_fields: number_of_faces must be positive");
  internal::Cross_field_options o(np);
  o.lattice_cells = number_of_faces;
  const internal::Field_problem<TriangleMesh> problem(mesh, internal::reference_point_map(mesh, np), face_metric_map,
                                                      face_guidance_map, internal::crease_cosine(np));
  std::vector<Eigen::Vector3d> cross, position;
  const Cross_field_report cross_report = internal::solve_cross_field(problem, o, cross);
  const double h = std::sqrt(internal::g_area(problem.domain, face_metric_map) / number_of_faces);
  const Position_field_report position_report = internal::with_position_singularities(
      internal::solve_position_field(problem, cross, h, o, position), problem, cross, position);
  for (std::size_t v = 0; v < problem.domain.number_of_vertices(); ++v) {
    put(vertex_cross_map, problem.domain.vertices[v], cross[v]);
    put(vertex_position_map, problem.domain.vertices[v], position[v]);
  }
  return {cross_report, position_report};
}

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
