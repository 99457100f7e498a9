// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_TANGENT_TENSOR_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_TANGENT_TENSOR_H

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// \ingroup PkgDAQMRef
/// A symmetric 2x2 tensor expressed in the orthonormal tangent frame of one
/// face (or vertex). Metrics g, shape operators S and their pullbacks are
/// all stored in this form; the frame is kept separately (`Tangent_frame`).
struct Tangent_tensor {
  /// @{
  /// Entries of the matrix [xx xy; xy yy] in the frame.
  double xx = 0., xy = 0., yy = 0.;
  /// @}

  /// The zero tensor.
  Tangent_tensor() = default;
  /// The tensor [a b; b c].
  Tangent_tensor(double a, double b, double c) : xx(a), xy(b), yy(c) {}
  /// The symmetric part of `m`.
  explicit Tangent_tensor(const Eigen::Matrix2d& m)
      : xx(m(0, 0)), xy(0.5 * (m(0, 1) + m(1, 0))), yy(m(1, 1)) {}

  /// s times the identity.
  static Tangent_tensor identity(double s = 1.) { return {s, 0., s}; }
  /// `lambda_a * a a^T + lambda_b * b b^T` for orthonormal `a`, `b`.
  static Tangent_tensor from_eigen(double la, const Eigen::Vector2d& a, double lb,
                                   const Eigen::Vector2d& b) {
    return {la * a.x() * a.x() + lb * b.x() * b.x(), la * a.x() * a.y() + lb * b.x() * b.y(),
            la * a.y() * a.y() + lb * b.y() * b.y()};
  }

  /// As an Eigen matrix.
  Eigen::Matrix2d matrix() const { return (Eigen::Matrix2d() << xx, xy, xy, yy).finished(); }
  /// xx + yy.
  double trace() const { return xx + yy; }
  /// xx yy - xy^2.
  double determinant() const { return xx * yy - xy * xy; }
  /// g(u, v) = u^T g v
  double operator()(const Eigen::Vector2d& u, const Eigen::Vector2d& v) const {
    return u.x() * (xx * v.x() + xy * v.y()) + u.y() * (xy * v.x() + yy * v.y());
  }
  /// g(u, u) = u^T g u.
  double operator()(const Eigen::Vector2d& u) const { return (*this)(u, u); }

  /// Entrywise sum.
  Tangent_tensor operator+(const Tangent_tensor& o) const { return {xx + o.xx, xy + o.xy, yy + o.yy}; }
  /// Entrywise difference.
  Tangent_tensor operator-(const Tangent_tensor& o) const { return {xx - o.xx, xy - o.xy, yy - o.yy}; }
  /// Scaled by `s`.
  Tangent_tensor operator*(double s) const { return {s * xx, s * xy, s * yy}; }
  /// Adds `o` entrywise.
  Tangent_tensor& operator+=(const Tangent_tensor& o) { xx += o.xx; xy += o.xy; yy += o.yy; return *this; }

  /// Whether no entry is NaN or infinite.
  bool is_finite() const { return std::isfinite(xx) && std::isfinite(xy) && std::isfinite(yy); }

  /// Eigenvalues in increasing order, closed form for 2x2 symmetric matrices.
  void eigenvalues(double& lmin, double& lmax) const {
    const double h = 0.5 * (xx - yy), m = 0.5 * (xx + yy), d = std::sqrt(h * h + xy * xy);  // hypot is slow, no overflow risk here
    lmin = m - d;
    lmax = m + d;
  }
  /// The smaller eigenvalue.
  double min_eigenvalue() const { double a, b; eigenvalues(a, b); return a; }
  /// The larger eigenvalue.
  double max_eigenvalue() const { double a, b; eigenvalues(a, b); return b; }
  /// Unit eigenvector of the largest eigenvalue (any unit vector when isotropic).
  Eigen::Vector2d major_eigenvector() const {
    const double angle = 0.5 * std::atan2(2. * xy, xx - yy);
    return {std::cos(angle), std::sin(angle)};
  }
  /// Applies f to both eigenvalues, keeps the eigenvectors.
  template <typename F>
  Tangent_tensor map_eigenvalues(F f) const {
    double lmin, lmax;
    eigenvalues(lmin, lmax);
    const Eigen::Vector2d a = major_eigenvector(), b(-a.y(), a.x());
    return from_eigen(f(lmax), a, f(lmin), b);
  }
  /// The matrix inverse; the tensor must be invertible.
  Tangent_tensor inverse() const {
    const double d = determinant();
    return {yy / d, -xy / d, xx / d};
  }
  /// The positive semidefinite square root (negative eigenvalues taken as 0).
  Tangent_tensor sqrt() const { return map_eigenvalues([](double l) { return std::sqrt(std::max(l, 0.)); }); }
  /// |g|: the eigenvalues replaced by their absolute values.
  Tangent_tensor absolute() const { return map_eigenvalues([](double l) { return std::abs(l); }); }

  /// Congruence A^T g A: the pullback of g by the linear map A.
  Tangent_tensor pulled_back(const Eigen::Matrix2d& A) const {
    return Tangent_tensor(Eigen::Matrix2d(A.transpose() * matrix() * A));
  }
  /// Largest generalized eigenvalue of (other, *this), i.e. max_v other(v,v) / this(v,v)
  /// = lambda_max(this^-1 other); `*this` must be positive definite. Computed on
  /// L^-1 other L^-T (Cholesky this = L L^T) with hypot, which stays accurate when the
  /// two tensors nearly coincide (the quadratic formula would lose half the digits there).
  double max_ratio(const Tangent_tensor& other) const {
    double lmin, lmax;
    whitened(other).eigenvalues(lmin, lmax);
    return lmax;
  }
  /// Smallest generalized eigenvalue of (other, *this), min_v other(v,v) / this(v,v); see `max_ratio()`.
  double min_ratio(const Tangent_tensor& other) const {
    double lmin, lmax;
    whitened(other).eigenvalues(lmin, lmax);
    return lmin;
  }
  /// L^-1 other L^-T for the Cholesky factor L of *this.
  Tangent_tensor whitened(const Tangent_tensor& o) const {
    const double l11 = std::sqrt(xx), l21 = xy / l11, l22 = std::sqrt(determinant() / xx);
    // L^-1 = [1/l11, 0; -l21/(l11 l22), 1/l22]
    const double a = 1. / l11, c = -l21 / (l11 * l22), d = 1. / l22;
    const double m11 = a * a * o.xx;
    const double m12 = a * (c * o.xx + d * o.xy);
    const double m22 = c * c * o.xx + 2. * c * d * o.xy + d * d * o.yy;
    return {m11, m12, m22};
  }
};

/// \ingroup PkgDAQMRef
/// Orthonormal frame (e1, e2, n) of a tangent plane, in world coordinates.
struct Tangent_frame {
  /// @{
  /// The two tangent directions e1, e2 and the unit normal n (right-handed).
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX(), e2 = Eigen::Vector3d::UnitY(), n = Eigen::Vector3d::UnitZ();
  /// @}

  /// Frame whose e1 follows `first` projected onto the plane of normal `normal`.
  static Tangent_frame from_normal_and_tangent(const Eigen::Vector3d& normal, const Eigen::Vector3d& first) {
    Tangent_frame f;
    f.n = normal.normalized();
    Eigen::Vector3d t = first - first.dot(f.n) * f.n;
    if (t.squaredNorm() < 1e-24 * std::max(1., first.squaredNorm())) t = any_orthogonal(f.n);
    f.e1 = t.normalized();
    f.e2 = f.n.cross(f.e1);
    return f;
  }
  /// A unit vector orthogonal to `n`, chosen by a fixed rule.
  static Eigen::Vector3d any_orthogonal(const Eigen::Vector3d& n) {
    const Eigen::Vector3d a = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    return n.cross(a).normalized();
  }

  /// The frame coordinates of the tangent part of world vector `w`.
  Eigen::Vector2d local(const Eigen::Vector3d& w) const { return {e1.dot(w), e2.dot(w)}; }
  /// The world vector of frame coordinates `l`.
  Eigen::Vector3d world(const Eigen::Vector2d& l) const { return l.x() * e1 + l.y() * e2; }
  /// The 3x2 matrix [e1 e2].
  Eigen::Matrix<double, 3, 2> basis() const {
    Eigen::Matrix<double, 3, 2> b;
    b << e1, e2;
    return b;
  }
  /// The tensor as a symmetric 3x3 world tensor acting on tangent vectors (zero along n).
  Eigen::Matrix3d world(const Tangent_tensor& t) const {
    const Eigen::Matrix<double, 3, 2> b = basis();
    const Eigen::Matrix3d w = b * t.matrix() * b.transpose();
    return 0.5 * (w + w.transpose());  // exactly symmetric, as stored in field files
  }
  /// Restriction of a world 3x3 tensor to this tangent plane.
  Tangent_tensor local(const Eigen::Matrix3d& w) const {
    const Eigen::Matrix<double, 3, 2> b = basis();
    return Tangent_tensor(Eigen::Matrix2d(b.transpose() * w * b));
  }
};

/// Rotation taking unit normal `from` to unit normal `to` about their common
/// perpendicular (the discrete parallel transport between tangent planes).
inline Eigen::Matrix3d rotation_between_normals(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(from, to);
  return q.toRotationMatrix();
}

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
