// Extremal combiners (section 4.1, Appendix A, the exact extremum) and 4-RoSy averaging (section 5).
#include "test_meshes.h"

using namespace daqm_test;
using DAQM::Tangent_tensor;

namespace {

/// Streams per-face metric lists through a combiner, pass after pass.
template <typename Combiner>
std::vector<Tangent_tensor> combine(Combiner& c, const std::vector<std::vector<Tangent_tensor>>& g) {
  c.begin(g.size());
  for (unsigned pass = 0;; ++pass) {
    c.begin_pass(pass);
    std::size_t poses = 0;
    for (const auto& face : g) poses = std::max(poses, face.size());
    for (std::size_t i = 0; i < poses; ++i)
      if (c.uses_pose(i, pass))
        for (std::size_t f = 0; f < g.size(); ++f)
          if (i < g[f].size()) c.add(f, i, g[f][i]);
    if (!c.end_pass()) break;
  }
  std::vector<Tangent_tensor> out;
  for (std::size_t f = 0; f < g.size(); ++f) out.push_back(c.result(f));
  return out;
}

Eigen::Vector2d unit(double a) { return {std::cos(a), std::sin(a)}; }

/// Brute-force reference for the exact maximum: G(v,v) >= max_j g_j(v,v) on K
/// sampled directions is a set of linear constraints on the entries of G, and
/// log det is concave, so the minimum lies at a vertex of that polyhedron:
/// enumerate all triples of tight directions, keep the feasible ones.
Tangent_tensor brute_force_upper_bound(const std::vector<Tangent_tensor>& g, int K = 90) {
  std::vector<Eigen::Vector3d> row(K);
  std::vector<double> m(K, 0.);
  for (int k = 0; k < K; ++k) {
    const Eigen::Vector2d v = unit(CGAL_PI * k / K);
    row[k] = Eigen::Vector3d(v.x() * v.x(), 2. * v.x() * v.y(), v.y() * v.y());
    for (const auto& gj : g) m[k] = std::max(m[k], gj(v));
  }
  Tangent_tensor best;
  double best_det = 1e300;
  for (int a = 0; a < K; ++a)
    for (int b = a + 1; b < K; ++b)
      for (int c = b + 1; c < K; ++c) {
        Eigen::Matrix3d A;
        A << row[a].transpose(), row[b].transpose(), row[c].transpose();
        const Eigen::Vector3d x = A.partialPivLu().solve(Eigen::Vector3d(m[a], m[b], m[c]));
        const Tangent_tensor G(x[0], x[1], x[2]);
        const double det = G.determinant();
        if (!(G.xx > 0. && det > 0.) || det >= best_det) continue;
        bool feasible = true;
        for (int k = 0; k < K && feasible; ++k) feasible = row[k].dot(x) >= m[k] * (1. - 1e-12);
        if (feasible) { best = G; best_det = det; }
      }
  return best;
}

std::vector<std::vector<Tangent_tensor>> random_sets(std::mt19937& rng, std::size_t faces, std::size_t poses, double spread = 2.) {
  std::vector<std::vector<Tangent_tensor>> g(faces);
  for (auto& f : g)
    for (std::size_t i = 0; i < poses; ++i) f.push_back(random_metric(rng, spread));
  return g;
}

} // namespace

TEST(ApproximateMaximum, OfOnePoseOrOfPosesAllAlikeIsThatMetricToTheBit) {
  // A copy of pose 0 must not change the mesh: the whole pipeline is
  // sensitive to the last bit of G (QuadMesh.APoseEqualToPoseZero...). The
  // eigen-composition of equation (4) rounds; the average plus its gains
  // does not where there are none.
  std::mt19937 rng(3);
  std::vector<std::vector<Tangent_tensor>> one, two;  // (a sum of three rounds: the average itself is then off)
  for (int f = 0; f < 300; ++f) {
    const Tangent_tensor g = random_metric(rng);
    one.push_back({g});
    two.push_back({g, g});
  }
  for (const auto* set : {&one, &two}) {
    DAQM::Approximate_maximum_combiner c;
    const auto G = combine(c, *set);
    std::size_t rounded = 0;
    for (std::size_t f = 0; f < G.size(); ++f) {
      const Tangent_tensor& g = (*set)[f][0];
      rounded += G[f].xx != g.xx || G[f].xy != g.xy || G[f].yy != g.yy;
    }
    EXPECT_EQ(rounded, 0u) << set->front().size() << " poses";
  }
}

TEST(ApproximateMaximum, ExactInPrincipalDirectionsAndBoundedByTwo) {
  std::mt19937 rng(1);
  const auto g = random_sets(rng, 400, 5);
  DAQM::Approximate_maximum_combiner c;
  const auto G = combine(c, g);
  std::uniform_real_distribution<double> angle(0., 6.3);
  double worst_ratio = 0.;
  for (std::size_t f = 0; f < g.size(); ++f) {
    Tangent_tensor avg;
    for (const auto& gi : g[f]) avg += gi * (1. / double(g[f].size()));
    const Eigen::Vector2d da = avg.major_eigenvector(), db(-da.y(), da.x());
    for (const Eigen::Vector2d& d : {da, db}) {
      double mx = 0.;
      for (const auto& gi : g[f]) mx = std::max(mx, gi(d));
      EXPECT_NEAR(G[f](d), mx, 1e-12 * mx);
    }
    for (int k = 0; k < 200; ++k) {
      const Eigen::Vector2d v = unit(angle(rng));
      double mx = 0.;
      for (const auto& gi : g[f]) mx = std::max(mx, gi(v));
      worst_ratio = std::max(worst_ratio, mx / G[f](v));
    }
  }
  EXPECT_LT(worst_ratio, 2.);
  EXPECT_GT(worst_ratio, 1.05);  // the approximation is not exact in general: the test can see it

  DAQM::Approximate_maximum_combiner conservative(true);
  const auto Gc = combine(conservative, g);
  for (std::size_t f = 0; f < g.size(); ++f) {
    EXPECT_LE(conservative.conservative_factor(f), 2.);
    for (const auto& gi : g[f]) EXPECT_LE(Gc[f].max_ratio(gi), 1. + 1e-9);
  }
}

TEST(ExactMaximum, DominatesEveryMetricAndBeatsTheConservativeApproximation) {
  std::mt19937 rng(2);
  for (std::size_t poses : {1u, 2u, 3u, 7u, 40u}) {
    const auto g = random_sets(rng, 300, poses);
    DAQM::Exact_maximum_combiner exact;
    DAQM::Approximate_maximum_combiner approx(true);
    const auto G = combine(exact, g), Ga = combine(approx, g);
    EXPECT_EQ(exact.unconverged_faces(), 0u);
    for (std::size_t f = 0; f < g.size(); ++f) {
      for (const auto& gi : g[f]) {
        const Eigen::Matrix2d diff = (G[f] - gi).matrix();
        EXPECT_GE(Tangent_tensor(diff).min_eigenvalue(), -1e-8 * gi.max_eigenvalue()) << poses << " poses";
      }
      EXPECT_LE(G[f].determinant(), Ga[f].determinant() * (1. + 1e-12));
    }
  }
}

TEST(ExactMaximum, PairClosedFormAgreesWithTheBarrierSolver) {
  std::mt19937 rng(3);
  for (int k = 0; k < 300; ++k) {
    const Tangent_tensor g[2] = {random_metric(rng), random_metric(rng)};
    const Tangent_tensor closed = DAQM::internal::pair_upper_bound(g[0], g[1]);
    const Tangent_tensor barrier = DAQM::internal::barrier_upper_bound(g, 2);
    EXPECT_LT((closed.matrix() - barrier.matrix()).norm(), 1e-8 * closed.matrix().norm());
    // Both constraints are tight along some direction unless one dominates the other.
    for (int j = 0; j < 2; ++j)
      if (g[1 - j].max_ratio(g[j]) > 1.) EXPECT_GE(closed.max_ratio(g[j]), 1. - 1e-9);
  }
}

TEST(ExactMaximum, AgreesWithABruteForceEnclosingEllipse) {
  std::mt19937 rng(4);
  for (int k = 0; k < 12; ++k) {
    std::vector<std::vector<Tangent_tensor>> g = random_sets(rng, 1, 3 + k % 5, 1.);
    DAQM::Exact_maximum_combiner exact;
    const Tangent_tensor G = combine(exact, g)[0];
    const Tangent_tensor B = brute_force_upper_bound(g[0]);
    // Sampled directions relax the constraints: B's determinant is a little lower, by O(h^2).
    EXPECT_LT((G.matrix() - B.matrix()).norm(), 1e-2 * G.matrix().norm()) << "case " << k;
    EXPECT_GE(G.determinant(), B.determinant() * (1. - 1e-9)) << "case " << k;
    EXPECT_LT(G.determinant(), B.determinant() * (1. + 1e-2)) << "case " << k;
  }
}

TEST(ExactMaximum, KnownSolutions) {
  // Dominance: the largest metric wins.
  std::vector<std::vector<Tangent_tensor>> g = {{Tangent_tensor(1, 0, 1), Tangent_tensor(3, 0.5, 2)}};
  DAQM::Exact_maximum_combiner exact;
  EXPECT_LT((combine(exact, g)[0].matrix() - g[0][1].matrix()).norm(), 1e-12);
  // Diagonal pair: max of the diagonals.
  g = {{Tangent_tensor(4, 0, 1), Tangent_tensor(1, 0, 9)}};
  EXPECT_LT((combine(exact, g)[0].matrix() - Tangent_tensor(4, 0, 9).matrix()).norm(), 1e-12);
  // Stretches diag(4, 1/4) at 0, 60 and 120 degrees: the set is invariant under 60-degree
  // rotations and the optimum is unique, so G = c I, and c I >= g_k iff c >= 4.
  g = {{}};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d a = unit(k * CGAL_PI / 3.), b(-a.y(), a.x());
    g[0].push_back(Tangent_tensor::from_eigen(4., a, 0.25, b));
  }
  const Tangent_tensor G = combine(exact, g)[0];
  EXPECT_NEAR(G.xy, 0., 1e-9);
  EXPECT_NEAR(G.xx, G.yy, 1e-9);
  // Isotropic cI dominates a metric with eigenvalue 4 iff c >= 4, and c = 4 suffices.
  EXPECT_NEAR(G.xx, 4., 1e-9);
}

TEST(Minimum, IsDominatedByEveryMetricAndMaximal) {
  std::mt19937 rng(5);
  const auto g = random_sets(rng, 200, 6);
  DAQM::Minimum_combiner mn;
  DAQM::Exact_maximum_combiner mx;
  DAQM::Blend_combiner blend(0.25);
  const auto Gmin = combine(mn, g), Gmax = combine(mx, g), Gb = combine(blend, g);
  for (std::size_t f = 0; f < g.size(); ++f) {
    bool tight = false;
    for (const auto& gi : g[f]) {
      EXPECT_LE(gi.max_ratio(Gmin[f]), 1. + 1e-8);  // Gmin <= gi, within the solver tolerance 1e-9
      tight |= gi.max_ratio(Gmin[f]) > 1. - 1e-7;
    }
    EXPECT_TRUE(tight);
    EXPECT_LT((Gb[f].matrix() - (0.25 * Gmax[f].matrix() + 0.75 * Gmin[f].matrix())).norm(), 1e-12 * Gmax[f].matrix().norm());
  }
}

TEST(Streaming, OrderOfPosesDoesNotMatter) {
  Poses poses = DAQM::make_arm_poses(6);
  Mesh& mesh = poses.reference_mesh();
  Face_maps maps(mesh);
  auto run = [&](const auto& range, const std::string& combiner, auto metric) {
    DAQM::Any_combiner c(combiner);
    DAQM::compute_deformation_metric(mesh, range, metric, c, DAQM::No_guidance(), maps.metric, maps.guidance);
    std::vector<Eigen::Matrix3d> out;
    for (Face f : mesh.faces()) out.push_back(maps.metric[f]);
    return out;
  };
  const Permuted_poses<Poses> forward{poses, {0, 1, 2, 3, 4, 5}}, shuffled{poses, {0, 4, 2, 5, 1, 3}},
      reversed{poses, {5, 4, 3, 2, 1, 0}};
  for (const std::string combiner : {"average", "max", "exact-max", "min"}) {
    const auto a = run(forward, combiner, DAQM::Euclidean_metric());
    for (const auto* other : {&shuffled, &reversed}) {
      if (other == &reversed && combiner == "reference") continue;
      const auto b = run(*other, combiner, DAQM::Euclidean_metric());
      double worst = 0.;
      for (std::size_t f = 0; f < a.size(); ++f) worst = std::max(worst, (a[f] - b[f]).norm() / a[f].norm());
      EXPECT_LT(worst, 1e-9) << combiner;
    }
  }
}

TEST(Streaming, ResultDoesNotDependOnTheThreadCount) {
  Poses poses = DAQM::make_arm_poses(5);
  Mesh& mesh = poses.reference_mesh();
  Face_maps maps(mesh);
  std::vector<std::vector<Eigen::Matrix3d>> out;
  for (int threads : {1, 2, 0}) {
    DAQM::Exact_maximum_combiner c;
    DAQM::compute_deformation_metric(mesh, poses, DAQM::Shape_operator_metric(), c, DAQM::Curvature_guidance(),
                                     maps.metric, maps.guidance, DAQM::parameters::number_of_threads(threads));
    out.emplace_back();
    for (Face f : mesh.faces()) out.back().push_back(maps.metric[f]);
  }
  for (std::size_t k = 1; k < out.size(); ++k)
    for (std::size_t f = 0; f < out[0].size(); ++f) ASSERT_EQ(out[0][f], out[k][f]) << "face " << f;
}

TEST(RosyAveraging, QuarterTurnsAreTheSameDirection) {
  DAQM::Rosy_guidance_accumulator acc;
  acc.begin(3);
  const Eigen::Vector2d d = 2. * unit(0.3);
  acc.add(0, d);
  acc.add(0, Eigen::Vector2d(-d.y(), d.x()));  // d rotated by 90 degrees
  auto [dir, w] = acc.result(0);
  EXPECT_NEAR(std::cos(4. * (std::atan2(dir.y(), dir.x()) - 0.3)), 1., 1e-12);
  EXPECT_NEAR(w, 2., 1e-12);
  // Conflicting directions 45 degrees apart with equal weights cancel; unequal ones attenuate.
  acc.add(1, unit(0.3));
  acc.add(1, unit(0.3 + CGAL_PI / 4.));
  EXPECT_NEAR(acc.result(1).second, 0., 1e-12);
  acc.add(2, 3. * unit(0.3));
  acc.add(2, 1. * unit(0.3 + CGAL_PI / 4.));
  EXPECT_NEAR(acc.result(2).second, 1., 1e-12);  // (3 - 1) / 2
  const Eigen::Vector2d d2 = acc.result(2).first;
  EXPECT_NEAR(std::cos(4. * (std::atan2(d2.y(), d2.x()) - 0.3)), 1., 1e-12);
}

TEST(Complexity, ScalesWithSqrtDetAndNormalises) {
  Mesh mesh = make_plane(8, 2.);  // area 4
  Face_maps maps(mesh);
  for (Face f : mesh.faces()) maps.metric[f] = Eigen::Vector3d(4., 9., 0.).asDiagonal();  // sqrt det = 6
  EXPECT_NEAR(DAQM::metric_complexity(mesh, maps.metric), 24., 1e-12);
  const double s = DAQM::normalize_metric_complexity(mesh, maps.metric, 12.);
  EXPECT_NEAR(s, 0.5, 1e-12);
  EXPECT_NEAR(DAQM::metric_complexity(mesh, maps.metric), 12., 1e-12);
}

TEST(StretchCap, ClampsTheStretchRelativeToPoseZeroAndLeavesTheRestToTheBit) {
  // Pose 0's metric an anisotropic g_0 = R diag(1, 4) R^T; pose 1 stretches face 0
  // by 10 along g_0's first axis (relative eigenvalue 100) and face 1 by 1.5 (2.25).
  const Eigen::Vector2d a = unit(0.4), b = unit(0.4 + CGAL_PI / 2.);
  const Tangent_tensor g0 = Tangent_tensor::from_eigen(1., a, 4., b);
  const Eigen::Matrix2d root = g0.sqrt().matrix();
  auto relative = [&](double s, double t) {  // g_0^{1/2} diag(s^2, t^2) g_0^{1/2} in g_0's eigenbasis
    const Eigen::Matrix2d d = Tangent_tensor::from_eigen(s * s, a, t * t, b).matrix();
    return Tangent_tensor(Eigen::Matrix2d(root * d * root));
  };
  const std::vector<std::vector<Tangent_tensor>> g = {{g0, relative(10., 1.)}, {g0, relative(1.5, 1.)}};
  DAQM::Exact_maximum_combiner plain;
  const std::vector<Tangent_tensor> uncapped = combine(plain, g);
  DAQM::Stretch_capped_combiner<DAQM::Exact_maximum_combiner> capped(DAQM::Exact_maximum_combiner(), 2.);
  const std::vector<Tangent_tensor> out = combine(capped, g);
  // Face 0: stretch 10 along a becomes 2, the other direction stays g_0's.
  const Tangent_tensor expected = relative(2., 1.);
  EXPECT_NEAR(out[0].xx, expected.xx, 1e-9);
  EXPECT_NEAR(out[0].xy, expected.xy, 1e-9);
  EXPECT_NEAR(out[0].yy, expected.yy, 1e-9);
  EXPECT_NEAR(out[0](a), 4. * g0(a), 1e-9);
  EXPECT_NEAR(out[0](b), g0(b), 1e-9);
  // Face 1: within the cap, the inner result to the bit.
  EXPECT_EQ(out[1].xx, uncapped[1].xx);
  EXPECT_EQ(out[1].xy, uncapped[1].xy);
  EXPECT_EQ(out[1].yy, uncapped[1].yy);
  // Off (cap 0): the inner result everywhere, and pose 0 is not asked for more than the inner needs.
  DAQM::Stretch_capped_combiner<DAQM::Reference_combiner> off(DAQM::Reference_combiner(), 0.);
  EXPECT_FALSE(off.uses_pose(1, 0));
  DAQM::Stretch_capped_combiner<DAQM::Exact_maximum_combiner> none(DAQM::Exact_maximum_combiner(), 0.);
  const std::vector<Tangent_tensor> same = combine(none, g);
  for (std::size_t f = 0; f < 2; ++f) {
    EXPECT_EQ(same[f].xx, uncapped[f].xx);
    EXPECT_EQ(same[f].yy, uncapped[f].yy);
  }
}
