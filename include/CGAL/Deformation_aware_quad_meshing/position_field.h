// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_POSITION_FIELD_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_POSITION_FIELD_H

#include <CGAL/Deformation_aware_quad_meshing/rosy_field.h>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// What `compute_position_field()` did.
struct Position_field_report {
  double lattice_scale = 0.;  ///< h: lattice edge length in the metric
  std::size_t levels = 0;
};

namespace internal {

/// The local lattice of vertex i: q + h (a o + b R_g(o, 1)), a, b integers,
/// spanned by the g-cross (section 6.1: T_g is an oblique lattice in world space).
struct Lattice_frame {
  Eigen::Vector3d origin, normal;
  Eigen::Matrix<double, 3, 2> basis;      // h o, h o_perp (world)
  Eigen::Matrix<double, 2, 3> inverse;    // lattice coordinates of a tangent vector

  Lattice_frame(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::Vector3d& o,
                const Eigen::Vector3d& o_perp, double h) : origin(p), normal(n) {
    basis << h * o, h * o_perp;
    const Tangent_frame f = vertex_tangent_frame(n);
    Eigen::Matrix2d local;
    local << f.local(Eigen::Vector3d(basis.col(0))), f.local(Eigen::Vector3d(basis.col(1)));
    inverse = local.inverse() * f.basis().transpose();
  }
  Eigen::Vector3d project(const Eigen::Vector3d& x) const { return x - normal.dot(x - origin) * normal; }
  /// Integer lattice translation taking `from` closest to `to`. In lattice
  /// coordinates the g-orthonormal lattice is square, so rounding them is the
  /// nearest point in the metric norm.
  Eigen::Vector3d translation(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
    const Eigen::Vector2d c = inverse * (to - from);
    return basis * Eigen::Vector2d(std::round(c.x()), std::round(c.y()));
  }
  Eigen::Vector2d coordinates(const Eigen::Vector3d& d) const { return inverse * d; }
};

class Position_solver {
public:
  Position_solver(const Hierarchy_level& l, const std::vector<Eigen::Vector3d>& cross, double h) : m_l(l) {
    for (std::size_t i = 0; i < l.size(); ++i) {
      const Rosy_vertex rv = rosy_vertex(l.normal[i], l.metric[i]);
      m_frames.emplace_back(l.position[i], l.normal[i], cross[i], quarter_turn(rv, cross[i]), h);
    }
  }
  /// One world lattice point per vertex.
  std::vector<Eigen::Vector3d> state;

  /// Neighbour j's lattice point seen from i: projected to i's plane and moved
  /// by the lattice translation that brings it closest to q_i.
  Eigen::Vector3d compatible(std::size_t i, std::size_t j) const {
    const Eigen::Vector3d qj = m_frames[i].project(state[j]);
    return qj + m_frames[i].translation(qj, state[i]);
  }
  void update(std::size_t i) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double w = 0.;
    for (std::size_t k = m_l.offsets[i]; k < m_l.offsets[i + 1]; ++k) {
      sum += compatible(i, m_l.neighbours[k]);
      w += 1.;
    }
    if (w == 0.) return;
    const Eigen::Vector3d avg = m_frames[i].project(sum / w);
    // Stay at the lattice point nearest to the vertex: offsets are what matters.
    state[i] = avg + m_frames[i].translation(avg, m_l.position[i]);
  }
  void smooth(int iterations, int threads) {
    gauss_seidel(m_l, iterations, threads, [&](std::size_t v) { update(v); });
  }
  void init() { state = m_l.position; }
  void prolong(const Hierarchy_level& coarse, const std::vector<Eigen::Vector3d>& coarse_q) {
    state.assign(m_l.size(), Eigen::Vector3d::Zero());
    for (std::size_t c = 0; c < coarse.size(); ++c)
      for (std::int64_t f : coarse.fine[c])
        if (f >= 0) {
          const Eigen::Vector3d p = m_frames[f].project(coarse_q[c]);
          state[f] = p + m_frames[f].translation(p, m_l.position[f]);
        }
  }
  const Lattice_frame& frame(std::size_t i) const { return m_frames[i]; }

private:
  const Hierarchy_level& m_l;
  std::vector<Lattice_frame> m_frames;
};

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
/// Named parameters: `vertex_point_map`, `number_of_iterations` (per level, 20),
/// `number_of_threads`. `number_of_faces` is the lattice cell count (the quad
/// count before any subdivision).
template <typename TriangleMesh, typename FaceMetricMap, typename FaceGuidanceMap, typename VertexCrossMap,
          typename VertexPositionMap, typename NamedParameters = CGAL::parameters::Default_named_parameters>
Position_field_report compute_position_field(const TriangleMesh& mesh, FaceMetricMap face_metric_map,
                                             FaceGuidanceMap face_guidance_map, VertexCrossMap vertex_cross_map,
                                             VertexPositionMap vertex_position_map, double number_of_faces,
                                             const NamedParameters& np = CGAL::parameters::default_values()) {
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  auto vpm = internal::reference_point_map(mesh, np);
  const int threads = internal::choose(np, internal_np::number_of_threads_t{}, 0);
  const int iterations = choose_parameter(get_parameter(np, CGAL::internal_np::number_of_iterations), 20);
  if (!(number_of_faces > 0.)) throw std::invalid_argument("compute_position_field: number_of_faces must be positive");

  const internal::Triangle_domain<TriangleMesh> domain(mesh, vpm);
  std::vector<internal::Boundary_tangents> boundary;
  std::vector<internal::Hierarchy_level> levels =
      internal::build_hierarchy(internal::finest_level(domain, face_metric_map, face_guidance_map, boundary));
  Position_field_report report;
  report.lattice_scale = std::sqrt(internal::g_area(domain, face_metric_map) / number_of_faces);
  report.levels = levels.size();

  // Crosses of the coarse levels: a fine child's cross, projected and g-normalised.
  std::vector<std::vector<Eigen::Vector3d>> cross(levels.size());
  cross[0].resize(levels[0].size());
  for (std::size_t v = 0; v < domain.number_of_vertices(); ++v) cross[0][v] = get(vertex_cross_map, domain.vertices[v]);
  for (std::size_t k = 1; k < levels.size(); ++k) {
    cross[k].resize(levels[k].size());
    for (std::size_t c = 0; c < levels[k].size(); ++c) {
      const internal::Rosy_vertex rv = internal::rosy_vertex(levels[k].normal[c], levels[k].metric[c]);
      const std::int64_t f = levels[k].fine[c][0];
      const Eigen::Matrix3d R = rotation_between_normals(levels[k - 1].normal[f], levels[k].normal[c]);
      cross[k][c] = internal::from_whitened(rv, std::arg(internal::whitened(rv, R * cross[k - 1][f])));
    }
  }
  internal::with_threads(threads, [&] {
    internal::coarse_to_fine(
        levels, iterations, threads,
        [&](std::size_t k) { return internal::Position_solver(levels[k], cross[k], report.lattice_scale); },
        [&](std::size_t k, internal::Position_solver& solver) {
          if (k == 0)
            for (std::size_t v = 0; v < domain.number_of_vertices(); ++v) put(vertex_position_map, domain.vertices[v], solver.state[v]);
        },
        [](std::size_t, internal::Position_solver&) {});
  });
  return report;
}

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
