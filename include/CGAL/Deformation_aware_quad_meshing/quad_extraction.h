// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_QUAD_EXTRACTION_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_QUAD_EXTRACTION_H

#include <CGAL/Deformation_aware_quad_meshing/position_field.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/copy_face_graph.h>

#include <CGAL/property_map.h>

#include <map>
#include <set>
#include <numeric>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// \ingroup PkgDAQMRef
/// What `extract_quad_dominant_mesh()` produced.
struct Extraction_report {
  std::size_t vertices = 0, quads = 0, triangles = 0, other_faces = 0;
  std::size_t collapsed_edges = 0;
  /// Collapses refused because they would change the topology (link
  /// condition): the two lattice vertices stay apart, the mesh stays valid.
  std::size_t refused_collapses = 0;
};

namespace internal {

using Work_kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Work_mesh = CGAL::Surface_mesh<Work_kernel::Point_3>;

inline Work_kernel::Point_3 to_point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

/// The triangles as a Surface_mesh (vertex i = point i); `describe(f)` names
/// triangle f in the error thrown when it would make the mesh non-manifold.
template <typename Describe>
Work_mesh make_work_mesh(const std::vector<Eigen::Vector3d>& points,
                         const std::vector<std::array<std::uint32_t, 3>>& triangles, const Describe& describe) {
  Work_mesh m;
  for (const Eigen::Vector3d& p : points) m.add_vertex(to_point(p));
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const auto& t = triangles[f];
    if (m.add_face(Work_mesh::Vertex_index(t[0]), Work_mesh::Vertex_index(t[1]), Work_mesh::Vertex_index(t[2])) ==
        Work_mesh::null_face())
      throw Input_error(describe(f) + " makes the reference mesh non-manifold");
  }
  return m;
}

/// Cuts every face of more than four sides along its shortest diagonal until
/// none is left. Such faces are strips along a seam of the position field
/// where clusters did not close into cells; they can run the length of a
/// tube, and midpoint subdivision would join their centroid, far from the
/// surface, to every side. Diagonals between vertices already joined by an
/// edge, or between two visits of one vertex, are never taken.
inline void split_large_faces(Work_mesh& work) {
  std::vector<Work_mesh::Face_index> pending;
  for (Work_mesh::Face_index f : work.faces())
    if (CGAL::degree(f, work) > 4) pending.push_back(f);
  std::vector<Work_mesh::Halfedge_index> ring;
  while (!pending.empty()) {
    const Work_mesh::Face_index f = pending.back();
    pending.pop_back();
    ring.clear();
    for (auto h : CGAL::halfedges_around_face(work.halfedge(f), work)) ring.push_back(h);
    const std::size_t n = ring.size();
    if (n <= 4) continue;
    double best = std::numeric_limits<double>::infinity();
    std::size_t bi = 0, bj = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 2; j < n; ++j) {
        if (i == 0 && j == n - 1) continue;  // neighbours around the face
        const auto a = work.target(ring[i]), b = work.target(ring[j]);
        if (a == b || CGAL::halfedge(a, b, work).second) continue;
        const double l = CGAL::squared_distance(work.point(a), work.point(b));
        if (l < best) { best = l; bi = i; bj = j; }
      }
    if (!std::isfinite(best)) continue;  // no diagonal can be drawn: keep the face
    const auto h = CGAL::Euler::split_face(ring[bi], ring[bj], work);
    for (auto g : {h, work.opposite(h)})
      if (CGAL::degree(work.face(g), work) > 4) pending.push_back(work.face(g));
  }
}

/// The extraction of section 6 as topology-preserving clustering: every
/// reference edge whose endpoints round to the same lattice point (offset 0)
/// is collapsed, in a fixed order, unless the collapse fails the link
/// condition, so the result is a triangle mesh homeomorphic to the input whose
/// vertices are lattice points; pairs of triangles forming a lattice cell
/// are then joined into quads. Unlike tracing faces in the
/// lattice graph (Instant Meshes) this cannot leave holes or non-manifold edges.
template <typename Domain>
Work_mesh extract_quad_dominant(const Domain& d, const std::vector<Lattice_frame>& frames,
                                const std::vector<Eigen::Vector3d>& q, Extraction_report& report) {
  const std::size_t nv = d.number_of_vertices();
  Work_mesh work = make_work_mesh(d.reference_points, d.triangles,
                                  [](std::size_t f) { return "extraction: face " + std::to_string(f); });
  auto offset = [&](std::size_t a, std::size_t b) { return frames[a].offset(q[a], q[b]); };

  std::vector<std::pair<std::uint32_t, std::uint32_t>> same_point;
  for (std::size_t f = 0; f < d.number_of_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = d.triangles[f][k], b = d.triangles[f][(k + 1) % 3];
      if (a > b) std::swap(a, b);
      if (offset(a, b) == Eigen::Vector2i::Zero() && offset(b, a) == Eigen::Vector2i::Zero()) same_point.push_back({a, b});
    }
  std::sort(same_point.begin(), same_point.end());
  same_point.erase(std::unique(same_point.begin(), same_point.end()), same_point.end());

  std::vector<std::uint32_t> parent(nv);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<Eigen::Vector3d> lattice_point = q;
  // Length in lattice units, in vertex a's lattice, from `from` (in a's plane) to `to`.
  auto lattice_units = [&](std::uint32_t a, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
    return frames[a].coordinates(frames[a].project(to) - from).norm();
  };
  auto lattice_length = [&](std::uint32_t a, std::uint32_t b) {
    return lattice_units(a, lattice_point[a], lattice_point[b]);
  };
  auto try_collapse = [&](Work_mesh::Edge_index e) -> std::int64_t {
    if (!CGAL::Euler::does_satisfy_link_condition(e, work)) return -1;
    const std::uint32_t a = std::uint32_t(work.source(work.halfedge(e))), b = std::uint32_t(work.target(work.halfedge(e)));
    const std::uint32_t s = std::uint32_t(CGAL::Euler::collapse_edge(e, work));
    parent[a] = parent[b] = s;
    return s;
  };
  // A refused collapse may become possible once its neighbours have merged.
  for (int pass = 0; pass < 3; ++pass) {
    std::size_t refused = 0, done = 0;
    for (const auto& e : same_point) {
      const std::uint32_t a = find(e.first), b = find(e.second);
      // Rounding is not transitive: clusters whose own lattice points differ
      // (a chain of equal roundings across a singularity) stay apart.
      if (a == b || lattice_length(a, b) >= 0.5) continue;
      const auto h = CGAL::halfedge(Work_mesh::Vertex_index(a), Work_mesh::Vertex_index(b), work);
      if (!h.second) continue;
      if (try_collapse(CGAL::edge(h.first, work)) < 0) ++refused;
      else ++done;
    }
    report.collapsed_edges += done;
    report.refused_collapses = refused;
    if (refused == 0 || done == 0) break;
  }

  // Where two lattices meet out of phase (a seam of the position field) a
  // lattice point can be split into nearby clusters: merge lattice vertices
  // closer than half a lattice unit, shortest first (Instant Meshes removes
  // such short edges too).
  std::vector<std::pair<double, Work_mesh::Edge_index>> short_edges;
  for (Work_mesh::Edge_index e : work.edges()) {
    const double l = lattice_length(std::uint32_t(work.source(work.halfedge(e))), std::uint32_t(work.target(work.halfedge(e))));
    if (l < 0.5) short_edges.push_back({l, e});
  }
  std::sort(short_edges.begin(), short_edges.end());
  for (const auto& [l0, e] : short_edges) {
    if (work.is_removed(e)) continue;
    const std::uint32_t a = std::uint32_t(work.source(work.halfedge(e))), b = std::uint32_t(work.target(work.halfedge(e)));
    if (lattice_length(a, b) >= 0.5) continue;
    const Eigen::Vector3d mid = 0.5 * (lattice_point[a] + frames[a].project(lattice_point[b]));
    const std::int64_t s = try_collapse(e);
    if (s < 0) { ++report.refused_collapses; continue; }
    lattice_point[std::size_t(s)] = mid;
    ++report.collapsed_edges;
  }

  // Place each lattice vertex: its lattice point, brought onto the part of
  // the reference surface its members cover (their incident triangles, or
  // their boundary edges for a boundary vertex, or a corner it contains).
  std::vector<std::vector<std::uint32_t>> members(nv);
  for (std::uint32_t v = 0; v < nv; ++v) members[find(v)].push_back(v);
  std::vector<std::vector<std::array<std::uint32_t, 2>>> boundary_edges(nv);
  std::vector<char> on_boundary(nv, 0);
  for (std::size_t f = 0; f < d.number_of_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (d.is_feature_edge(f, k)) {
        const std::uint32_t a = d.triangles[f][k], b = d.triangles[f][(k + 1) % 3];
        boundary_edges[a].push_back({a, b});
        boundary_edges[b].push_back({a, b});
        on_boundary[a] = on_boundary[b] = 1;
      }
  std::vector<double> angle_deficit(nv, 2. * 3.14159265358979323846);
  for (const auto& t : d.triangles)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = d.reference_points[t[(k + 1) % 3]] - d.reference_points[t[k]];
      const Eigen::Vector3d b = d.reference_points[t[(k + 2) % 3]] - d.reference_points[t[k]];
      angle_deficit[t[k]] -= std::atan2(a.cross(b).norm(), a.dot(b));
    }
  const Work_kernel::Construct_projected_point_3 project;
  std::vector<int> rank(nv, 0);  // of a placement: 2 corner, 1 on a boundary or crease, 0 inside
  for (Work_mesh::Vertex_index v : work.vertices()) {
    const std::uint32_t s = std::uint32_t(v);
    const Work_kernel::Point_3 target = to_point(lattice_point[s]);
    double best = std::numeric_limits<double>::infinity();
    Work_kernel::Point_3 placed = work.point(v);
    auto consider = [&](const Work_kernel::Point_3& p) {
      const double dist = CGAL::squared_distance(p, target);
      if (dist < best) { best = dist; placed = p; }
    };
    // A corner stays a vertex: of the boundary or of feature lines (the first
    // member met), else a cone point of the surface (a box corner: angle
    // deficit over 30 deg; the deepest member), which the cluster around it
    // would otherwise cut off.
    auto is_corner = [&](std::uint32_t m) {
      const auto& be = boundary_edges[m];
      if (be.size() > 2) return true;  // three or more lines meet
      if (be.size() < 2) return false;
      auto away = [&](const std::array<std::uint32_t, 2>& e) {
        return Eigen::Vector3d(d.reference_points[e[0] == m ? e[1] : e[0]] - d.reference_points[m]);
      };
      return is_line_corner(away(be[0]), away(be[1]));
    };
    bool boundary = false;
    std::int64_t kept = -1;
    for (std::uint32_t m : members[s])
      if (on_boundary[m]) {
        boundary = true;
        if (kept < 0 && is_corner(m)) kept = m;
      }
    double deepest = 0.5;
    if (!boundary)
      for (std::uint32_t m : members[s])
        if (angle_deficit[m] > deepest) {
          deepest = angle_deficit[m];
          kept = m;
        }
    if (kept >= 0) {
      work.point(v) = to_point(d.reference_points[std::size_t(kept)]);
      rank[s] = 2;
      continue;
    }
    rank[s] = boundary ? 1 : 0;
    for (std::uint32_t m : members[s]) {
      if (boundary) {
        for (const auto& e : boundary_edges[m])
          consider(project(Work_kernel::Segment_3(to_point(d.reference_points[e[0]]), to_point(d.reference_points[e[1]])), target));
      } else {
        for (std::size_t k = d.vertex_face_offsets[m]; k < d.vertex_face_offsets[m + 1]; ++k) {
          const auto& t = d.triangles[d.vertex_faces[k]];
          const Work_kernel::Triangle_3 tri(to_point(d.reference_points[t[0]]), to_point(d.reference_points[t[1]]),
                                            to_point(d.reference_points[t[2]]));
          consider(tri.is_degenerate() ? to_point(d.reference_points[m]) : project(tri, target));
        }
      }
    }
    work.point(v) = placed;
  }

  // Placement onto a line can bring clusters whose lattice points were apart
  // within a fraction of a cell (next to a corner, two clusters on one line):
  // merge them, the survivor at the better-placed one's point (corner, then
  // line, then the lower index).
  auto placed_length = [&](Work_mesh::Vertex_index a, Work_mesh::Vertex_index b) {
    const Eigen::Vector3d pa(work.point(a).x(), work.point(a).y(), work.point(a).z());
    const Eigen::Vector3d pb(work.point(b).x(), work.point(b).y(), work.point(b).z());
    const std::uint32_t ia = std::uint32_t(a);
    return lattice_units(ia, frames[ia].project(pa), pb);
  };
  // Collapses e; the survivor takes vertex `keep`'s point, lattice point and rank.
  auto merge_into = [&](Work_mesh::Edge_index e, std::uint32_t keep) {
    const Work_kernel::Point_3 point = work.point(Work_mesh::Vertex_index(keep));
    const Eigen::Vector3d lattice = lattice_point[keep];
    const int keep_rank = rank[keep];
    const std::int64_t s = try_collapse(e);
    if (s < 0) { ++report.refused_collapses; return; }
    work.point(Work_mesh::Vertex_index(std::uint32_t(s))) = point;
    lattice_point[std::size_t(s)] = lattice;
    rank[std::size_t(s)] = keep_rank;
    ++report.collapsed_edges;
  };
  std::vector<std::pair<double, Work_mesh::Edge_index>> placed_short;
  for (Work_mesh::Edge_index e : work.edges()) {
    const double l = placed_length(work.source(work.halfedge(e)), work.target(work.halfedge(e)));
    if (l < 0.5) placed_short.push_back({l, e});
  }
  std::stable_sort(placed_short.begin(), placed_short.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  for (const auto& [l0, e] : placed_short) {
    if (work.is_removed(e)) continue;
    const Work_mesh::Vertex_index a = work.source(work.halfedge(e)), b = work.target(work.halfedge(e));
    const std::uint32_t ia = std::uint32_t(a), ib = std::uint32_t(b);
    if ((rank[ia] == 2 && rank[ib] == 2) || placed_length(a, b) >= 0.5) continue;
    merge_into(e, rank[ia] > rank[ib] || (rank[ia] == rank[ib] && ia < ib) ? ia : ib);
  }

  // Boundaries and creases are chains of edges of the clustering: flips and
  // joins (which do not change the clusters) leave these edges alone.
  std::set<std::pair<std::uint32_t, std::uint32_t>> feature_edges;
  for (std::size_t f = 0; f < d.number_of_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (d.is_feature_edge(f, k))
        feature_edges.insert(std::minmax(find(d.triangles[f][k]), find(d.triangles[f][(k + 1) % 3])));
  auto is_feature = [&](Work_mesh::Halfedge_index h) {
    return work.is_border(CGAL::edge(h, work)) ||
           feature_edges.count(std::minmax(std::uint32_t(work.source(h)), std::uint32_t(work.target(h)))) > 0;
  };
  // Clusters placed along one line can make a flat triangle (a vertex m on
  // the edge joining two others): flip that edge towards m. (Where that edge
  // is on the line itself, members of one cluster interleave along it; the
  // triangle stays.)
  for (int pass = 0; pass < 4; ++pass) {
    std::size_t flips = 0;
    for (Work_mesh::Face_index f : work.faces()) {
      if (CGAL::degree(f, work) != 3) continue;
      for (auto h : CGAL::halfedges_around_face(work.halfedge(f), work)) {
        // h: edge u -> w, m the vertex opposite it.
        const auto u = work.source(h), w = work.target(h), m = work.target(work.next(h));
        const Work_kernel::Vector_3 mu = work.point(u) - work.point(m), mw = work.point(w) - work.point(m);
        const double cosine = mu * mw / std::sqrt(mu.squared_length() * mw.squared_length());
        if (!(cosine < -0.94)) continue;  // angle at m below 160 degrees
        const auto o = work.opposite(h);
        const auto x = work.target(work.next(o));
        if (!is_feature(h) && CGAL::degree(work.face(o), work) == 3 && x != m && !CGAL::halfedge(m, x, work).second) {
          CGAL::Euler::flip_edge(h, work);
          ++flips;
        }
        break;
      }
    }
    if (flips == 0) break;
  }

  // Join triangle pairs into quads where they make a lattice cell: both
  // diagonals of the quad about sqrt(2) lattice units, its sides shorter; the
  // most cell-like pairs first.
  auto length = [&](Work_mesh::Vertex_index a, Work_mesh::Vertex_index b) {
    return lattice_length(std::uint32_t(a), std::uint32_t(b));
  };
  std::vector<std::pair<double, Work_mesh::Halfedge_index>> diagonals;
  for (Work_mesh::Edge_index e : work.edges()) {
    const auto h = work.halfedge(e), o = work.opposite(h);
    if (is_feature(h)) continue;  // the quad would fold across the crease
    if (CGAL::degree(work.face(h), work) != 3 || CGAL::degree(work.face(o), work) != 3) continue;
    const auto a = work.source(h), b = work.target(h), c = work.target(work.next(h)), d = work.target(work.next(o));
    const double ab = length(a, b), cd = length(c, d);
    const double side = std::max({length(b, c), length(c, a), length(a, d), length(d, b)});
    if (ab > 1.1 && cd > 1.1 && side < std::min(ab, cd))
      diagonals.push_back({std::abs(ab - std::sqrt(2.)) + std::abs(cd - std::sqrt(2.)), h});
  }
  std::stable_sort(diagonals.begin(), diagonals.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  for (const auto& [score, h] : diagonals)
    if (CGAL::degree(work.face(h), work) == 3 && CGAL::degree(work.face(work.opposite(h)), work) == 3)
      CGAL::Euler::join_face(h, work);
  split_large_faces(work);
  work.collect_garbage();
  report.vertices = work.number_of_vertices();
  for (Work_mesh::Face_index f : work.faces()) {
    const std::size_t n = CGAL::degree(f, work);
    (n == 4 ? report.quads : n == 3 ? report.triangles : report.other_faces) += 1;
  }
  return work;
}

/// 1-to-4 midpoint subdivisions of a triangle soup, `levels` times; new points
/// lie on the input triangles and `parent` maps every output triangle to the
/// input triangle it lies in (so that face data carries over exactly).
struct Refined_triangles {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint32_t> parent;
};

inline Refined_triangles refine_midpoint(const std::vector<Eigen::Vector3d>& points,
                                         const std::vector<std::array<std::uint32_t, 3>>& triangles, int levels) {
  Refined_triangles r{points, triangles, std::vector<std::uint32_t>(triangles.size())};
  std::iota(r.parent.begin(), r.parent.end(), 0u);
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      r.points.push_back(0.5 * (r.points[a] + r.points[b]));
      return midpoint[key] = std::uint32_t(r.points.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    std::vector<std::uint32_t> next_parent;
    next.reserve(4 * r.triangles.size());
    for (std::size_t f = 0; f < r.triangles.size(); ++f) {
      const auto [a, b, c] = r.triangles[f];
      const std::uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      for (const auto& t : {std::array<std::uint32_t, 3>{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}}) {
        next.push_back(t);
        next_parent.push_back(r.parent[f]);
      }
    }
    r.triangles = std::move(next);
    r.parent = std::move(next_parent);
  }
  return r;
}

} // namespace internal

/// \ingroup PkgDAQMRef
/// Extracts the quad-dominant mesh of the position field (section 6): one
/// vertex per lattice point covered by the field, edges between lattice
/// neighbours, quads for lattice cells, triangles where the lattice is
/// irregular (near singularities). The output is an oriented manifold polygon
/// mesh with the topology of `mesh` (every component keeps its Euler
/// characteristic, boundaries stay boundaries) and its vertices on `mesh`.
///
/// `vertex_cross_map` and `vertex_position_field_map` are the outputs of
/// `compute_cross_field()` and `compute_position_field()`, `lattice_scale` the
/// latter's `Position_field_report::lattice_scale`.
/// Named parameters: `vertex_point_map` of `mesh`, `crease_angle` (as for the fields).
template <typename TriangleMesh, typename FaceMetricMap, typename VertexCrossMap, typename VertexPositionFieldMap,
          typename PolygonMesh, typename NamedParameters = CGAL::parameters::Default_named_parameters>
Extraction_report extract_quad_dominant_mesh(const TriangleMesh& mesh, FaceMetricMap face_metric_map,
                                             VertexCrossMap vertex_cross_map,
                                             VertexPositionFieldMap vertex_position_field_map, double lattice_scale,
                                             PolygonMesh& quad_mesh,
                                             const NamedParameters& np = CGAL::parameters::default_values()) {
  internal::Triangle_domain<TriangleMesh> domain(mesh, internal::reference_point_map(mesh, np));
  domain.crease_cosine = internal::crease_cosine(np);
  std::vector<internal::Boundary_tangents> tangents;
  const auto no_guidance = CGAL::Constant_property_map<typename internal::Triangle_domain<TriangleMesh>::face_descriptor,
                                                       Guidance_direction>(Guidance_direction());
  const internal::Hierarchy_level finest = internal::finest_level(domain, face_metric_map, no_guidance, tangents);
  std::vector<Eigen::Vector3d> cross, q;
  for (auto v : domain.vertices) {
    cross.push_back(get(vertex_cross_map, v));
    q.push_back(get(vertex_position_field_map, v));
  }
  Extraction_report report;
  const internal::Work_mesh work =
      internal::extract_quad_dominant(domain, internal::lattice_frames(finest, cross, lattice_scale), q, report);
  CGAL::copy_face_graph(work, quad_mesh);
  return report;
}

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
