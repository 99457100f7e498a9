// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_EXTREMAL_COMBINERS_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_EXTREMAL_COMBINERS_H

#include <CGAL/Deformation_aware_quad_meshing/internal/loewner_extremum.h>

#include <atomic>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// \ingroup PkgDAQMRef
/// \name Models of the `ExtremalCombiner` concept (doc/concepts.md).
/// A combiner receives the pulled-back metrics g_0i one pose at a time, in
/// passes over the pose stream; memory is O(faces) whatever the number of
/// poses. `add()` may run concurrently for distinct faces.
/// @{

/// The static baseline: g_0 alone (pose 0 must be streamed).
class Reference_combiner {
public:
  /// Makes room for `faces` faces.
  void begin(std::size_t faces) { m_g.assign(faces, Tangent_tensor()); }
  /// Pose 0 only, in the one pass.
  bool uses_pose(std::size_t pose, unsigned) const { return pose == 0; }
  /// Nothing to prepare.
  void begin_pass(unsigned) {}
  /// Keeps g of face `f` if `pose` is 0.
  void add(std::size_t f, std::size_t pose, const Tangent_tensor& g) { if (pose == 0) m_g[f] = g; }
  /// One pass: always `false`.
  bool end_pass() { return false; }
  /// g_0 of face `f`.
  Tangent_tensor result(std::size_t f) const { return m_g[f]; }
  /// The name the tools use, "reference".
  static const char* name() { return "reference"; }

private:
  std::vector<Tangent_tensor> m_g;
};

/// Average metric, equation (1), over the poses that contributed to the face.
class Average_combiner {
public:
  /// Makes room for `faces` faces.
  void begin(std::size_t faces) { m_sum.assign(faces, Tangent_tensor()); m_count.assign(faces, 0); }
  /// Every pose.
  bool uses_pose(std::size_t, unsigned) const { return true; }
  /// Nothing to prepare.
  void begin_pass(unsigned) {}
  /// Adds g to the sum of face `f`.
  void add(std::size_t f, std::size_t, const Tangent_tensor& g) { m_sum[f] += g; ++m_count[f]; }
  /// One pass: always `false`.
  bool end_pass() { return false; }
  /// The mean of the tensors added to face `f` (zero if none).
  Tangent_tensor result(std::size_t f) const {
    return m_count[f] ? m_sum[f] * (1. / double(m_count[f])) : Tangent_tensor();
  }
  /// The name the tools use, "average".
  static const char* name() { return "average"; }

private:
  std::vector<Tangent_tensor> m_sum;
  std::vector<unsigned> m_count;
};

/// The paper's approximate maximum, equation (4): eigenvectors of the average,
/// eigenvalues lambda_a/b = max_i g_0i(d_a/b, d_a/b). Pass 0 averages, pass 1
/// takes the maxima; with `conservative`, pass 2 finds c = max_i lambda_max(G^-1 g_0i)
/// (<= 2 by Appendix A) and the result is c G, which dominates every g_0i.
class Approximate_maximum_combiner {
public:
  /// With `conservative`, a third pass scales the result to dominate every g_0i.
  explicit Approximate_maximum_combiner(bool conservative = false) : m_conservative(conservative) {}
  /// Makes room for `faces` faces.
  void begin(std::size_t faces) {
    m_average.begin(faces);
    m_direction.assign(faces, Eigen::Vector2d::UnitX());
    m_max.assign(faces, Eigen::Vector2d::Zero());
    m_factor.assign(faces, 1.);
  }
  /// Every pose, in every pass.
  bool uses_pose(std::size_t, unsigned) const { return true; }
  /// Pass 0 averages, pass 1 takes maxima along the average's eigenvectors, pass 2 the conservative factor.
  void begin_pass(unsigned pass) { m_pass = pass; }
  /// Adds g of face `f` to what the current pass gathers.
  void add(std::size_t f, std::size_t pose, const Tangent_tensor& g) {
    if (m_pass == 0) return m_average.add(f, pose, g);
    if (m_pass == 1) {
      const Eigen::Vector2d a = m_direction[f], b(-a.y(), a.x());
      m_max[f] = m_max[f].cwiseMax(Eigen::Vector2d(g(a), g(b)));
      return;
    }
    m_factor[f] = std::max(m_factor[f], unscaled(f).max_ratio(g));
  }
  /// `true` after pass 0, and after pass 1 when conservative.
  bool end_pass() {
    if (m_pass == 0)
      for (std::size_t f = 0; f < m_direction.size(); ++f) m_direction[f] = m_average.result(f).major_eigenvector();
    return m_pass == 0 || (m_pass == 1 && m_conservative);
  }
  /// G of face `f`: eigenvalues the maxima along the average's eigenvectors, times the conservative factor.
  Tangent_tensor result(std::size_t f) const { return unscaled(f) * m_factor[f]; }
  /// The per-face factor c of the conservative scaling (1 when not requested).
  double conservative_factor(std::size_t f) const { return m_factor[f]; }
  /// The name the tools use, "max".
  static const char* name() { return "max"; }

private:
  /// The average plus what the maxima add along its eigenvectors: equation
  /// (4) up to rounding, and the average to the bit where no pose exceeds it
  /// (one pose, or poses all alike), so that such a set meshes as pose 0 does.
  Tangent_tensor unscaled(std::size_t f) const {
    const Eigen::Vector2d a = m_direction[f], b(-a.y(), a.x());
    const Tangent_tensor average = m_average.result(f);
    return average + Tangent_tensor::from_eigen(m_max[f].x() - average(a), a, m_max[f].y() - average(b), b);
  }
  bool m_conservative;
  unsigned m_pass = 0;
  Average_combiner m_average;
  std::vector<Eigen::Vector2d> m_direction, m_max;
  std::vector<double> m_factor;
};

/// Exact extremum of the Loewner order, beyond the paper. Maximum: the
/// minimum-determinant G with G >= g_0i for all i, i.e. the exact solution of
/// (3) (G(v,v) >= max_i g_0i(v,v) for all v is G - g_0i positive semidefinite).
/// Minimum: the maximum-determinant G <= g_0i, obtained as the inverse of the
/// maximum of the inverses. Each face keeps its optimum and at most three
/// supporting constraints; since a constraint dropped earlier can become
/// violated when the optimum moves, the poses are streamed again until a pass
/// changes nothing (or `max_passes` is reached; see `unconverged_faces()`).
template <bool Minimum>
class Exact_extremum_combiner {
public:
  /// Streams the poses at most `max_passes` times (at least 2).
  explicit Exact_extremum_combiner(unsigned max_passes = 8) : m_max_passes(std::max(2u, max_passes)) {}
  /// Makes room for `faces` faces.
  void begin(std::size_t faces) {
    m_state.assign(faces, internal::Loewner_support());
    m_changed.assign(faces, 0);
    m_unconverged = 0;
  }
  /// Every pose, in every pass.
  bool uses_pose(std::size_t, unsigned) const { return true; }
  /// Starts pass `pass`; the faces' change flags are cleared.
  void begin_pass(unsigned pass) { m_pass = pass; std::fill(m_changed.begin(), m_changed.end(), 0); }
  /// Adds the constraint G >= g (G <= g for the minimum) to face `f`.
  void add(std::size_t f, std::size_t, const Tangent_tensor& g) {
    if (m_state[f].insert(Minimum ? g.inverse() : g)) m_changed[f] = 1;
  }
  /// `true` while a pass changed the optimum of some face and `max_passes` is not reached.
  bool end_pass() {
    std::size_t changed = 0;
    for (char c : m_changed) changed += c;
    m_passes = m_pass + 1;
    if (m_pass == 0) return true;
    if (changed == 0) return false;
    if (m_passes >= m_max_passes) { m_unconverged = changed; return false; }
    return true;
  }
  /// The extremum of face `f` (zero if it got nothing).
  Tangent_tensor result(std::size_t f) const {
    const auto& s = m_state[f];
    if (s.size == 0) return Tangent_tensor();
    return Minimum ? s.G.inverse() : s.G;
  }
  /// Passes streamed so far.
  unsigned passes() const { return m_passes; }
  /// Faces still changing when `max_passes` stopped the streaming (0 when converged).
  std::size_t unconverged_faces() const { return m_unconverged; }
  /// The name the tools use, "exact-max" or "min".
  static const char* name() { return Minimum ? "min" : "exact-max"; }

private:
  unsigned m_max_passes, m_pass = 0, m_passes = 0;
  std::size_t m_unconverged = 0;
  std::vector<internal::Loewner_support> m_state;
  std::vector<char> m_changed;
};

using Exact_maximum_combiner = Exact_extremum_combiner<false>;
using Minimum_combiner = Exact_extremum_combiner<true>;

/// alpha G_max + (1 - alpha) G_min (section 8 suggests it where both stretching
/// and squeezing matter); both exact extrema are streamed side by side.
class Blend_combiner {
public:
  /// Weight `alpha` of the maximum; each extremum streams at most `max_passes` times.
  explicit Blend_combiner(double alpha = 0.5, unsigned max_passes = 8)
      : m_alpha(alpha), m_max(max_passes), m_min(max_passes) {}
  /// Makes room for `faces` faces.
  void begin(std::size_t faces) { m_max.begin(faces); m_min.begin(faces); m_max_done = m_min_done = false; }
  /// Every pose, in every pass.
  bool uses_pose(std::size_t, unsigned) const { return true; }
  /// Starts pass `pass` of the extrema not yet converged.
  void begin_pass(unsigned pass) {
    if (!m_max_done) m_max.begin_pass(pass);
    if (!m_min_done) m_min.begin_pass(pass);
  }
  /// Adds g of face `f` to both extrema still streaming.
  void add(std::size_t f, std::size_t pose, const Tangent_tensor& g) {
    if (!m_max_done) m_max.add(f, pose, g);
    if (!m_min_done) m_min.add(f, pose, g);
  }
  /// `true` while one of the extrema needs another pass.
  bool end_pass() {
    if (!m_max_done) m_max_done = !m_max.end_pass();
    if (!m_min_done) m_min_done = !m_min.end_pass();
    return !(m_max_done && m_min_done);
  }
  /// alpha G_max + (1 - alpha) G_min of face `f`.
  Tangent_tensor result(std::size_t f) const { return m_max.result(f) * m_alpha + m_min.result(f) * (1. - m_alpha); }
  /// The name the tools use, "blend".
  static const char* name() { return "blend"; }

private:
  double m_alpha;
  Exact_maximum_combiner m_max;
  Minimum_combiner m_min;
  bool m_max_done = false, m_min_done = false;
};

/// Any combiner with the stretch it passes on capped, beyond the paper: the
/// eigenvalues of G relative to g_0 (G's in the basis where pose 0's metric is
/// the identity) are clamped to [1 / s^2, s^2] for the cap s. A triangle that
/// some pose stretches hundreds of times (a sliver of the input) would ask for
/// cells that no static connectivity keeps in pose 0 and in that pose, and its
/// metric jumps against its neighbours'. Where no face exceeds the cap, G is
/// returned to the bit; a cap of 0 is off.
template <typename Combiner>
class Stretch_capped_combiner {
public:
  /// Caps `inner`'s result at stretch `cap` (0: off).
  Stretch_capped_combiner(Combiner inner, double cap) : m_inner(std::move(inner)), m_cap(cap) {}
  /// Makes room for `faces` faces, and for pose 0's metric when capped.
  void begin(std::size_t faces) {
    m_inner.begin(faces);
    m_g0.assign(m_cap > 0. ? faces : 0, Tangent_tensor());
  }
  /// What the inner combiner needs, and pose 0 in pass 0 when capped.
  bool uses_pose(std::size_t pose, unsigned pass) const {
    return m_inner.uses_pose(pose, pass) || (m_cap > 0. && pose == 0 && pass == 0);
  }
  /// Starts pass `pass` of the inner combiner.
  void begin_pass(unsigned pass) { m_pass = pass; m_inner.begin_pass(pass); }
  /// Keeps pose 0's g, and passes g on where the inner combiner takes it.
  void add(std::size_t f, std::size_t pose, const Tangent_tensor& g) {
    if (m_cap > 0. && pose == 0 && m_pass == 0) m_g0[f] = g;
    if (m_inner.uses_pose(pose, m_pass)) m_inner.add(f, pose, g);
  }
  /// Whether the inner combiner needs another pass.
  bool end_pass() { return m_inner.end_pass(); }
  /// The inner result of face `f`, capped.
  Tangent_tensor result(std::size_t f) const {
    const Tangent_tensor G = m_inner.result(f);
    if (!(m_cap > 0.) || !(m_g0[f].determinant() > 0.)) return G;
    const Eigen::Matrix2d root = m_g0[f].sqrt().matrix(), inverse_root = root.inverse();
    const Tangent_tensor relative(Eigen::Matrix2d(inverse_root * G.matrix() * inverse_root));
    double lo, hi;
    relative.eigenvalues(lo, hi);
    const double top = m_cap * m_cap;
    if (lo >= 1. / top && hi <= top) return G;
    const Tangent_tensor clamped =
        relative.map_eigenvalues([top](double l) { return std::min(std::max(l, 1. / top), top); });
    return Tangent_tensor(Eigen::Matrix2d(root * clamped.matrix() * root));
  }
  /// The inner combiner's name.
  const char* name() const { return m_inner.name(); }
  /// The inner combiner.
  const Combiner& inner() const { return m_inner; }

private:
  Combiner m_inner;
  double m_cap;
  unsigned m_pass = 0;
  std::vector<Tangent_tensor> m_g0;
};

/// @}

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
