// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_LOEWNER_EXTREMUM_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_LOEWNER_EXTREMUM_H

#include <CGAL/Deformation_aware_quad_meshing/tangent_tensor.h>

#include <array>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {
namespace internal {

/// Relative violation under which G >= g counts as satisfied; it sits above
/// the barrier solver's accuracy so that re-streaming passes terminate.
constexpr double loewner_tolerance = 1e-9;

inline bool dominates(const Tangent_tensor& G, const Tangent_tensor& g, double tol = loewner_tolerance) {
  return G.max_ratio(g) <= 1. + tol;
}

/// min det G s.t. G >= A, G >= B in closed form: with A = L L, L^-1 B L^-1 =
/// Q D Q^T, the problem becomes G' >= I, G' >= D, solved by the diagonal
/// G' = max(I, D) (reflection symmetry plus concavity of log det in G^-1).
inline Tangent_tensor pair_upper_bound(const Tangent_tensor& A, const Tangent_tensor& B) {
  const Eigen::Matrix2d L = A.sqrt().matrix(), Li = L.inverse();
  const Tangent_tensor M(Eigen::Matrix2d(Li * B.matrix() * Li));
  double dmin, dmax;
  M.eigenvalues(dmin, dmax);
  const Eigen::Vector2d q1 = M.major_eigenvector(), q2(-q1.y(), q1.x());
  const Tangent_tensor Gp = Tangent_tensor::from_eigen(std::max(1., dmax), q1, std::max(1., dmin), q2);
  return Tangent_tensor(Eigen::Matrix2d(L * Gp.matrix() * L));
}

/// Barrier method for max log det X s.t. X <= C_j (X = G^-1, C_j = g_j^-1),
/// concave in X; damped Newton on the three entries of X for a decreasing
/// barrier weight. Exact up to a relative 1e-13 for any number of constraints.
inline Tangent_tensor barrier_upper_bound(const Tangent_tensor* g, std::size_t k) {
  std::vector<Eigen::Matrix2d> C(k);
  double scale = 0.;
  for (std::size_t j = 0; j < k; ++j) { C[j] = g[j].inverse().matrix(); scale += C[j].trace(); }
  scale /= 2. * double(k);
  double lmin = 1e300;
  for (auto& c : C) { c /= scale; lmin = std::min(lmin, Tangent_tensor(c).min_eigenvalue()); }
  Eigen::Matrix2d X = 0.5 * lmin * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d B[3] = {(Eigen::Matrix2d() << 1, 0, 0, 0).finished(), (Eigen::Matrix2d() << 0, 1, 1, 0).finished(),
                                (Eigen::Matrix2d() << 0, 0, 0, 1).finished()};
  auto positive = [](const Eigen::Matrix2d& m) { return m(0, 0) > 0. && m.determinant() > 0.; };
  auto objective = [&](const Eigen::Matrix2d& x, double mu) {
    double f = std::log(x.determinant());
    for (const auto& c : C) f += mu * std::log((c - x).determinant());
    return f;
  };
  for (double mu = 1.; mu > 1e-15; mu *= 0.05) {
    for (int it = 0; it < 60; ++it) {
      Eigen::Vector3d grad = Eigen::Vector3d::Zero();
      Eigen::Matrix3d hess = Eigen::Matrix3d::Zero();
      auto accumulate = [&](const Eigen::Matrix2d& M, double sign, double w) {
        const Eigen::Matrix2d Mi = M.inverse();
        Eigen::Matrix2d MB[3];
        for (int a = 0; a < 3; ++a) { MB[a] = Mi * B[a]; grad[a] += sign * w * MB[a].trace(); }
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) hess(a, b) -= w * (MB[a] * MB[b]).trace();
      };
      accumulate(X, 1., 1.);
      for (const auto& c : C) accumulate(c - X, -1., mu);
      const Eigen::Vector3d step = -hess.ldlt().solve(grad);
      const double decrement = grad.dot(step);
      if (!(decrement > 1e-22)) break;
      const Eigen::Matrix2d D = (Eigen::Matrix2d() << step[0], step[1], step[1], step[2]).finished();
      const double f0 = objective(X, mu);
      double t = 1.;
      for (; t > 1e-12; t *= 0.5) {
        const Eigen::Matrix2d Y = X + t * D;
        bool ok = positive(Y);
        for (std::size_t j = 0; ok && j < k; ++j) ok = positive(C[j] - Y);
        if (ok && objective(Y, mu) >= f0 + 0.25 * t * decrement) break;
      }
      if (t <= 1e-12) break;
      X += t * D;
    }
  }
  return Tangent_tensor(Eigen::Matrix2d(X.inverse() / scale));
}

/// Disk picture of 2x2 tensors: g = [[a+b, c], [c, a-b]] is the disk of centre
/// (b, c) and radius a, det g = a^2 - b^2 - c^2, and G >= g iff disk(g) lies in
/// disk(G). With three active constraints the optimum is therefore a circle
/// internally tangent to three circles (Apollonius' problem): two linear
/// equations give the centre as an affine function of the radius, one quadratic
/// gives the radius. Writes up to two candidates; returns how many.
inline int apollonius_upper_bounds(const Tangent_tensor& g1, const Tangent_tensor& g2, const Tangent_tensor& g3,
                                   Tangent_tensor out[2]) {
  auto disk = [](const Tangent_tensor& g) {
    return Eigen::Vector3d(0.5 * (g.xx - g.yy), g.xy, 0.5 * (g.xx + g.yy));
  };
  const Eigen::Vector3d d1 = disk(g1), d2 = disk(g2), d3 = disk(g3);
  // |p - p_j|^2 = (R - a_j)^2; subtracting j = 1 from j = 2, 3 gives M p = u + R w.
  Eigen::Matrix2d M;
  M << 2. * (d2.x() - d1.x()), 2. * (d2.y() - d1.y()), 2. * (d3.x() - d1.x()), 2. * (d3.y() - d1.y());
  auto sq = [](const Eigen::Vector3d& d) { return d.x() * d.x() + d.y() * d.y() - d.z() * d.z(); };
  const Eigen::Vector2d u(sq(d2) - sq(d1), sq(d3) - sq(d1));
  const Eigen::Vector2d w(2. * (d2.z() - d1.z()), 2. * (d3.z() - d1.z()));
  const double det = M.determinant();
  const double scale = M.cwiseAbs().maxCoeff();
  if (!(std::abs(det) > 1e-12 * scale * scale)) return 0;  // collinear centres: left to the barrier
  const Eigen::Matrix2d Mi = M.inverse();
  const Eigen::Vector2d p0 = Mi * u, q = Mi * w;
  const Eigen::Vector2d d = p0 - Eigen::Vector2d(d1.x(), d1.y());
  // |d + R q|^2 = (R - a1)^2
  const double A = q.squaredNorm() - 1., B = 2. * (d.dot(q) + d1.z()), C = d.squaredNorm() - d1.z() * d1.z();
  double roots[2];
  int n = 0;
  if (std::abs(A) < 1e-14 * (std::abs(B) + std::abs(C))) {
    if (B != 0.) roots[n++] = -C / B;
  } else {
    const double disc = B * B - 4. * A * C;
    if (disc < 0.) return 0;
    const double sdisc = std::sqrt(disc), t = -0.5 * (B + (B >= 0. ? sdisc : -sdisc));
    roots[n++] = t / A;
    if (t != 0.) roots[n++] = C / t;
  }
  int k = 0;
  const Eigen::Vector3d disks[3] = {d1, d2, d3};
  for (int r = 0; r < n; ++r) {
    double R = roots[r];
    if (!(R >= std::max(d1.z(), std::max(d2.z(), d3.z())) * (1. - 1e-12))) continue;
    Eigen::Vector2d p = p0 + R * q;
    // Nearly concentric disks make the elimination lose digits: a few Newton
    // steps on |p - p_j| = R - a_j restore them.
    for (int it = 0; it < 3; ++it) {
      Eigen::Matrix3d Jn;
      Eigen::Vector3d F;
      bool ok = true;
      for (int j = 0; j < 3; ++j) {
        const Eigen::Vector2d e = p - Eigen::Vector2d(disks[j].x(), disks[j].y());
        const double len = e.norm();
        if (!(len > 1e-300)) { ok = false; break; }
        F[j] = len - R + disks[j].z();
        Jn.row(j) << e.x() / len, e.y() / len, -1.;
      }
      if (!ok) break;
      const Eigen::Vector3d step = Jn.partialPivLu().solve(F);
      if (!step.allFinite()) break;
      p -= step.head<2>();
      R -= step[2];
    }
    out[k++] = Tangent_tensor(R + p.x(), p.y(), R - p.x());
  }
  return k;
}

/// The minimum-determinant G with G >= g_j for all j (Loewner order), i.e. the
/// exact solution of problem (3). At most three constraints are active at the
/// optimum: singletons, pairs and triples are tried in closed form, in that
/// order; the barrier method is the fallback for degenerate triples.
inline Tangent_tensor loewner_upper_bound(const Tangent_tensor* g, std::size_t k) {
  // Closed forms are exact only up to rounding, so every candidate is checked
  // with a small tolerance and the feasible one of least determinant wins
  // (in exact arithmetic the first feasible singleton or pair would already be optimal).
  auto feasible = [&](const Tangent_tensor& G) {
    for (std::size_t j = 0; j < k; ++j)
      if (!dominates(G, g[j], 1e-11)) return false;  // well below loewner_tolerance
    return true;
  };
  bool found = false;
  Tangent_tensor best;
  auto consider = [&](const Tangent_tensor& G) {
    if (G.determinant() > 0. && G.xx > 0. && (!found || G.determinant() < best.determinant()) && feasible(G)) {
      best = G;
      found = true;
    }
  };
  for (std::size_t j = 0; j < k; ++j) consider(g[j]);
  for (std::size_t a = 0; a < k; ++a)
    for (std::size_t b = a + 1; b < k; ++b) consider(pair_upper_bound(g[a], g[b]));
  for (std::size_t a = 0; a < k; ++a)
    for (std::size_t b = a + 1; b < k; ++b)
      for (std::size_t c = b + 1; c < k; ++c) {
        Tangent_tensor candidates[2];
        const int n = apollonius_upper_bounds(g[a], g[b], g[c], candidates);
        for (int m = 0; m < n; ++m) consider(candidates[m]);
      }
  if (found) return best;
  return barrier_upper_bound(g, k);  // degenerate configurations (collinear disk centres)
}

/// Streaming state of one face for the exact extremum: the current optimum and
/// the constraints that support it (at most three), so memory does not grow
/// with the number of poses.
struct Loewner_support {
  Tangent_tensor G;
  std::array<Tangent_tensor, 3> support;
  unsigned char size = 0;

  /// Returns true when g was violated and G moved.
  bool insert(const Tangent_tensor& g) {
    if (size > 0 && dominates(G, g)) return false;
    // Candidates: the support and g, without constraints another one dominates
    // (near-duplicates, common for rigidly moving parts, would crowd the support).
    std::array<Tangent_tensor, 4> all;
    std::size_t k = 0;
    for (unsigned char j = 0; j < size; ++j)
      if (!dominates(g, support[j], 1e-12)) all[k++] = support[j];
    all[k++] = g;
    G = loewner_upper_bound(all.data(), k);
    // Keep the (at most three) tightest constraints: those with ratio ~ 1.
    std::array<std::pair<double, std::size_t>, 4> ratio;
    for (std::size_t j = 0; j < k; ++j) ratio[j] = {-G.max_ratio(all[j]), j};
    std::sort(ratio.begin(), ratio.begin() + k);
    size = 0;
    for (std::size_t j = 0; j < k && size < 3; ++j)
      if (-ratio[j].first > 1. - 1e-6) support[size++] = all[ratio[j].second];
    if (size == 0) support[size++] = all[ratio[0].second];
    return true;
  }
};

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
