// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_POSE_REPAIR_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_POSE_REPAIR_H

#include <CGAL/Deformation_aware_quad_meshing/input_error.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// \ingroup PkgDAQMRef
/// What the repair of a pose set changed (`read_pose_set()` and
/// `Pose_file_sequence` with a report). Every count is of pose 0's soup; the
/// same vertex map is applied to every pose.
struct Pose_repair_report {
  std::size_t merged_vertices = 0;        ///< vertices merged into another at the same point in every pose
  std::size_t coincident_kept_apart = 0;  ///< at one point in pose 0 but apart in a later pose: not merged
  std::size_t degenerate_faces = 0;       ///< faces with fewer than three distinct vertices (after the merge), removed
  std::size_t duplicate_faces = 0;        ///< faces on the vertices of an earlier face, removed
  std::size_t reoriented_faces = 0;       ///< faces turned to agree with the majority of their component
  std::size_t split_vertices = 0;         ///< copies made to split non-manifold vertices and edges
  std::size_t unreferenced_vertices = 0;  ///< vertices no face uses, removed

  /// One kind of change: its count, its name in reports (JSON keys) and in words.
  struct Change {
    std::size_t Pose_repair_report::*count;  ///< the member counting it
    const char* key;                         ///< its JSON key
    const char* one;                         ///< in words, for a count of one
    const char* many;                        ///< in words, for any other count
  };
  /// The changes, in the order the repair makes them: what `summary()` and
  /// the program's JSON list (one table, so that the two cannot disagree).
  static const std::array<Change, 6>& changes() {
    static const std::array<Change, 6> table{{
        {&Pose_repair_report::merged_vertices, "merged_vertices", "duplicate vertex merged", "duplicate vertices merged"},
        {&Pose_repair_report::degenerate_faces, "degenerate_faces", "degenerate face removed", "degenerate faces removed"},
        {&Pose_repair_report::duplicate_faces, "duplicate_faces", "repeated face removed", "repeated faces removed"},
        {&Pose_repair_report::reoriented_faces, "reoriented_faces", "face reoriented", "faces reoriented"},
        {&Pose_repair_report::split_vertices, "split_vertices", "vertex copy splitting a non-manifold vertex or edge",
         "vertex copies splitting non-manifold vertices or edges"},
        {&Pose_repair_report::unreferenced_vertices, "unreferenced_vertices", "unreferenced vertex removed",
         "unreferenced vertices removed"}}};
    return table;
  }
  /// Whether the repair changed anything.
  bool changed() const {
    return std::any_of(changes().begin(), changes().end(), [&](const Change& c) { return this->*c.count > 0; });
  }
  /// One line for people, e.g. "12 duplicate vertices merged, 1 degenerate face removed".
  std::string summary() const {
    std::string s;
    for (const Change& c : changes()) {
      const std::size_t n = this->*c.count;
      if (n > 0) s += (s.empty() ? "" : ", ") + std::to_string(n) + " " + (n == 1 ? c.one : c.many);
    }
    if (s.empty()) s = "nothing to repair";
    if (coincident_kept_apart > 0)
      s += " (" + std::to_string(coincident_kept_apart) + " vertices coincident in pose 0 kept apart: they separate in a later pose)";
    return s;
  }
};

namespace internal {

/// The repair of pose 0's triangle soup as a map that every pose can take:
/// vertex k of the repaired set is vertex `source[k]` of the input, and
/// `faces` index the repaired vertices. Why not CGAL's
/// `PMP::repair_polygon_soup`: its merge of duplicate points looks at one
/// point set, so it would glue the two lips of a mouth that is shut in pose 0
/// and opens later, and it renumbers points without saying how, which the
/// other poses need. Its orientation step (`PMP::orient_polygon_soup`, which
/// also splits non-manifold vertices and edges) is used as it is, with a
/// visitor recording the copies it makes.
struct Pose_soup_repair {
  std::vector<std::size_t> source;
  std::vector<std::vector<std::size_t>> faces;
  Pose_repair_report report;

  /// `visit_later_poses(f)` calls f(points) with the points of every pose
  /// after pose 0, indexed as `points0`. It is called only when some vertices
  /// share a point in pose 0 (the poses decide which of them are merged).
  template <typename Point, typename VisitLaterPoses>
  Pose_soup_repair(const std::vector<Point>& points0, const std::vector<std::vector<std::size_t>>& input_faces,
                   const std::string& where, const VisitLaterPoses& visit_later_poses) {
    m_representative = merge_coincident(points0, visit_later_poses);
    faces = remove_degenerate_and_duplicate(input_faces, m_representative);
    std::vector<Point> points = points0;
    std::vector<std::size_t> origin(points0.size());
    std::iota(origin.begin(), origin.end(), std::size_t(0));
    orient(points, origin);
    renumber(origin, points0.size());
    if (faces.empty()) throw Input_error(where + ": no face is left after the repair (every face is degenerate)");
    if (!CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(faces))
      throw Input_error(where + ": cannot be repaired into a manifold oriented mesh");
  }

  /// The repaired positions of one pose from its input positions.
  template <typename Point>
  std::vector<Point> apply(const std::vector<Point>& input) const {
    std::vector<Point> out;
    out.reserve(source.size());
    for (std::size_t s : source) out.push_back(input[s]);
    return out;
  }

private:
  std::vector<std::size_t> m_representative;

  // Groups of vertices at one point in pose 0, split by every later pose;
  // each vertex maps to the smallest index of its group.
  template <typename Point, typename VisitLaterPoses>
  std::vector<std::size_t> merge_coincident(const std::vector<Point>& points0, const VisitLaterPoses& visit_later_poses) {
    const std::size_t n = points0.size();
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t(0));
    auto by_point = [](const std::vector<Point>& p) {
      return [&p](std::size_t a, std::size_t b) {
        const auto ka = std::array<double, 3>{p[a].x(), p[a].y(), p[a].z()}, kb = std::array<double, 3>{p[b].x(), p[b].y(), p[b].z()};
        return ka < kb || (ka == kb && a < b);
      };
    };
    std::sort(order.begin(), order.end(), by_point(points0));
    std::vector<std::vector<std::size_t>> groups;
    for (std::size_t i = 0; i < n;) {
      std::size_t j = i + 1;
      while (j < n && points0[order[j]] == points0[order[i]]) ++j;
      if (j - i > 1) groups.emplace_back(order.begin() + std::ptrdiff_t(i), order.begin() + std::ptrdiff_t(j));
      i = j;
    }
    std::size_t coincident = 0;
    for (const auto& g : groups) coincident += g.size();
    if (!groups.empty())
      visit_later_poses([&](const std::vector<Point>& p) {
        std::vector<std::vector<std::size_t>> split;
        for (auto& g : groups) {
          std::sort(g.begin(), g.end(), by_point(p));
          for (std::size_t i = 0; i < g.size();) {
            std::size_t j = i + 1;
            while (j < g.size() && p[g[j]] == p[g[i]]) ++j;
            if (j - i > 1) split.emplace_back(g.begin() + std::ptrdiff_t(i), g.begin() + std::ptrdiff_t(j));
            i = j;
          }
        }
        groups = std::move(split);
      });
    std::vector<std::size_t> representative(n);
    std::iota(representative.begin(), representative.end(), std::size_t(0));
    std::size_t merged_into_groups = 0;
    for (const auto& g : groups) {
      const std::size_t r = *std::min_element(g.begin(), g.end());
      for (std::size_t v : g) representative[v] = r;
      merged_into_groups += g.size();
      report.merged_vertices += g.size() - 1;
    }
    report.coincident_kept_apart = coincident - merged_into_groups;
    return representative;
  }

  std::vector<std::vector<std::size_t>> remove_degenerate_and_duplicate(const std::vector<std::vector<std::size_t>>& input,
                                                                        const std::vector<std::size_t>& representative) {
    std::vector<std::vector<std::size_t>> out;
    std::vector<std::array<std::size_t, 4>> keys;  // sorted vertices, then the face's place in `out`
    out.reserve(input.size());
    for (const auto& f : input) {
      std::vector<std::size_t> g;
      for (std::size_t v : f) g.push_back(representative[v]);
      if (g[0] == g[1] || g[1] == g[2] || g[2] == g[0]) { ++report.degenerate_faces; continue; }
      std::array<std::size_t, 4> k{g[0], g[1], g[2], out.size()};
      std::sort(k.begin(), k.begin() + 3);
      keys.push_back(k);
      out.push_back(std::move(g));
    }
    // The first face on a vertex triple is kept, whatever the orientations.
    std::sort(keys.begin(), keys.end());
    std::vector<char> keep(out.size(), 1);
    for (std::size_t i = 1; i < keys.size(); ++i)
      if (std::equal(keys[i].begin(), keys[i].begin() + 3, keys[i - 1].begin())) keep[keys[i][3]] = 0;
    std::vector<std::vector<std::size_t>> kept;
    kept.reserve(out.size());
    for (std::size_t f = 0; f < out.size(); ++f)
      if (keep[f]) kept.push_back(std::move(out[f]));
      else ++report.duplicate_faces;
    return kept;
  }

  struct Orientation_visitor : CGAL::Polygon_mesh_processing::Default_orientation_visitor {
    std::vector<std::array<std::size_t, 2>>* copies;
    std::vector<char>* reversed;
    void duplicated_vertex(std::size_t original, std::size_t copy) { copies->push_back({original, copy}); }
    void polygon_orientation_reversed(std::size_t f) { (*reversed)[f] ^= 1; }
  };

  // CGAL orients each edge-connected component from an arbitrary seed; a
  // component that ends mostly reversed is turned back, so that one flipped
  // face is what changes, not the rest of the mesh.
  template <typename Point>
  void orient(std::vector<Point>& points, std::vector<std::size_t>& origin) {
    std::vector<std::array<std::size_t, 2>> copies;
    std::vector<char> reversed(faces.size(), 0);
    Orientation_visitor visitor;
    visitor.copies = &copies;
    visitor.reversed = &reversed;
    CGAL::Polygon_mesh_processing::orient_polygon_soup(points, faces, CGAL::parameters::visitor(visitor));
    for (const auto& c : copies) {
      if (origin.size() <= c[1]) origin.resize(c[1] + 1);
      origin[c[1]] = origin[c[0]];
    }
    report.split_vertices = copies.size();
    const std::vector<std::size_t> component = edge_components();
    std::vector<std::array<std::size_t, 2>> count(faces.size(), {0, 0});  // per component root: faces, reversed
    for (std::size_t f = 0; f < faces.size(); ++f) {
      ++count[component[f]][0];
      count[component[f]][1] += std::size_t(reversed[f]);
    }
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const auto& c = count[component[f]];
      const bool turn_back = 2 * c[1] > c[0];
      if (turn_back) std::reverse(faces[f].begin(), faces[f].end());
      if (turn_back != bool(reversed[f])) ++report.reoriented_faces;
    }
  }

  // Union-find of faces across shared edges; each face's root.
  std::vector<std::size_t> edge_components() const {
    std::vector<std::size_t> parent(faces.size());
    std::iota(parent.begin(), parent.end(), std::size_t(0));
    auto find = [&](std::size_t f) {
      while (parent[f] != f) f = parent[f] = parent[parent[f]];
      return f;
    };
    std::vector<std::array<std::size_t, 3>> edges;  // smaller end, larger end, face
    for (std::size_t f = 0; f < faces.size(); ++f)
      for (std::size_t k = 0; k < 3; ++k) {
        const std::size_t a = faces[f][k], b = faces[f][(k + 1) % 3];
        edges.push_back({std::min(a, b), std::max(a, b), f});
      }
    std::sort(edges.begin(), edges.end());
    for (std::size_t i = 1; i < edges.size(); ++i)
      if (edges[i][0] == edges[i - 1][0] && edges[i][1] == edges[i - 1][1]) {
        const std::size_t a = find(edges[i][2]), b = find(edges[i - 1][2]);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    std::vector<std::size_t> root(faces.size());
    for (std::size_t f = 0; f < faces.size(); ++f) root[f] = find(f);
    return root;
  }

  // Vertices in input order (copies after them), unreferenced ones dropped.
  void renumber(const std::vector<std::size_t>& origin, std::size_t input_vertices) {
    std::vector<char> used(origin.size(), 0);
    for (const auto& f : faces)
      for (std::size_t v : f) used[v] = 1;
    std::vector<std::size_t> index(origin.size(), 0);
    for (std::size_t v = 0; v < origin.size(); ++v)
      if (used[v]) {
        index[v] = source.size();
        source.push_back(origin[v]);
      } else if (v < input_vertices && m_representative[v] == v) {
        ++report.unreferenced_vertices;  // merged vertices are counted as merged
      }
    for (auto& f : faces)
      for (std::size_t& v : f) v = index[v];
  }
};

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
