// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_PLANE_QUADRIC_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_PLANE_QUADRIC_H

#include <Eigen/Dense>

namespace CGAL {
namespace Deformation_aware_quad_meshing {
namespace internal {

/// Weighted sum of squared distances to planes, E(x) = sum w (n.(x - p))^2 =
/// x'Ax - 2b'x + const (Garland-Heckbert). Near a sharp edge of the surface
/// the planes of its two sides meet in a line, near a corner in a point; its
/// well-determined directions say which.
struct Plane_quadric {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();

  void add(const Eigen::Vector3d& on_plane, const Eigen::Vector3d& unit_normal, double weight) {
    A += weight * unit_normal * unit_normal.transpose();
    b += weight * unit_normal.dot(on_plane) * unit_normal;
  }

  /// The minimizer of E nearest to x, in the directions where E is well
  /// determined (eigenvalues of A above `relative_threshold` times the
  /// largest; their count is `rank`), as in dual contouring. Planes that
  /// nearly agree (a flat or smooth piece) leave rank 1 and only move x onto
  /// their mean plane; two sides of a sharp edge give rank 2 and move x onto
  /// the edge line; a corner gives rank 3.
  Eigen::Vector3d minimizer_near(const Eigen::Vector3d& x, double relative_threshold, int& rank) const {
    rank = 0;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(A);
    const Eigen::Vector3d lambda = eigen.eigenvalues();  // ascending
    if (!(lambda[2] > 0.) || !lambda.allFinite()) return x;
    const Eigen::Vector3d residual = b - A * x;
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k)
      if (lambda[k] > relative_threshold * lambda[2]) {
        const Eigen::Vector3d e = eigen.eigenvectors().col(k);
        step += e * (e.dot(residual) / lambda[k]);
        ++rank;
      }
    return x + step;
  }
};

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
