// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_SHEET_PROJECTION_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_SHEET_PROJECTION_H

#include <CGAL/Deformation_aware_quad_meshing/internal/plane_quadric.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/triangle_domain.h>

#include <CGAL/number_type_config.h>  // CGAL_PI

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {
namespace internal {

/// A point on a triangle of the reference: the face and barycentric
/// coordinates in the face's vertex order.
struct Sheet_location {
  std::uint32_t face = std::uint32_t(-1);
  Eigen::Vector3d barycentric = Eigen::Vector3d(1., 0., 0.);
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double distance = std::numeric_limits<double>::infinity();
};

/// Closest point to p on side k of triangle x (from x[k] to x[k + 1]), with
/// its barycentric coordinates in the triangle.
inline Sheet_location closest_on_side(const Eigen::Vector3d& p, const std::array<Eigen::Vector3d, 3>& x, int k) {
  const Eigen::Vector3d& a = x[k];
  const Eigen::Vector3d s = x[(k + 1) % 3] - a;
  const double t = s.squaredNorm() > 0. ? std::clamp((p - a).dot(s) / s.squaredNorm(), 0., 1.) : 0.;
  Sheet_location l;
  l.barycentric = Eigen::Vector3d::Zero();
  l.barycentric[k] = 1. - t;
  l.barycentric[(k + 1) % 3] = t;
  l.point = a + t * s;
  l.distance = (p - l.point).norm();
  return l;
}

/// Closest point of triangle (a, b, c) to p, with its barycentric
/// coordinates (Ericson, "Real-Time Collision Detection", 5.1.5); a
/// degenerate triangle is treated as its three sides.
inline Sheet_location closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c) {
  Sheet_location r;
  auto done = [&](double u, double v, double w) {
    r.barycentric = Eigen::Vector3d(u, v, w);
    r.point = u * a + v * b + w * c;
    r.distance = (p - r.point).norm();
    return r;
  };
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0. && d2 <= 0.) return done(1., 0., 0.);
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0. && d4 <= d3) return done(0., 1., 0.);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0. && d1 >= 0. && d3 <= 0. && d1 - d3 > 0.) { const double v = d1 / (d1 - d3); return done(1. - v, v, 0.); }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0. && d5 <= d6) return done(0., 0., 1.);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0. && d2 >= 0. && d6 <= 0. && d2 - d6 > 0.) { const double w = d2 / (d2 - d6); return done(1. - w, 0., w); }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0. && d4 - d3 >= 0. && d5 - d6 >= 0. && (d4 - d3) + (d5 - d6) > 0.) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return done(0., 1. - w, w);
  }
  const double sum = va + vb + vc;
  if (sum > 0. && std::isfinite(sum)) return done(va / sum, vb / sum, vc / sum);
  // Degenerate: the nearest point of the three sides.
  Sheet_location best;
  for (int k = 0; k < 3; ++k)
    if (const Sheet_location l = closest_on_side(p, {a, b, c}, k); l.distance < best.distance) best = l;
  return best;
}

/// Closest points on the reference surface that stay on the sheet of a given
/// face. A global closest point (an AABB tree) cannot tell apart two sheets
/// that touch in pose 0 (the lips of a shut mouth, fingers pressed together)
/// and may hand a point of one to the other, which tears it away in the poses
/// where they part. Here the search starts at a face known to be on the right
/// sheet and grows through shared vertices, over the faces that meet the ball
/// around p through that face's nearest point: the nearest point of the
/// connected piece of surface p lies over.
class Sheet_projector {
public:
  explicit Sheet_projector(const Triangle_geometry& d) : m_d(d), m_mark(d.number_of_faces(), 0) {}

  /// The length scale of the surface (see `Triangle_geometry::mesh_scale`).
  double mesh_scale() const { return m_d.mesh_scale; }

  /// The nearest point to p on the sheet of face `start` (any face when
  /// `start` names none: then every face is tried); another face must be
  /// nearer than start's by more than `tie` to be taken.
  Sheet_location closest(const Eigen::Vector3d& p, std::uint32_t start, double tie = 0.) const {
    if (start >= m_d.number_of_faces()) {
      Sheet_location best;
      for (std::uint32_t f = 0; f < m_d.number_of_faces(); ++f)
        if (const Sheet_location l = on_face(p, f); l.distance < best.distance) best = l;
      return best;
    }
    Sheet_location best = on_face(p, start);
    const double radius = best.distance * (1. + 1e-9) + 1e-12 * m_d.mesh_scale;
    for_each_face_near(p, start, radius, [&](const Sheet_location& l) {
      if (l.distance < best.distance - tie) best = l;
    });
    return best;
  }

  /// A point of the sheet moved onto the sharp edge or corner of the
  /// reference it lies within `radius` of (the meeting line or point of the
  /// planes of the faces within `radius`, each weighted by the area it can
  /// have inside the ball), so that a quad mesh keeps the edges of a box
  /// instead of cutting them. Left where it is on smooth or flat parts, and
  /// where the feature is farther than half the radius (it belongs to the next
  /// row of quad vertices).
  Sheet_location onto_feature(const Sheet_location& at, double radius) const {
    if (!(radius > 0.) || at.face >= m_d.number_of_faces()) return at;
    Plane_quadric planes;
    for_each_face_near(at.point, at.face, radius, [&](const Sheet_location& l) {
      if (m_d.degenerate[l.face]) return;
      const double disk = CGAL_PI * (radius * radius - l.distance * l.distance);
      planes.add(l.point, m_d.unit_normals[l.face], std::min(m_d.areas[l.face], disk));
    });
    int rank = 0;
    const Eigen::Vector3d x = planes.minimizer_near(at.point, sharp_feature_eigenvalue_ratio, rank);
    if (rank < 2 || (x - at.point).norm() > 0.5 * radius) return at;
    return closest(x, at.face);
  }

  /// Two planes at dihedral angle t with equal weights have eigenvalue ratio
  /// tan^2(t/2): 0.2 is t = 48 deg, while a smooth piece whose normals spread
  /// by s over the ball stays near s^2/12 (below 0.2 up to s = 90 deg).
  static constexpr double sharp_feature_eigenvalue_ratio = 0.2;


private:
  /// Visits (with p's nearest point on it) every face of the sheet of `start`
  /// within `radius` of p, reached from `start` through faces within it and
  /// shared vertices; `start` first, whatever its distance.
  template <typename Visit>
  void for_each_face_near(const Eigen::Vector3d& p, std::uint32_t start, double radius, Visit visit) const {
    if (++m_epoch == 0) { std::fill(m_mark.begin(), m_mark.end(), 0); m_epoch = 1; }
    m_queue.assign(1, start);
    m_mark[start] = m_epoch;
    visit(on_face(p, start));
    for (std::size_t i = 0; i < m_queue.size(); ++i) {
      const auto& t = m_d.triangles[m_queue[i]];
      for (int k = 0; k < 3; ++k)
        for (std::size_t j = m_d.vertex_face_offsets[t[k]]; j < m_d.vertex_face_offsets[t[k] + 1]; ++j) {
          const std::uint32_t g = m_d.vertex_faces[j];
          if (m_mark[g] == m_epoch) continue;
          m_mark[g] = m_epoch;
          const Sheet_location l = on_face(p, g);
          if (l.distance > radius) continue;
          m_queue.push_back(g);
          visit(l);
        }
    }
  }

  Sheet_location on_face(const Eigen::Vector3d& p, std::uint32_t f) const {
    const auto& t = m_d.triangles[f];
    Sheet_location l = closest_on_triangle(p, m_d.reference_points[t[0]], m_d.reference_points[t[1]], m_d.reference_points[t[2]]);
    l.face = f;
    return l;
  }

  const Triangle_geometry& m_d;
  // Search state, reused across calls (one projector per thread).
  mutable std::vector<std::uint32_t> m_mark, m_queue;
  mutable std::uint32_t m_epoch = 0;
};

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
