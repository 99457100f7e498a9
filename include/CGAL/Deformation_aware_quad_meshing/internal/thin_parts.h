// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_THIN_PARTS_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_THIN_PARTS_H

// A density floor for parts of the reference that are thin against the
// lattice cell (fingers, horns, tails): without it a tube whose
// circumference is two or three cells gets quads that span it (slivers and
// folds, and the worst Hausdorff distance of every character's hands).

#include <CGAL/Deformation_aware_quad_meshing/curvature.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/parallel.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/triangle_domain.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {
namespace internal {

/// What the floor did, for the report.
struct Thin_part_floor {
  std::size_t raised_faces = 0;   // faces whose metric the floor raised
  double added_share = 0.;        // fraction of the final g-area the floor added
  double h = 0.;                  // the lattice scale with the floor in place
};

/// Local radius of a part: half its thickness, but no less than half the
/// curvature radius, so that a sharp edge of a thick part (large curvature,
/// large thickness) or a flat or gently curved sheet (small curvature) is not
/// thin, and a tube of radius r is thin with radius r. (A thin sheet is not:
/// the ray along its inside from the rim is long; what it would need, a few
/// quads across its width, is not measured here.) The curvature counts
/// half: jet fitting on the 2-ring of a tube only a few triangles around
/// finds radii up to twice the true one.
class Thin_part_radius {
public:
  using K = CGAL::Epick;
  using Triangles = std::vector<K::Triangle_3>;
  using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

  /// Curvatures by jet fitting on pose 0 (the rings of the curvature guidance).
  Thin_part_radius(const Triangle_geometry& d, int threads) : m_domain(d) {
    std::vector<Principal_curvatures> pc;
    Jet_fitter(d, 2).fit(d.reference_points, d.vertex_normals, pc, threads);
    m_curvature.resize(pc.size());
    for (std::size_t v = 0; v < pc.size(); ++v)
      m_curvature[v] = std::max(std::abs(pc[v].k_max), std::abs(pc[v].k_min));
  }

  /// Curvature radius of face f: of the mean of its vertices' largest |k|.
  double curvature_radius(std::size_t f) const {
    const auto& t = m_domain.triangles[f];
    const double k = (m_curvature[t[0]] + m_curvature[t[1]] + m_curvature[t[2]]) / 3.;
    return k > 0. ? 1. / k : std::numeric_limits<double>::infinity();
  }

  /// Half the thickness under face f: the longest of five rays shot inward
  /// from its centroid, along the inner normal and 15 degrees around it, to
  /// the first surface they meet (a narrow shape diameter, Shapira et al.
  /// 2008); a ray that meets nothing makes it infinite. The longest, as near a
  /// box's corner the tilted rays meet the next side; on a tube all five cross
  /// it. Not CGAL's sdf_values: it measures every face (2.6 s on 20k
  /// triangles) where only the curved ones are needed, and its 120-degree cone
  /// finds a box thin at its corners.
  double half_thickness(std::size_t f) {
    if (m_tree.empty()) build_tree();
    const Eigen::Vector3d n = m_domain.frame_normal(f);
    const Tangent_frame frame = m_domain.frame(f);
    // From just under the face: another sheet lying on it (two bodies in
    // contact) is not the far side of this one.
    const Eigen::Vector3d c = m_domain.centroid(f) - 1e-3 * std::sqrt(m_domain.areas[f]) * n;
    double longest = 0.;
    const double tilt = std::tan(15. * CGAL_PI / 180.);
    for (int k = -1; k < 4; ++k) {
      const double a = k * CGAL_PI / 2.;
      const Eigen::Vector3d dir =
          k < 0 ? Eigen::Vector3d(-n) : Eigen::Vector3d(-n + tilt * (std::cos(a) * frame.e1 + std::sin(a) * frame.e2));
      const K::Ray_3 ray(K::Point_3(c.x(), c.y(), c.z()), K::Vector_3(dir.x(), dir.y(), dir.z()));
      const auto skip = [&](Triangles::const_iterator it) { return std::size_t(it - m_triangles.begin()) == f; };
      const auto hit = m_tree.first_intersection(ray, skip);
      const K::Point_3* p = hit ? boost::get<K::Point_3>(&hit->first) : nullptr;
      if (!p) return std::numeric_limits<double>::infinity();  // open on that side: not a closed thin part
      longest = std::max(longest, std::sqrt(CGAL::squared_distance(*p, ray.source())));
    }
    return 0.5 * longest;
  }

private:
  void build_tree() {
    m_triangles.reserve(m_domain.number_of_faces());
    for (const auto& t : m_domain.triangles) {
      auto p = [&](int k) {
        const Eigen::Vector3d& q = m_domain.reference_points[t[k]];
        return K::Point_3(q.x(), q.y(), q.z());
      };
      m_triangles.emplace_back(p(0), p(1), p(2));
    }
    m_tree.insert(m_triangles.cbegin(), m_triangles.cend());
    m_tree.build();
  }

  const Triangle_geometry& m_domain;
  std::vector<double> m_curvature;
  Triangles m_triangles;
  Tree m_tree;
};

/// Spreads the floor's cells (1 / sqrt(weight)) so that they grow by at most
/// `gradation` times the distance between face centroids (0: not spread), so
/// that the lattice could widen gradually instead of in one ring. Dijkstra
/// from the thin faces. Off in the pipeline: with 0.25 the test horn's worst
/// quad went 0.24 -> 0.13 and the shared sets' shape did not improve
/// (doc/extraction.md, "Thin parts").
template <typename Domain>
void grade_floor(const Domain& d, std::vector<double>& weight, double gradation) {
  if (!(gradation > 0.)) return;
  const std::size_t nf = d.number_of_faces();
  std::vector<double> cell(nf, std::numeric_limits<double>::infinity());
  std::vector<Eigen::Vector3d> centre(nf);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (std::size_t f = 0; f < nf; ++f) {
    centre[f] = d.centroid(f);
    if (weight[f] > 0.) {
      cell[f] = 1. / std::sqrt(weight[f]);
      queue.push({cell[f], std::uint32_t(f)});
    }
  }
  while (!queue.empty()) {
    const auto [c, f] = queue.top();
    queue.pop();
    if (c > cell[f]) continue;
    for (const std::int32_t g : d.face_neighbours[f]) {
      if (g < 0 || d.degenerate[std::size_t(g)]) continue;
      const double through = c + gradation * (centre[std::size_t(g)] - centre[f]).norm();
      if (through < cell[std::size_t(g)]) {
        cell[std::size_t(g)] = through;
        queue.push({through, std::uint32_t(g)});
      }
    }
  }
  for (std::size_t f = 0; f < nf; ++f)
    if (std::isfinite(cell[f])) weight[f] = 1. / (cell[f] * cell[f]);
}

/// Raises every face metric so that a part of local radius rho gets cells
/// no longer than 2 pi rho / quads_around, with the lattice scale h that the
/// raised metric gives for `target` cells (a fixed point: the floor is in units
/// of h, and h grows with the floor). The floor is isotropic: the quads on a
/// finger stay square. It takes at most half the cells; beyond, quads_around
/// is lowered for all thin parts alike.
template <typename Domain>
Thin_part_floor raise_metric_on_thin_parts(const Domain& d, std::vector<Eigen::Matrix3d>& metric, double target,
                                           double quads_around, int threads, double gradation = 0.) {
  Thin_part_floor out;
  if (!(quads_around > 0.)) return out;  // off: nothing per face on the default path
  const std::size_t nf = d.number_of_faces();
  std::vector<double> sqrt_det(nf, 0.), lambda_min(nf, 0.);
  std::vector<Tangent_tensor> local(nf);
  double g_area = 0.;
  for (std::size_t f = 0; f < nf; ++f) {
    if (d.degenerate[f]) continue;
    local[f] = d.frame(f).local(metric[f]);
    sqrt_det[f] = std::sqrt(std::max(local[f].determinant(), 0.));
    lambda_min[f] = std::max(local[f].min_eigenvalue(), 0.);
    g_area += d.areas[f] * sqrt_det[f];
  }
  if (!(g_area > 0.)) return out;
  const double h0 = std::sqrt(g_area / target);
  // Probe the faces curved at the scale of their cell (with a margin of 2 for
  // the growth of h): only they can be thin.
  Thin_part_radius radius(d, threads);
  const double per_radius = 2. * CGAL_PI / quads_around;  // cell edge per unit radius
  std::vector<double> weight(nf, 0.);                     // floor eigenvalue per h^2
  for (std::size_t f = 0; f < nf; ++f) {
    if (d.degenerate[f]) continue;
    const double cell = lambda_min[f] > 0. ? h0 / std::sqrt(lambda_min[f]) : std::numeric_limits<double>::infinity();
    const double r = 0.5 * radius.curvature_radius(f);
    if (!(per_radius * r < 2. * cell)) continue;
    const double rho = std::max(r, radius.half_thickness(f));
    if (!(per_radius * rho < 2. * cell)) continue;
    weight[f] = 1. / (per_radius * rho * per_radius * rho);
  }
  grade_floor(d, weight, gradation);
  double floor_cells = 0.;  // the floors alone, where they may bind (their cells are h-free)
  for (std::size_t f = 0; f < nf; ++f)
    if (weight[f] * h0 * h0 > 0.25 * lambda_min[f]) floor_cells += d.areas[f] * weight[f];
  if (floor_cells > 0.5 * target) {
    const double s = 0.5 * target / floor_cells;
    for (double& w : weight) w *= s;
  }
  // Face f's metric with its floor at scale h (the Loewner maximum with floor * I).
  auto raised = [&](std::size_t f, double h) {
    const double floor = weight[f] * h * h;
    return local[f].map_eigenvalues([floor](double l) { return std::max(l, floor); });
  };
  auto raised_area = [&](double h) {
    double sum = 0.;
    for (std::size_t f = 0; f < nf; ++f)
      sum += d.areas[f] * (weight[f] == 0. ? sqrt_det[f] : std::sqrt(std::max(raised(f, h).determinant(), 0.)));
    return sum;
  };
  double h = h0;
  for (int i = 0; i < 50; ++i) {
    const double next = std::sqrt(raised_area(h) / target);
    const bool done = std::abs(next - h) <= 1e-6 * h;
    h = next;
    if (done) break;
  }
  for (std::size_t f = 0; f < nf; ++f) {
    if (weight[f] == 0. || lambda_min[f] >= weight[f] * h * h) continue;
    ++out.raised_faces;
    metric[f] = d.frame(f).world(raised(f, h));
  }
  out.h = h;
  out.added_share = 1. - g_area / (h * h * target);
  return out;
}

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
