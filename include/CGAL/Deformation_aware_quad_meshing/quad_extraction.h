// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_QUAD_EXTRACTION_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_QUAD_EXTRACTION_H

#include <CGAL/Deformation_aware_quad_meshing/integer_parametrization.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/grouped.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/Euler_operations.h>
#include <CGAL/boost/graph/copy_face_graph.h>

#include <CGAL/number_type_config.h>  // CGAL_PI
#include <CGAL/property_map.h>

#include <map>
#include <numeric>
#include <queue>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// \ingroup PkgDAQMRef
/// What the extraction produced.
struct Extraction_report {
  std::size_t vertices = 0;         ///< vertices of the extracted mesh
  std::size_t quads = 0;            ///< its quads
  std::size_t triangles = 0;        ///< its triangles (before any mending)
  std::size_t other_faces = 0;      ///< its faces of other degrees
  std::size_t collapsed_edges = 0;  ///< zero-offset edges of the reference collapsed into lattice vertices
  /// Collapses refused because they would change the topology (link
  /// condition): the two lattice vertices stay apart, the mesh stays valid.
  std::size_t refused_collapses = 0;
  std::size_t cell_joins = 0;        ///< triangle pairs joined across a lattice diagonal
  std::size_t other_joins = 0;       ///< adjacent leftover triangles joined across another edge
  std::size_t mended_strips = 0;     ///< quad strips split to turn two leftover triangles into quads
  std::size_t mended_at_boundary = 0;  ///< strips ending on a boundary (the boundary edge split)
  std::size_t unmended_triangles = 0;  ///< triangles no strip could pair (left as triangles)
};

namespace internal {

using Work_kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Work_mesh = CGAL::Surface_mesh<Work_kernel::Point_3>;

inline Work_kernel::Point_3 to_point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
inline Eigen::Vector3d to_vector(const Work_kernel::Point_3& p) { return {p.x(), p.y(), p.z()}; }

/// The triangles as a Surface_mesh (vertex i = point i); `describe(f)` names
/// triangle f in the error thrown when it would make the mesh non-manifold.
template <typename Describe>
Work_mesh make_work_mesh(const std::vector<Eigen::Vector3d>& points,
                         const std::vector<std::array<std::uint32_t, 3>>& triangles, const Describe& describe) {
  Work_mesh m;
  reserve_for_triangles(m, points.size(), triangles.size());
  for (const Eigen::Vector3d& p : points) m.add_vertex(to_point(p));
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const auto& t = triangles[f];
    if (m.add_face(Work_mesh::Vertex_index(t[0]), Work_mesh::Vertex_index(t[1]), Work_mesh::Vertex_index(t[2])) ==
        Work_mesh::null_face())
      throw Input_error(describe(f) + " makes the reference mesh non-manifold");
  }
  return m;
}

/// Lattice class of an edge by its integer offset (invariant under the quarter
/// turns of the matching): the same lattice point, a lattice edge, a cell
/// diagonal, or longer.
enum class Lattice_edge : char { same_point, unit, diagonal, longer };

inline Lattice_edge lattice_edge_class(const Eigen::Vector2i& t) {
  const int ax = std::abs(t.x()), ay = std::abs(t.y());
  if (ax == 0 && ay == 0) return Lattice_edge::same_point;
  if (ax + ay == 1) return Lattice_edge::unit;
  if (ax == 1 && ay == 1) return Lattice_edge::diagonal;
  return Lattice_edge::longer;
}

/// The extraction of section 6 from an integer-consistent lattice, one member
/// per step (in the manner of CGAL's isotropic remeshing): the reference
/// triangles, every edge classified by its integer offset, are clustered by
/// collapsing the same-point edges under the link condition (so the topology
/// cannot change), the clusters are placed on the surface, the two half cells
/// on either side of each cell diagonal are joined into a quad, and the few
/// triangles left (near singularities and refused collapses) are mended
/// locally: two triangles at the ends of a quad strip become quads when the
/// strip is split along its length; a strip may end on a boundary instead.
template <typename Domain>
class Quad_extractor {
public:
  Quad_extractor(const Domain& d, const Integer_lattice& lattice, const std::vector<Eigen::Vector3d>& q)
      : m_d(d), m_lattice(lattice), m_q(q) {}

  Work_mesh run(bool mend, Extraction_report& report) {
    build_work_mesh();
    collapse_same_point_edges(report);
    place_clusters();
    join_cells(report);
    if (mend) mend_triangles(report);
    m_work.collect_garbage();
    report.vertices = m_work.number_of_vertices();
    for (Work_mesh::Face_index f : m_work.faces()) {
      const std::size_t n = degree(f, m_work);
      (n == 4 ? report.quads : n == 3 ? report.triangles : report.other_faces) += 1;
    }
    return std::move(m_work);
  }


private:
  using Vertex = Work_mesh::Vertex_index;
  using Halfedge = Work_mesh::Halfedge_index;
  using Edge = Work_mesh::Edge_index;
  using Face = Work_mesh::Face_index;

  void build_work_mesh() {
    m_work = make_work_mesh(m_d.reference_points, m_d.triangles,
                            [](std::size_t f) { return "extraction: face " + std::to_string(f); });
    m_class = m_work.add_property_map<Edge, Lattice_edge>("e:lattice_class", Lattice_edge::longer).first;
    m_feature = m_work.add_property_map<Edge, char>("e:feature", 0).first;
    m_inserted = m_work.add_property_map<Vertex, char>("v:inserted", 0).first;
    m_face_of = m_work.add_property_map<Vertex, std::uint32_t>("v:face", 0).first;
    for (Edge e : m_work.edges()) {
      const std::uint32_t a = std::uint32_t(m_work.source(m_work.halfedge(e))), b = std::uint32_t(m_work.target(m_work.halfedge(e)));
      const std::uint32_t le = m_lattice.edge_between(a, b);
      m_class[e] = lattice_edge_class(m_lattice.offset[le]);
      m_feature[e] = m_lattice.feature[le];
    }
    m_parent.resize(m_d.number_of_vertices());
    std::iota(m_parent.begin(), m_parent.end(), 0u);
  }

  std::uint32_t find(std::uint32_t x) {
    while (m_parent[x] != x) x = m_parent[x] = m_parent[m_parent[x]];
    return x;
  }

  /// Every same-point edge collapsed, in edge order, unless the link condition
  /// fails; a refused collapse is retried once its neighbours have merged.
  void collapse_same_point_edges(Extraction_report& report) {
    std::vector<std::array<std::uint32_t, 2>> same;
    for (std::uint32_t e = 0; e < m_lattice.edge_vertices.size(); ++e)
      if (lattice_edge_class(m_lattice.offset[e]) == Lattice_edge::same_point) same.push_back(m_lattice.edge_vertices[e]);
    for (int pass = 0; pass < 4; ++pass) {
      std::size_t refused = 0, done = 0;
      for (const auto& ab : same) {
        const std::uint32_t a = find(ab[0]), b = find(ab[1]);
        if (a == b) continue;
        const auto h = halfedge(Vertex(a), Vertex(b), m_work);
        if (!h.second) continue;
        const Edge e = CGAL::edge(h.first, m_work);
        if (m_class[e] != Lattice_edge::same_point) continue;  // merged with a lattice edge: keep it
        if (!CGAL::Euler::does_satisfy_link_condition(e, m_work)) { ++refused; continue; }
        const std::uint32_t s = std::uint32_t(CGAL::Euler::collapse_edge(e, m_work));
        m_parent[a] = m_parent[b] = s;
        ++done;
      }
      report.collapsed_edges += done;
      report.refused_collapses = refused;
      if (refused == 0 || done == 0) break;
    }
  }

  /// Each cluster at the mean lattice point of its members, brought onto the
  /// part of the reference surface its members cover (their triangles, their
  /// boundary edges for a boundary cluster, or a corner it contains), so that
  /// a cluster never jumps across a slit or between touching sheets.
  void place_clusters() {
    const Domain& d = m_d;
    const std::size_t nv = d.number_of_vertices();
    const Grouped<std::uint32_t> members(nv, [&](const auto& put) {
      for (std::uint32_t v = 0; v < nv; ++v) put(find(v), v);
    });
    const Grouped<std::array<std::uint32_t, 3>> boundary_edges(nv, [&](const auto& put) {  // ends and face
      for (std::size_t f = 0; f < d.number_of_faces(); ++f)
        for (int k = 0; k < 3; ++k)
          if (d.is_feature_edge(f, k)) {
            const std::uint32_t a = d.triangles[f][k], b = d.triangles[f][(k + 1) % 3];
            put(a, {a, b, std::uint32_t(f)});
            put(b, {a, b, std::uint32_t(f)});
          }
    });
    auto on_boundary = [&](std::uint32_t m) { return !boundary_edges[m].empty(); };
    std::vector<double> angle_deficit(nv, 2. * CGAL_PI);
    for (const auto& t : d.triangles)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d a = d.reference_points[t[(k + 1) % 3]] - d.reference_points[t[k]];
        const Eigen::Vector3d b = d.reference_points[t[(k + 2) % 3]] - d.reference_points[t[k]];
        angle_deficit[t[k]] -= std::atan2(a.cross(b).norm(), a.dot(b));
      }
    auto is_corner = [&](std::uint32_t m) {
      const auto& be = boundary_edges[m];
      if (be.size() > 2) return true;  // three or more lines meet
      if (be.size() < 2) return false;
      auto away = [&](const std::array<std::uint32_t, 3>& e) {
        return Eigen::Vector3d(d.reference_points[e[0] == m ? e[1] : e[0]] - d.reference_points[m]);
      };
      return is_line_corner(away(be[0]), away(be[1]));
    };
    auto any_face = [&](std::uint32_t m) {  // 0 for an isolated vertex: it has nothing to project on
      return d.vertex_face_offsets[m] < d.vertex_face_offsets[m + 1] ? d.vertex_faces[d.vertex_face_offsets[m]] : 0u;
    };
    const Work_kernel::Construct_projected_point_3 project;
    for (Vertex v : m_work.vertices()) {
      const Grouped<std::uint32_t>::Range mem = members[std::uint32_t(v)];
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (std::uint32_t m : mem) mean += m_q[m];
      mean /= double(mem.size());
      // A corner stays a vertex: of the boundary or of feature lines (the
      // first member met), else a cone point of the surface (a box corner:
      // angle deficit over 30 deg; the deepest member).
      bool boundary = false;
      std::int64_t kept = -1;
      for (std::uint32_t m : mem)
        if (on_boundary(m)) {
          boundary = true;
          if (kept < 0 && is_corner(m)) kept = m;
        }
      double deepest = 0.5;
      if (!boundary)
        for (std::uint32_t m : mem)
          if (angle_deficit[m] > deepest) { deepest = angle_deficit[m]; kept = m; }
      // The face each cluster lands on: where later projections start, so
      // that they stay on its sheet.
      if (kept >= 0) {
        m_work.point(v) = to_point(d.reference_points[std::size_t(kept)]);
        m_face_of[v] = any_face(std::uint32_t(kept));
        continue;
      }
      const Work_kernel::Point_3 target = to_point(boundary ? mean : lifted_onto_members(mean, mem));
      double best = std::numeric_limits<double>::infinity();
      Work_kernel::Point_3 placed = m_work.point(v);
      std::uint32_t placed_on = any_face(mem.front());
      auto consider = [&](const Work_kernel::Point_3& p, std::uint32_t f) {
        const double dist = CGAL::squared_distance(p, target);
        if (dist < best) { best = dist; placed = p; placed_on = f; }
      };
      for (std::uint32_t m : mem) {
        if (boundary) {
          for (const auto& e : boundary_edges[m])
            consider(project(Work_kernel::Segment_3(to_point(d.reference_points[e[0]]), to_point(d.reference_points[e[1]])), target), e[2]);
        } else {
          for (std::size_t k = d.vertex_face_offsets[m]; k < d.vertex_face_offsets[m + 1]; ++k) {
            const auto& t = d.triangles[d.vertex_faces[k]];
            const Work_kernel::Triangle_3 tri(to_point(d.reference_points[t[0]]), to_point(d.reference_points[t[1]]),
                                              to_point(d.reference_points[t[2]]));
            consider(tri.is_degenerate() ? to_point(d.reference_points[m]) : project(tri, target), d.vertex_faces[k]);
          }
        }
      }
      m_work.point(v) = placed;
      m_face_of[v] = placed_on;
    }
  }

  /// The mean lattice point of a cluster on a strongly convex part lies
  /// inside the surface (each member's point is on its own tangent plane, and
  /// their mean below the surface they span): raised
  /// along the members' mean normal to the height of their mean point, so that
  /// the nearest of their triangles lies under it and not beside it. Without
  /// it, on a ridge a cell or two across (samba's hand on the hip) the point
  /// was nearer the flanks than the crest, no vertex landed on the crest and
  /// the quads cut it off (Hausdorff 1.96 % of the diagonal at 4000 quads).
  /// Only raised: a point on a sharp edge lies above its members' mean point
  /// and stays there (lowered, the shared box lost vertices off an edge).
  Eigen::Vector3d lifted_onto_members(const Eigen::Vector3d& point, const Grouped<std::uint32_t>::Range& members) const {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero();
    for (std::uint32_t m : members) {
      centre += m_d.reference_points[m];
      for (std::size_t k = m_d.vertex_face_offsets[m]; k < m_d.vertex_face_offsets[m + 1]; ++k)
        normal += m_d.unit_normals[m_d.vertex_faces[k]];
    }
    centre /= double(members.size());
    const double length = normal.norm();
    if (!(length > 0.)) return point;
    normal /= length;
    return point + std::max(0., normal.dot(centre - point)) * normal;
  }

  bool is_feature(Halfedge h) const { return m_work.is_border(CGAL::edge(h, m_work)) || m_feature[CGAL::edge(h, m_work)]; }
  bool is_triangle(Face f) const { return f != Work_mesh::null_face() && degree(f, m_work) == 3; }

  /// The two half cells on either side of a diagonal make one quad. Then
  /// leftover triangles that share an edge (not a feature) are joined, the
  /// pair whose quad has the squarest corners first.
  void join_cells(Extraction_report& report) {
    for (Edge e : m_work.edges()) {
      const Halfedge h = m_work.halfedge(e);
      if (m_class[e] != Lattice_edge::diagonal || is_feature(h)) continue;
      if (is_triangle(m_work.face(h)) && is_triangle(m_work.face(m_work.opposite(h)))) {
        CGAL::Euler::join_face(h, m_work);
        ++report.cell_joins;
      }
    }
    std::vector<std::pair<double, Halfedge>> pairs;
    for (Edge e : m_work.edges()) {
      const Halfedge h = m_work.halfedge(e), o = m_work.opposite(h);
      if (is_feature(h) || !is_triangle(m_work.face(h)) || !is_triangle(m_work.face(o))) continue;
      const Vertex a = m_work.source(h), b = m_work.target(h), c = m_work.target(m_work.next(h)), x = m_work.target(m_work.next(o));
      if (c == x) continue;
      pairs.push_back({corner_error({a, x, b, c}), h});
    }
    std::stable_sort(pairs.begin(), pairs.end(), [](const auto& u, const auto& w) { return u.first < w.first; });
    for (const auto& [err, h] : pairs)
      if (is_triangle(m_work.face(h)) && is_triangle(m_work.face(m_work.opposite(h)))) {
        CGAL::Euler::join_face(h, m_work);
        ++report.other_joins;
      }
  }

  double corner_error(const std::array<Vertex, 4>& quad) const {
    double err = 0.;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d p = to_vector(m_work.point(quad[k]));
      const Eigen::Vector3d u = to_vector(m_work.point(quad[(k + 1) % 4])) - p, w = to_vector(m_work.point(quad[(k + 3) % 4])) - p;
      const double c = u.dot(w) / std::max(u.norm() * w.norm(), 1e-300);
      err += c * c;
    }
    return err;
  }

  /// Pairs leftover triangles along the cheapest dual path through quads to
  /// another triangle (or to a boundary edge): a new vertex in the middle of
  /// every crossed edge turns both triangles into quads; a quad the path
  /// crosses straight is split in two, one where it turns into three around a
  /// new centre. Straight steps cost 1 and turns 3, so paths follow quad
  /// strips where they can. On a closed component triangles come in pairs,
  /// so every one is mended.
  void mend_triangles(Extraction_report& report) {
    std::vector<Face> triangles;
    for (Face f : m_work.faces())
      if (is_triangle(f)) triangles.push_back(f);
    std::map<Face, std::pair<double, Halfedge>> reached;  // cost and the halfedge entered through
    for (Face source : triangles) {
      if (!is_triangle(source)) continue;  // mended already as another's partner
      reached.clear();
      using Item = std::pair<double, std::size_t>;  // cost, halfedge index (deterministic order)
      std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
      reached[source] = {0., Halfedge()};
      for (Halfedge h : CGAL::halfedges_around_face(m_work.halfedge(source), m_work)) heap.push({1., std::size_t(h)});
      Halfedge goal;  // the last halfedge crossed
      bool found = false, at_boundary = false;
      std::map<Halfedge, Halfedge> came_from;  // crossed halfedge -> the one crossed before (in the previous face)
      std::map<Face, Halfedge> entered;        // face -> halfedge (inside it) it was entered through
      while (!heap.empty()) {
        const auto [cost, hi] = heap.top();
        heap.pop();
        const Halfedge h(static_cast<Work_mesh::size_type>(hi));  // crossing h, from face(h) into face(opposite(h))
        const Halfedge g = m_work.opposite(h);
        if (m_work.is_border(g)) {
          if (!found) { goal = h; found = true; at_boundary = true; }
          break;
        }
        const Face F = m_work.face(g);
        if (reached.count(F)) continue;
        reached[F] = {cost, g};
        entered[F] = g;
        if (is_triangle(F)) { goal = h; found = true; break; }
        if (degree(F, m_work) != 4) continue;
        for (Halfedge x : CGAL::halfedges_around_face(g, m_work)) {
          if (x == g) continue;
          const bool straight = x == m_work.next(m_work.next(g));
          const Halfedge xo = m_work.opposite(x);
          if (!m_work.is_border(xo) && reached.count(m_work.face(xo))) continue;
          if (!came_from.count(x)) came_from[x] = h;
          heap.push({cost + (straight ? 1. : 3.), std::size_t(x)});
        }
      }
      if (!found) continue;
      // The crossed halfedges, from the source triangle on.
      std::vector<Halfedge> path{goal};
      while (m_work.face(path.back()) != source) path.push_back(came_from.at(path.back()));
      std::reverse(path.begin(), path.end());
      split_along(path);
      ++(at_boundary ? report.mended_at_boundary : report.mended_strips);
    }
    for (Face f : m_work.faces())
      if (is_triangle(f)) ++report.unmended_triangles;
  }

  /// A new vertex at the middle of every crossed halfedge; each quad between
  /// two crossed edges is divided (see `mend_triangles()`).
  void split_along(const std::vector<Halfedge>& path) {
    std::vector<Face> quads;
    std::vector<char> straight;
    for (std::size_t i = 1; i < path.size(); ++i) {
      quads.push_back(m_work.face(path[i]));
      straight.push_back(path[i] == m_work.next(m_work.next(m_work.opposite(path[i - 1]))));
    }
    std::vector<Vertex> mids;
    for (Halfedge h : path) mids.push_back(insert_midpoint(h));
    for (std::size_t i = 0; i < quads.size(); ++i) {
      const Halfedge n = split_between(quads[i], mids[i], mids[i + 1]);
      if (straight[i] || n == Halfedge()) continue;
      // A turn: the cut corner is a triangle; a centre on the cut makes it a
      // quad and the rest a hexagon, which a cut from the centre to the
      // opposite corner divides into two quads.
      const Halfedge t = degree(m_work.face(n), m_work) == 3 ? n : m_work.opposite(n);
      const Vertex corner = m_work.target(m_work.next(t));
      const Vertex far = m_work.target(m_work.next(m_work.next(m_work.opposite(t))));
      const Vertex c = insert_midpoint(t);
      // Where the cut corner's parallelogram closes: the middle of the quad's other diagonal.
      const Work_kernel::Vector_3 across = m_work.point(mids[i + 1]) - m_work.point(corner);
      m_work.point(c) = m_work.point(mids[i]) + across;
      split_between(m_work.face(m_work.opposite(t)), c, far);
    }
  }

  Vertex insert_midpoint(Halfedge h) {
    const Work_kernel::Point_3 mid = CGAL::midpoint(m_work.point(m_work.source(h)), m_work.point(m_work.target(h)));
    const char feature = m_feature[CGAL::edge(h, m_work)];
    const std::uint32_t near = m_face_of[m_work.source(h)];
    const Halfedge hn = CGAL::Euler::split_edge(h, m_work);
    const Vertex m = m_work.target(hn);
    m_work.point(m) = mid;
    m_face_of[m] = near;
    // Both halves of a split feature edge stay feature edges.
    for (Halfedge k : {hn, m_work.next(hn)}) {
      m_feature[CGAL::edge(k, m_work)] = feature;
      m_class[CGAL::edge(k, m_work)] = Lattice_edge::unit;
    }
    m_inserted[m] = 1;
    return m;
  }

  /// Splits face f by a new edge between two of its vertices; returns it (inside f's first part), or null.
  Halfedge split_between(Face f, Vertex a, Vertex b) {
    if (f == Face()) return Halfedge();
    Halfedge ha, hb;
    bool fa = false, fb = false;
    for (Halfedge h : CGAL::halfedges_around_face(m_work.halfedge(f), m_work)) {
      if (m_work.target(h) == a) { ha = h; fa = true; }
      if (m_work.target(h) == b) { hb = h; fb = true; }
    }
    if (!fa || !fb || m_work.next(ha) == hb || m_work.next(hb) == ha) return Halfedge();
    const Halfedge n = CGAL::Euler::split_face(ha, hb, m_work);
    m_class[CGAL::edge(n, m_work)] = Lattice_edge::unit;
    m_feature[CGAL::edge(n, m_work)] = 0;
    return n;
  }

  const Domain& m_d;
  const Integer_lattice& m_lattice;
  const std::vector<Eigen::Vector3d>& m_q;
  Work_mesh m_work;
  Work_mesh::Property_map<Edge, Lattice_edge> m_class;
  Work_mesh::Property_map<Edge, char> m_feature;
  std::vector<std::uint32_t> m_parent;
  Work_mesh::Property_map<Vertex, char> m_inserted;  // midpoints of chords, to be brought onto the surface
  Work_mesh::Property_map<Vertex, std::uint32_t> m_face_of;  // a face of the domain on the vertex's sheet
};

} // namespace internal

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
