// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_CURVATURE_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_CURVATURE_H

#include <CGAL/Deformation_aware_quad_meshing/jacobian_field.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Monge_via_jet_fitting.h>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// \ingroup PkgDAQMRef
/// Principal curvatures at a vertex, signed with respect to `normal`
/// (the mean of the incident unit face normals in the pose): k_max >= k_min.
struct Principal_curvatures {
  double k_max = 0.;                              ///< larger principal curvature
  double k_min = 0.;                              ///< smaller principal curvature
  Eigen::Vector3d d_max = Eigen::Vector3d::UnitX();  ///< unit principal direction of k_max
  Eigen::Vector3d d_min = Eigen::Vector3d::UnitY();  ///< unit principal direction of k_min
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(); ///< unit normal the signs refer to
  /// The shape operator k_max d_max d_max^T + k_min d_min d_min^T as a world tensor.
  Eigen::Matrix3d shape_operator() const {
    return k_max * d_max * d_max.transpose() + k_min * d_min * d_min.transpose();
  }
};

namespace internal {

/// Cazals-Pouget jet fitting (CGAL::Monge_via_jet_fitting, degree 2) on the
/// k-ring of every vertex. The rings depend on connectivity only, so they are
/// built once and reused for every pose.
class Jet_fitter {
public:
  template <typename Domain>
  Jet_fitter(const Domain& d, int rings) {
    const std::size_t nv = d.number_of_vertices();
    std::vector<std::vector<std::uint32_t>> adj(nv);
    for (const auto& t : d.triangles)
      for (int k = 0; k < 3; ++k) {
        adj[t[k]].push_back(t[(k + 1) % 3]);
        adj[t[k]].push_back(t[(k + 2) % 3]);
      }
    for (auto& a : adj) {
      std::sort(a.begin(), a.end());
      a.erase(std::unique(a.begin(), a.end()), a.end());
    }
    m_offsets.assign(1, 0);
    std::vector<int> mark(nv, -1);
    std::vector<std::uint32_t> ring, next;
    for (std::size_t v = 0; v < nv; ++v) {
      std::vector<std::uint32_t> hood{std::uint32_t(v)};
      mark[v] = int(v);
      ring = hood;
      // Extra rings past the requested count until the degree-2 jet is determined.
      for (int r = 0; (r < rings || hood.size() < 10) && r < 8 && !ring.empty(); ++r) {
        next.clear();
        for (std::uint32_t a : ring)
          for (std::uint32_t b : adj[a])
            if (mark[b] != int(v)) { mark[b] = int(v); next.push_back(b); }
        hood.insert(hood.end(), next.begin(), next.end());
        ring.swap(next);
      }
      m_neighbours.insert(m_neighbours.end(), hood.begin(), hood.end());
      m_offsets.push_back(m_neighbours.size());
    }
  }

  /// Curvatures of every vertex for the given positions and vertex normals.
  void fit(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& normals,
           std::vector<Principal_curvatures>& out, int threads) const {
    using K = CGAL::Epick;
    using Fitting = CGAL::Monge_via_jet_fitting<K>;
    out.assign(points.size(), Principal_curvatures());
    parallel_chunks(points.size(), threads, [&](std::size_t b, std::size_t e) {
      std::vector<K::Point_3> pts;
      Fitting fitting;
      for (std::size_t v = b; v < e; ++v) {
        Principal_curvatures& pc = out[v];
        pc.normal = normals[v];
        const std::size_t n = m_offsets[v + 1] - m_offsets[v];
        if (n < 6) continue;  // isolated or tiny component: no curvature estimate
        pts.clear();
        for (std::size_t k = m_offsets[v]; k < m_offsets[v + 1]; ++k) {
          const Eigen::Vector3d& p = points[m_neighbours[k]];
          pts.emplace_back(p.x(), p.y(), p.z());
        }
        Fitting::Monge_form form = fitting(pts.begin(), pts.end(), 2, 2);
        form.comply_wrt_given_normal(K::Vector_3(normals[v].x(), normals[v].y(), normals[v].z()));
        const double k1 = form.principal_curvatures(0), k2 = form.principal_curvatures(1);
        const auto d1 = form.maximal_principal_direction(), d2 = form.minimal_principal_direction();
        if (!std::isfinite(k1) || !std::isfinite(k2)) continue;
        pc.k_max = k1;
        pc.k_min = k2;
        pc.d_max = Eigen::Vector3d(d1.x(), d1.y(), d1.z());
        pc.d_min = Eigen::Vector3d(d2.x(), d2.y(), d2.z());
      }
    }, 256);
  }

private:
  std::vector<std::size_t> m_offsets;
  std::vector<std::uint32_t> m_neighbours;
};

/// Face shape operator in the face frame: the vertex shape operators averaged
/// and restricted to the face's tangent plane.
inline Tangent_tensor face_shape_operator(const std::vector<Principal_curvatures>& pc,
                                          const std::array<std::uint32_t, 3>& t, const Tangent_frame& frame) {
  Tangent_tensor s;
  for (int k = 0; k < 3; ++k) s += frame.local(pc[t[k]].shape_operator());
  return s * (1. / 3.);
}

} // namespace internal

/// \ingroup PkgDAQMRef
/// Principal curvatures and directions at every vertex by jet fitting
/// (Cazals and Pouget 2003, through `CGAL::Monge_via_jet_fitting`, degree 2)
/// on the `jet_fitting_rings`-ring (default 2, widened until at least ten
/// points are fitted), signs relative to the vertex normal (mean of the incident unit face normals).
///
/// \tparam TriangleMesh a model of `FaceListGraph` whose faces are triangles
/// \tparam VertexCurvatureMap a writable property map, vertex -> `Principal_curvatures`
/// \tparam NamedParameters a sequence of named parameters
/// \param mesh the mesh
/// \param curvature_map receives the curvatures of every vertex
/// \param np optional named parameters among those below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{vertex_point_map} the mesh's points; default its own \cgalParamNEnd
///   \cgalParamNBegin{jet_fitting_rings} rings of neighbours fitted, default 2 \cgalParamNEnd
///   \cgalParamNBegin{number_of_threads} worker threads, 0 = all cores (the result does not depend on it) \cgalParamNEnd
/// \cgalNamedParamsEnd
template <typename TriangleMesh, typename VertexCurvatureMap,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
void estimate_principal_curvatures(const TriangleMesh& mesh, VertexCurvatureMap curvature_map,
                                   const NamedParameters& np = CGAL::parameters::default_values()) {
  auto vpm = internal::reference_point_map(mesh, np);
  const int threads = internal::choose(np, internal_np::number_of_threads_t{}, 0);
  const int rings = internal::choose(np, internal_np::jet_fitting_rings_t{}, 2);
  using Domain = internal::Triangle_domain<TriangleMesh>;
  Domain domain(mesh, vpm);
  internal::Pose_geometry<Domain> pose(domain);
  std::vector<Principal_curvatures> pc;
  internal::with_threads(threads, [&] {
    pose.load(vpm, threads);
    internal::Jet_fitter(domain, rings).fit(pose.points(), pose.vertex_normals(), pc, threads);
  });
  for (std::size_t v = 0; v < domain.number_of_vertices(); ++v) put(curvature_map, domain.vertices[v], pc[v]);
}

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
