// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_LATTICE_FRAME_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_LATTICE_FRAME_H

#include <CGAL/Deformation_aware_quad_meshing/rosy_field.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/parallel.h>

namespace CGAL {
namespace Deformation_aware_quad_meshing {
namespace internal {

/// std::round (halves away from zero), bit for bit, without its library call:
/// the position field rounds four lattice coordinates per neighbour per sweep,
/// and without SSE4.1 the call was 3 % of a remesh at 844k triangles. The
/// truncation is exact below 2^52 and x - t is exact (Sterbenz).
inline double round_half_away(double x) {
  if (!(std::abs(x) < 4503599627370496.)) return std::round(x);  // NaN, infinities, integers already
  const double t = double(static_cast<long long>(x));
  const double f = x - t;
  return f >= 0.5 ? t + 1. : f <= -0.5 ? t - 1. : std::copysign(t, x);
}

/// The local lattice of vertex i: q + h (a o + b R_g(o, 1)), a, b integers,
/// spanned by the g-cross (section 6.1: T_g is an oblique lattice in world space).
struct Lattice_frame {
  Eigen::Vector3d origin, normal;
  Eigen::Matrix<double, 3, 2> basis;      // h o, h o_perp (world)
  Eigen::Matrix<double, 2, 3> inverse;    // lattice coordinates of a tangent vector

  Lattice_frame() = default;
  Lattice_frame(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::Vector3d& o,
                const Eigen::Vector3d& o_perp, double h)
      : Lattice_frame(p, n, (Eigen::Matrix<double, 3, 2>() << h * o, h * o_perp).finished()) {}
  /// From the steps alone (the integer step keeps only those per vertex).
  Lattice_frame(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::Matrix<double, 3, 2>& steps)
      : origin(p), normal(n), basis(steps) {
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
    return basis * Eigen::Vector2d(round_half_away(c.x()), round_half_away(c.y()));
  }
  Eigen::Vector2d coordinates(const Eigen::Vector3d& d) const { return inverse * d; }
  /// Integer lattice offset from this vertex's lattice point q to another
  /// lattice point seen in this plane.
  Eigen::Vector2i offset(const Eigen::Vector3d& q, const Eigen::Vector3d& other) const {
    const Eigen::Vector2d c = inverse * (project(other) - q);
    return {int(std::lround(c.x())), int(std::lround(c.y()))};
  }
};

/// Whether the boundary tangents at a vertex make a corner (the position is then pinned).
inline bool is_corner(const Boundary_tangents& t) { return is_line_corner(t[0], t[1]); }

/// The local lattice of vertex i of a level for its cross representative o.
inline Lattice_frame lattice_frame(const Hierarchy_level& l, std::size_t i, const Eigen::Vector3d& o, double h) {
  return Lattice_frame(l.position[i], l.normal[i], o, quarter_turn(rosy_vertex(l.normal[i], l.metric[i].matrix()), o), h);
}

/// Lattice frames of a level: the local lattice of every vertex (in
/// parallel: every level's frames are made again in each sizing attempt).
inline std::vector<Lattice_frame> lattice_frames(const Hierarchy_level& l, const std::vector<Eigen::Vector3d>& cross,
                                                 double h) {
  std::vector<Lattice_frame> frames(l.size());
  parallel_for_each_index(l.size(), 0, [&](std::size_t i) { frames[i] = lattice_frame(l, i, cross[i], h); });
  return frames;
}

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
