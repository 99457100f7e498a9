// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_REFERENCE_COARSENING_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_REFERENCE_COARSENING_H

#include <CGAL/Deformation_aware_quad_meshing/orientation_guidance.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/reference_refinement.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/triangle_domain.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Edge_collapse_visitor_base.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Edge_length_cost.h>

#include <Eigen/Core>

#include <boost/optional.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {
namespace internal {

/// The vertex an edge collapse of the coarsening keeps where it is, as the
/// placement (its point) and the visitor (the survivor takes its reference
/// vertex): one on a kept edge if there is one, none when both are (that
/// would move a kept polyline), else the first.
template <typename Mesh>
struct Coarsening_survivor : CGAL::Surface_mesh_simplification::Edge_collapse_visitor_base<Mesh> {
  using vertex = typename Mesh::Vertex_index;
  const Mesh* mesh = nullptr;
  typename Mesh::template Property_map<vertex, char> kept;
  typename Mesh::template Property_map<vertex, std::uint32_t> origin;
  Coarsening_survivor(const Mesh* m, typename Mesh::template Property_map<vertex, char> k,
                      typename Mesh::template Property_map<vertex, std::uint32_t> o)
      : mesh(m), kept(k), origin(o) {}

  boost::optional<vertex> pick(vertex v0, vertex v1) const {
    if (kept[v0] && kept[v1]) return boost::none;
    return kept[v1] ? v1 : v0;
  }
  template <typename Profile>
  boost::optional<typename Profile::Point> operator()(const Profile& p) const {
    const boost::optional<vertex> v = pick(p.v0(), p.v1());
    if (!v) return boost::none;
    return mesh->point(*v);
  }
  template <typename Profile>
  void OnCollapsed(const Profile& p, vertex v) {
    const vertex from = *pick(p.v0(), p.v1());
    const std::uint32_t o = origin[from];
    const char k = kept[from];
    origin[v] = o;
    kept[v] = k;
  }
};

/// A coarser triangulation of the reference for the fields, and the face data
/// it carries: every vertex is a reference vertex (`parent` of a triangle is a
/// reference face next to it, on its sheet), the metric of a triangle is the
/// area-weighted mean of the reference faces around its corners.
struct Coarse_reference {
  Refined_triangles triangles;  // points, triangles, parent (reference face of each triangle)
  std::vector<Eigen::Matrix3d> metric;
  std::vector<Guidance_direction> guidance;
  bool empty() const { return triangles.triangles.empty(); }
};

/// Inputs far finer than the lattice (more than `coarsen_above` vertices per
/// cell) are decimated to `vertices_per_cell` vertices per cell before the
/// fields: the fields, integer step and extraction then cost the lattice's
/// size instead of the input's (the 844k-triangle arm at 10 000 quads has 42
/// vertices per cell, against 3 to 5 on the shared sets at 4000, which are
/// left as they are). Finer vertices cannot change the lattice: the refinement
/// to one cell (refine_long_edges) already resolves it with a few per cell.
/// CGAL's edge collapse (Surface_mesh_simplification) does the decimation,
/// shortest edges first, each collapse keeping one of its two vertices where
/// it is, so that points stay on the reference and the coarse mesh names its
/// reference vertices. Boundary edges and edges sharper than
/// `sharp_cosine` (between face normals) in pose 0 are kept whole, with their
/// vertices. Empty when no decimation is needed or it cannot run (a mesh the
/// halfedge structure refuses).
struct Reference_coarsening {
  double coarsen_above = 32.;
  double vertices_per_cell = 16.;
  double sharp_cosine = 0.766;  // 40 degrees

  Coarse_reference run(const Triangle_geometry& d, const std::vector<Eigen::Matrix3d>& metric,
                       const std::vector<Guidance_direction>& guidance, double cells) const {
    Coarse_reference out;
    const std::size_t n = d.number_of_vertices();
    if (!(cells > 0.) || double(n) <= coarsen_above * cells) return out;
    using Mesh = CGAL::Surface_mesh<CGAL::Exact_predicates_inexact_constructions_kernel::Point_3>;
    using vertex = Mesh::Vertex_index;
    Mesh m;
    m.reserve(Mesh::size_type(n), Mesh::size_type(3 * d.number_of_faces() / 2 + 3), Mesh::size_type(d.number_of_faces()));
    for (const Eigen::Vector3d& p : d.reference_points) m.add_vertex(Mesh::Point(p.x(), p.y(), p.z()));
    for (const auto& t : d.triangles)
      if (m.add_face(vertex(t[0]), vertex(t[1]), vertex(t[2])) == Mesh::null_face()) return out;
    auto origin = m.add_property_map<vertex, std::uint32_t>("v:origin").first;
    auto kept = m.add_property_map<vertex, char>("v:kept", 0).first;
    auto sharp = m.add_property_map<Mesh::Edge_index, bool>("e:sharp", false).first;
    for (vertex v : m.vertices()) origin[v] = std::uint32_t(v);
    for (std::size_t f = 0; f < d.number_of_faces(); ++f)
      for (int k = 0; k < 3; ++k) {
        if (!d.is_feature_edge(f, k, sharp_cosine)) continue;
        const vertex a(d.triangles[f][k]), b(d.triangles[f][(k + 1) % 3]);
        sharp[m.edge(m.halfedge(a, b))] = true;
        kept[a] = kept[b] = 1;
      }
    const std::size_t target_edges = std::size_t(3. * vertices_per_cell * cells);
    namespace SMS = CGAL::Surface_mesh_simplification;
    SMS::Count_stop_predicate<Mesh> stop(target_edges);
    const Coarsening_survivor<Mesh> survivor{&m, kept, origin};
    SMS::edge_collapse(m, stop,
                       CGAL::parameters::get_cost(SMS::Edge_length_cost<Mesh>())
                           .get_placement(survivor)
                           .edge_is_constrained_map(sharp)
                           .visitor(survivor));
    // Reindexed in the reference's vertex order, so that the result does not
    // depend on where the halfedge structure put its survivors.
    std::vector<std::uint32_t> index(n, std::uint32_t(-1));
    for (vertex v : m.vertices()) index[origin[v]] = 0;
    Refined_triangles& r = out.triangles;
    for (std::size_t v = 0; v < n; ++v)
      if (index[v] == 0) { index[v] = std::uint32_t(r.points.size()); r.points.push_back(d.reference_points[v]); }
    std::vector<std::uint32_t> around;  // the reference faces at a coarse triangle's corners
    for (Mesh::Face_index f : m.faces()) {
      std::array<std::uint32_t, 3> t{};
      std::array<std::uint32_t, 3> o{};
      int k = 0;
      for (vertex v : CGAL::vertices_around_face(m.halfedge(f), m)) { o[std::size_t(k)] = origin[v]; t[std::size_t(k++)] = index[origin[v]]; }
      r.triangles.push_back(t);
      const Eigen::Vector3d centre = (d.reference_points[o[0]] + d.reference_points[o[1]] + d.reference_points[o[2]]) / 3.;
      Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
      double area = 0., nearest = std::numeric_limits<double>::infinity();
      std::uint32_t parent = d.vertex_faces[d.vertex_face_offsets[o[0]]];
      around.clear();
      for (std::uint32_t c : o)
        for (std::size_t i = d.vertex_face_offsets[c]; i < d.vertex_face_offsets[c + 1]; ++i) around.push_back(d.vertex_faces[i]);
      std::sort(around.begin(), around.end());
      around.erase(std::unique(around.begin(), around.end()), around.end());
      for (std::uint32_t g : around) {
        const auto& s = d.triangles[g];
        const double dist = ((d.reference_points[s[0]] + d.reference_points[s[1]] + d.reference_points[s[2]]) / 3. - centre).squaredNorm();
        if (dist < nearest) { nearest = dist; parent = g; }
        if (d.degenerate[g] || !metric[g].allFinite()) continue;
        sum += d.areas[g] * metric[g];
        area += d.areas[g];
      }
      r.parent.push_back(parent);
      out.metric.push_back(area > 0. ? Eigen::Matrix3d(sum / area) : metric[parent]);
      out.guidance.push_back(guidance.empty() ? Guidance_direction() : guidance[parent]);
    }
    return out;
  }
};

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
