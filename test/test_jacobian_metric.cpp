// Jacobian field, pullback, curvature and metric policies on analytic cases.
#include "test_meshes.h"

using namespace daqm_test;

namespace {

Eigen::Matrix3d test_affine() {
  Eigen::Matrix3d A;
  A << 1.7, 0.3, -0.2, 0.1, 0.6, 0.4, -0.3, 0.2, 1.2;
  return A;
}

} // namespace

TEST(JacobianField, AffinePoseGivesRestrictedGramMatrix) {
  Mesh mesh = make_sphere(1.3, 2);
  const Eigen::Matrix3d A = test_affine();
  const std::vector<Point> pose = deformed(mesh, [&](const Eigen::Vector3d& x) { return A * x; });
  Poses poses(mesh);
  poses.add_pose(pose, "affine");
  auto J = mesh.add_property_map<Face, Eigen::Matrix2d>("f:J").first;
  auto status = mesh.add_property_map<Face, DAQM::Face_pose_status>("f:s").first;
  const DAQM::Pose_face_counts counts = DAQM::face_jacobians(mesh, poses.pose_point_map(1), J, status);
  EXPECT_EQ(counts.valid, mesh.number_of_faces());
  Face_maps maps(mesh);
  for (Face f : mesh.faces()) {
    const Eigen::Matrix<double, 3, 2> F = maps.frame[f].basis();
    const Eigen::Matrix2d expected = F.transpose() * A.transpose() * A * F;
    const Eigen::Matrix2d got = J[f].transpose() * J[f];
    EXPECT_LT((got - expected).norm(), 1e-12 * expected.norm()) << "face " << std::size_t(f);
  }
  // Through the whole driver: average of g_00 = I and g_01 = A^T A (restricted), in world coordinates.
  DAQM::Average_combiner average;
  DAQM::compute_deformation_metric(mesh, poses, DAQM::Euclidean_metric(), average, DAQM::No_guidance(), maps.metric,
                                   maps.guidance);
  for (Face f : mesh.faces()) {
    const Eigen::Vector3d n = maps.frame[f].n;
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
    const Eigen::Matrix3d expected = 0.5 * (P + P * A.transpose() * A * P);
    EXPECT_LT((maps.metric[f] - expected).norm(), 1e-12 * expected.norm());
  }
}

TEST(JacobianField, VertexJacobiansOfAnAffinePlaneMap) {
  Mesh mesh = make_plane(6);
  Eigen::Matrix3d A;
  A << 2.0, 0.5, 0., -0.3, 1.1, 0., 0., 0., 1.;  // keeps the plane z = 0: vertex planes are face planes
  const std::vector<Point> pose = deformed(mesh, [&](const Eigen::Vector3d& x) { return A * x; });
  Poses poses(mesh);
  poses.add_pose(pose, "affine");
  auto Jv = mesh.add_property_map<Vertex, Eigen::Matrix2d>("v:J").first;
  DAQM::vertex_jacobians(mesh, poses.pose_point_map(1), Jv);
  for (Vertex v : mesh.vertices()) {
    const DAQM::Tangent_frame fr = DAQM::vertex_tangent_frame(Eigen::Vector3d::UnitZ());
    const Eigen::Matrix2d expected = fr.basis().transpose() * A.transpose() * A * fr.basis();
    EXPECT_LT((Jv[v].transpose() * Jv[v] - expected).norm(), 1e-12 * expected.norm());
    EXPECT_NEAR(Jv[v].determinant(), A.determinant(), 1e-12);
  }
}

TEST(JacobianField, VertexJacobiansRotateTangentPlanesOnCurvedMeshes) {
  // A uniform scaling by 2 of a sphere: every vertex Jacobian is 2 R with R a rotation.
  Mesh mesh = make_sphere(1., 2);
  Poses poses(mesh);
  poses.add_pose(deformed(mesh, [](const Eigen::Vector3d& x) { return 2. * x; }), "scaled");
  auto Jv = mesh.add_property_map<Vertex, Eigen::Matrix2d>("v:J").first;
  DAQM::vertex_jacobians(mesh, poses.pose_point_map(1), Jv);
  for (Vertex v : mesh.vertices()) {
    const Eigen::Matrix2d JtJ = Jv[v].transpose() * Jv[v];
    EXPECT_LT((JtJ - 4. * Eigen::Matrix2d::Identity()).norm(), 1e-9);
  }
}

TEST(MetricField, RigidMotionPosesGiveTheReferenceMetricForEveryCombiner) {
  Mesh mesh = make_sphere(1., 3);
  Poses poses(mesh);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  poses.add_pose(deformed(mesh, [&](const Eigen::Vector3d& x) { return R * x + Eigen::Vector3d(3, -1, 2); }), "rigid1");
  poses.add_pose(deformed(mesh, [&](const Eigen::Vector3d& x) { return R.transpose() * x; }), "rigid2");
  Face_maps maps(mesh);
  auto run = [&](auto metric, auto combiner) {
    DAQM::compute_deformation_metric(mesh, poses, metric, combiner, DAQM::No_guidance(), maps.metric, maps.guidance);
    std::vector<DAQM::Tangent_tensor> out;
    for (Face f : mesh.faces()) out.push_back(maps.local(f));
    return out;
  };
  for (const double tol : {1e-10, 1e-6}) {
    const bool shape = tol > 1e-8;  // jet fitting is rotation invariant only up to rounding in its PCA
    auto ref = shape ? run(DAQM::Shape_operator_metric(), DAQM::Reference_combiner())
                     : run(DAQM::Euclidean_metric(), DAQM::Reference_combiner());
    for (const std::string& name : DAQM::Any_combiner::names()) {  // the command line's list
      auto got = shape ? run(DAQM::Shape_operator_metric(), DAQM::Any_combiner(name))
                       : run(DAQM::Euclidean_metric(), DAQM::Any_combiner(name));
      double worst = 0.;
      for (std::size_t f = 0; f < got.size(); ++f)
        worst = std::max(worst, (got[f].matrix() - ref[f].matrix()).norm() / ref[f].matrix().norm());
      EXPECT_LT(worst, tol) << name << (shape ? " shape metric" : " euclidean metric");
    }
  }
}

TEST(RuntimeSelection, EveryListedNameIsAPolicyAndAnUnknownNameListsThem) {
  for (const std::string& name : DAQM::Any_pose_metric::names()) EXPECT_NO_THROW(DAQM::Any_pose_metric{name}) << name;
  for (const std::string& name : DAQM::Any_guidance::names()) EXPECT_NO_THROW(DAQM::Any_guidance{name}) << name;
  EXPECT_EQ(DAQM::Any_combiner::names().size(), std::variant_size_v<decltype(DAQM::Any_combiner::v)>);
  try {
    DAQM::Any_combiner c("maximum");
    ADD_FAILURE() << "an unknown combiner was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown combiner 'maximum' (choose reference|average|max|exact-max|min|blend)");
  }
}

TEST(Curvature, SphereOfRadiusR) {
  const double R = 2.5;
  Mesh mesh = make_sphere(R, 5);
  auto pc = mesh.add_property_map<Vertex, DAQM::Principal_curvatures>("v:pc").first;
  DAQM::estimate_principal_curvatures(mesh, pc);
  double worst = 0.;
  for (Vertex v : mesh.vertices()) {
    worst = std::max(worst, std::abs(std::abs(pc[v].k_max) * R - 1.));
    worst = std::max(worst, std::abs(std::abs(pc[v].k_min) * R - 1.));
    // Signed with respect to the outward vertex normal: the sphere bends away from it.
    EXPECT_LT(pc[v].k_max, 0.);
  }
  EXPECT_LT(worst, 0.02);
}

TEST(Curvature, CylinderAxisAndCircumference) {
  const double R = 0.8;
  const int around = 64, along = 40;
  Mesh mesh = make_cylinder(R, 4., around, along);
  auto pc = mesh.add_property_map<Vertex, DAQM::Principal_curvatures>("v:pc").first;
  DAQM::estimate_principal_curvatures(mesh, pc);
  std::size_t checked = 0;
  for (Vertex v : mesh.vertices()) {
    const int ring = int(std::size_t(v) / around);
    if (ring < 3 || ring > along - 3) continue;  // away from the boundary
    const DAQM::Principal_curvatures& c = pc[v];
    const bool max_is_circle = std::abs(c.k_max) > std::abs(c.k_min);
    const double k_circle = max_is_circle ? c.k_max : c.k_min, k_axis = max_is_circle ? c.k_min : c.k_max;
    const Eigen::Vector3d d_circle = max_is_circle ? c.d_max : c.d_min, d_axis = max_is_circle ? c.d_min : c.d_max;
    EXPECT_NEAR(std::abs(k_circle) * R, 1., 0.02);
    EXPECT_LT(std::abs(k_axis) * R, 0.02);
    EXPECT_GT(std::abs(d_axis.z()), 0.999);
    EXPECT_LT(std::abs(d_circle.z()), 0.02);
    ++checked;
  }
  EXPECT_GT(checked, 1000u);
}

TEST(MetricPolicies, ShapeOperatorMetricsOnACylinder) {
  const double R = 0.5;
  Mesh mesh = make_cylinder(R, 3., 64, 48);
  Poses poses(mesh);
  Face_maps maps(mesh);
  DAQM::Reference_combiner ref;
  const double eps_rel = 0.1;
  // Saliency of the curvature guidance: kmax / (kmax + 1 / (0.05 L)) = 0.25 on
  // this cylinder (radius 15 % of the diagonal): below the default threshold
  // 0.5, above 0.2.
  DAQM::compute_deformation_metric(mesh, poses, DAQM::Shape_operator_metric(eps_rel), ref, DAQM::Curvature_guidance(),
                                   maps.metric, maps.guidance);
  for (Face f : mesh.faces()) ASSERT_EQ(maps.guidance[f].weight, 0.);
  DAQM::compute_deformation_metric(mesh, poses, DAQM::Shape_operator_metric(eps_rel), ref, DAQM::Curvature_guidance(),
                                   maps.metric, maps.guidance, DAQM::parameters::guidance_salient_threshold(0.2));
  const double L = std::sqrt(9. + 8. * R * R);  // bounding-box diagonal
  for (Face f : mesh.faces()) {
    const Eigen::Vector3d c = daqm_test::eig(CGAL::centroid(mesh.point(mesh.source(mesh.halfedge(f))),
                                                            mesh.point(mesh.target(mesh.halfedge(f))),
                                                            mesh.point(mesh.target(mesh.next(mesh.halfedge(f))))));
    if (c.z() < 0.4 || c.z() > 2.6) continue;
    const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d around = axis.cross(maps.frame[f].n).normalized();
    EXPECT_NEAR(around.dot(maps.metric[f] * around), 1. / R + eps_rel / L, 0.03 / R);
    EXPECT_NEAR(axis.dot(maps.metric[f] * axis), eps_rel / L, 0.02 / R);
    // Curvature guidance: the axis (minimum curvature), salient in the one pose: weight 1.
    EXPECT_GT(std::abs(maps.guidance[f].direction.dot(axis)), 0.99);
    EXPECT_NEAR(maps.guidance[f].weight, 1., 1e-9);
  }
  DAQM::compute_deformation_metric(mesh, poses, DAQM::Shape_operator_squared_metric(eps_rel), ref, DAQM::No_guidance(),
                                   maps.metric, maps.guidance);
  Face f = *std::next(mesh.faces().begin(), 3000);
  const Eigen::Vector3d around = Eigen::Vector3d::UnitZ().cross(maps.frame[f].n).normalized();
  EXPECT_NEAR(around.dot(maps.metric[f] * around), 1. / (R * R), 0.05 / (R * R));
}

TEST(MetricPolicies, UniformAndUserTensorMetrics) {
  Mesh mesh = make_plane(4);
  Poses poses(mesh);
  poses.add_pose(deformed(mesh, [](const Eigen::Vector3d& x) { return Eigen::Vector3d(3. * x.x(), x.y(), 0.); }), "stretch");
  Face_maps maps(mesh);
  DAQM::Average_combiner avg;
  DAQM::compute_deformation_metric(mesh, poses, DAQM::Uniform_metric(2.), avg, DAQM::No_guidance(), maps.metric, maps.guidance);
  for (Face f : mesh.faces()) EXPECT_NEAR(maps.metric[f](0, 0), 0.5 * (2. + 2. * 9.), 1e-12);
  // A user tensor diag(1, 4, 0) in every pose: pulled back through the x-stretch, then maximised.
  const auto user = DAQM::make_tensor_map_metric([](std::size_t, std::size_t) {
    return Eigen::Matrix3d(Eigen::Vector3d(1., 4., 0.).asDiagonal());
  });
  DAQM::Exact_maximum_combiner mx;
  DAQM::compute_deformation_metric(mesh, poses, user, mx, DAQM::No_guidance(), maps.metric, maps.guidance);
  for (Face f : mesh.faces()) {
    EXPECT_NEAR(maps.metric[f](0, 0), 9., 1e-9);
    EXPECT_NEAR(maps.metric[f](1, 1), 4., 1e-9);
  }
}

TEST(Guidance, StretchGuidanceFollowsThePrincipalStretch) {
  Mesh mesh = make_plane(4);
  Poses poses(mesh);
  const double c = std::cos(0.4), s = std::sin(0.4);
  // Stretch by 2 along (c, s).
  poses.add_pose(deformed(mesh, [&](const Eigen::Vector3d& x) {
    const Eigen::Vector2d d(c, s);
    const Eigen::Vector2d p(x.x(), x.y());
    const Eigen::Vector2d q = p + d * d.dot(p);
    return Eigen::Vector3d(q.x(), q.y(), 0.);
  }), "stretch");
  Face_maps maps(mesh);
  DAQM::Average_combiner avg;
  // Saliency of a stretch by 2: (2 - 1) / (2 + 1) = 1/3, below the default threshold.
  DAQM::compute_deformation_metric(mesh, poses, DAQM::Euclidean_metric(), avg, DAQM::Stretch_guidance(), maps.metric, maps.guidance);
  for (Face f : mesh.faces()) EXPECT_EQ(maps.guidance[f].weight, 0.);
  DAQM::compute_deformation_metric(mesh, poses, DAQM::Euclidean_metric(), avg, DAQM::Stretch_guidance(), maps.metric, maps.guidance,
                                   DAQM::parameters::guidance_salient_threshold(0.3));
  for (Face f : mesh.faces()) {
    const Eigen::Vector3d d = maps.guidance[f].direction;
    // Pose 0 is not salient (no stretch) and pose 1 counts with weight 1: their 4-RoSy mean has length 1/2.
    const double angle = std::atan2(d.y(), d.x()) - 0.4;
    EXPECT_NEAR(std::cos(4. * angle), 1., 1e-9);
    EXPECT_NEAR(maps.guidance[f].weight, 0.5, 1e-9);
  }
}

TEST(Guidance, LongAnimationsAreGuidedByEvenlySpacedPosesAndCombinedInEveryPose) {
  for (const auto& [poses, limit] : {std::pair<std::size_t, std::size_t>{1000, 64}, {7, 3}, {65, 64}, {5, 2}}) {
    const std::vector<char> s = DAQM::internal::guidance_pose_sample(poses, limit);
    ASSERT_EQ(s.size(), poses);
    EXPECT_EQ(std::size_t(std::count(s.begin(), s.end(), 1)), limit) << poses << " poses";
    EXPECT_TRUE(s.front() && s.back()) << poses << " poses";
    std::size_t last = 0, widest = 0, narrowest = poses;
    for (std::size_t i = 1; i < poses; ++i)
      if (s[i]) { widest = std::max(widest, i - last); narrowest = std::min(narrowest, i - last); last = i; }
    EXPECT_LE(widest - narrowest, 1u) << poses << " poses";  // evenly spaced
  }
  for (const std::size_t limit : {0, 7, 100}) {
    const std::vector<char> s = DAQM::internal::guidance_pose_sample(7, limit);
    EXPECT_EQ(std::count(s.begin(), s.end(), 1), 7) << limit;
  }
  EXPECT_EQ(DAQM::internal::guidance_pose_sample(7, 1), std::vector<char>({1, 0, 0, 0, 0, 0, 0}));

  // A plane bent into cylinders of radius 1/2 about the y axis in poses 3 and 6
  // (minimum curvature along y) and about the diagonal in poses 1, 2, 4 and 5,
  // which pose 5 also stretches 3 x along the diagonal (so that its pulled-back
  // direction stays the diagonal). Sampled: poses 0, 3 and 6.
  Mesh mesh = make_plane(24);
  const Eigen::Vector3d centre(0.5, 0.5, 0.);
  auto bent = [&](const Eigen::Vector3d& axis, double stretch) {
    const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(axis);
    return deformed(mesh, [=](const Eigen::Vector3d& x) {
      const Eigen::Vector3d p = x + (stretch - 1.) * axis * axis.dot(x - centre);
      const double u = (p - centre).dot(axis), w = (p - centre).dot(across), R = 0.5;
      return Eigen::Vector3d(centre + u * axis + R * std::sin(w / R) * across + R * (1. - std::cos(w / R)) * Eigen::Vector3d::UnitZ());
    });
  };
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY(), diagonal = Eigen::Vector3d(1., 1., 0.).normalized();
  Poses all(mesh), sampled(mesh);
  for (int i = 1; i <= 6; ++i) {
    const std::vector<Point> p = bent(i % 3 == 0 ? y : diagonal, i == 5 ? 3. : 1.);
    all.add_pose(p, "pose " + std::to_string(i));
    if (i % 3 == 0) sampled.add_pose(p, "pose " + std::to_string(i));
  }
  Face_maps maps(mesh);
  // Saliency 2 / (2 + 1 / (0.05 L)) = 0.12 with L = sqrt 2: counted above 0.05.
  auto run = [&](const Poses& poses, std::size_t limit) {
    DAQM::Exact_maximum_combiner combiner;
    const DAQM::Deformation_metric_report r = DAQM::compute_deformation_metric(
        mesh, poses, DAQM::Euclidean_metric(), combiner, DAQM::Curvature_guidance(), maps.metric, maps.guidance,
        DAQM::parameters::guidance_salient_threshold(0.05).guidance_poses(limit));
    std::vector<DAQM::Guidance_direction> guidance;
    std::vector<Eigen::Matrix3d> metric;
    for (Face f : mesh.faces()) { guidance.push_back(maps.guidance[f]); metric.push_back(maps.metric[f]); }
    return std::make_tuple(r.guided_poses, guidance, metric);
  };
  const auto [n_default, g_default, m_default] = run(all, 64);
  const auto [n3, g3, m3] = run(all, 3);
  const auto [n_sub, g_sub, m_sub] = run(sampled, 0);
  EXPECT_EQ(n_default, 7u);
  EXPECT_EQ(n3, 3u);
  EXPECT_EQ(n_sub, 3u);
  std::size_t checked = 0;
  for (Face f : mesh.faces()) {
    const std::size_t k = std::size_t(f);
    // The sample's guidance is that of the sampled poses alone, to the bit.
    ASSERT_EQ(g3[k].direction, g_sub[k].direction) << "face " << k;
    ASSERT_EQ(g3[k].weight, g_sub[k].weight) << "face " << k;
    // The metric still combines every pose: the stretch of pose 5, which the guidance skips.
    ASSERT_EQ(m3[k], m_default[k]) << "face " << k;
    const Eigen::Vector3d c = eig(CGAL::centroid(mesh.point(mesh.source(mesh.halfedge(f))), mesh.point(mesh.target(mesh.halfedge(f))),
                                                 mesh.point(mesh.target(mesh.next(mesh.halfedge(f))))));
    if ((c - centre).lpNorm<Eigen::Infinity>() > 0.3) continue;  // jet fits near the boundary are one-sided
    ++checked;
    EXPECT_GT(diagonal.dot(m3[k] * diagonal), 9. * 0.98) << "face " << k;
    EXPECT_LT(diagonal.dot(m_sub[k] * diagonal), 1.02) << "face " << k;
    // 4-RoSy means: {flat, y, y} -> y with weight 2/3; {flat, 4 x diagonal, 2 x y} -> the diagonal, 2/7.
    auto quarter_turn_cosine = [](const Eigen::Vector3d& d, const Eigen::Vector3d& e) {
      return std::cos(4. * std::atan2(d.cross(e).z(), d.dot(e)));
    };
    EXPECT_GT(quarter_turn_cosine(g3[k].direction, y), 0.99) << "face " << k;
    EXPECT_NEAR(g3[k].weight, 2. / 3., 0.02) << "face " << k;
    EXPECT_GT(quarter_turn_cosine(g_default[k].direction, diagonal), 0.99) << "face " << k;
    EXPECT_NEAR(g_default[k].weight, 2. / 7., 0.02) << "face " << k;
  }
  EXPECT_GT(checked, 300u);
  // No guidance, at compile time or chosen by name, guides by no pose, alike.
  DAQM::Exact_maximum_combiner combiner;
  EXPECT_EQ(DAQM::compute_deformation_metric(mesh, all, DAQM::Euclidean_metric(), combiner, DAQM::No_guidance(), maps.metric,
                                             maps.guidance).guided_poses, 0u);
  std::vector<DAQM::Guidance_direction> none;
  for (Face f : mesh.faces()) none.push_back(maps.guidance[f]);
  EXPECT_EQ(DAQM::compute_deformation_metric(mesh, all, DAQM::Euclidean_metric(), combiner, DAQM::Any_guidance("none"),
                                             maps.metric, maps.guidance).guided_poses, 0u);
  for (Face f : mesh.faces()) {
    ASSERT_EQ(maps.guidance[f].weight, 0.);
    ASSERT_EQ(maps.guidance[f].direction, none[std::size_t(f)].direction);
  }
}

namespace {

/// Largest lattice-cell edge of face f under metric g at scale h, on pose 0.
double cell_edge(const DAQM::internal::Triangle_domain<Mesh>& d, const Eigen::Matrix3d& g, std::size_t f, double h) {
  return h / std::sqrt(d.frame(f).local(g).min_eigenvalue());
}

/// The Euclidean metric of every face, and the cell count giving `cell` edges.
std::vector<Eigen::Matrix3d> identity_metric(const DAQM::internal::Triangle_domain<Mesh>& d, double cell, double& cells) {
  std::vector<Eigen::Matrix3d> g(d.number_of_faces());
  double area = 0.;
  for (std::size_t f = 0; f < g.size(); ++f) {
    g[f] = d.frame(f).world(DAQM::Tangent_tensor::identity());
    area += d.areas[f];
  }
  cells = area / (cell * cell);
  return g;
}

} // namespace

TEST(ThinParts, AHornUnderThreeCellsAroundGetsCellsOfASixthOfItsCircumferenceGraded) {
  const double r = 0.05, circumference = 2. * CGAL_PI * r;
  const Mesh horn = make_sphere_with_horn(5, r, 1.);
  const DAQM::internal::Triangle_domain<Mesh> d(horn, horn.points());
  double cells = 0.;
  std::vector<Eigen::Matrix3d> g = identity_metric(d, circumference / 2.5, cells);
  const std::vector<Eigen::Matrix3d> before = g;
  const DAQM::internal::Thin_part_floor floor = DAQM::internal::raise_metric_on_thin_parts(d, g, cells, 6., 1, 0.25);
  // On the tube (curvature radius r, half thickness r): cells of 2 pi r / 6;
  // on the sphere (radius 1, thickness 2): the metric as it was.
  std::size_t tube = 0;
  for (std::size_t f = 0; f < d.number_of_faces(); ++f) {
    const double z = d.centroid(f).z();
    if (z < 0.5) EXPECT_TRUE(g[f] == before[f]) << "sphere face " << f;
    if (z < 1.2 || z > 1.8) continue;
    ++tube;
    EXPECT_NEAR(cell_edge(d, g[f], f, floor.h), circumference / 6., 0.15 * circumference / 6.) << "tube face " << f;
  }
  EXPECT_GT(tube, 100u);
  EXPECT_GT(floor.raised_faces, tube);
  // Graded: across every edge the cell changes by at most a quarter of the
  // distance between the faces' centroids.
  double steepest = 0.;
  for (std::size_t f = 0; f < d.number_of_faces(); ++f)
    for (const std::int32_t n : d.face_neighbours[f]) {
      if (n < 0) continue;
      const std::size_t k = std::size_t(n);
      const double step = std::abs(cell_edge(d, g[f], f, floor.h) - cell_edge(d, g[k], k, floor.h));
      steepest = std::max(steepest, step / (d.centroid(f) - d.centroid(k)).norm());
    }
  EXPECT_LE(steepest, 0.25 + 1e-9);
  EXPECT_GT(steepest, 0.1) << "no face on the way from the horn's cells to the sphere's";
  // The sphere's cells grow to pay for the horn's, within the budget.
  EXPECT_GT(floor.h, circumference / 2.5);
  EXPECT_GT(floor.added_share, 0.);
  EXPECT_LT(floor.added_share, 0.5);
}

TEST(ThinParts, SpheresPlanesAndABoxWithSharpEdgesAreNotThin) {
  struct Case { const char* name; Mesh mesh; double cell; };
  std::vector<Case> cases;
  cases.push_back({"unit sphere, cells of 0.15", make_sphere(1., 4), 0.15});
  cases.push_back({"plane, cells of 0.1", make_plane(40), 0.1});
  cases.push_back({"unit box, cells of 1/8", make_fine_box(4), 0.125});
  for (const Case& c : cases) {
    const DAQM::internal::Triangle_domain<Mesh> d(c.mesh, c.mesh.points());
    double cells = 0.;
    std::vector<Eigen::Matrix3d> g = identity_metric(d, c.cell, cells);
    const std::vector<Eigen::Matrix3d> before = g;
    const DAQM::internal::Thin_part_floor floor = DAQM::internal::raise_metric_on_thin_parts(d, g, cells, 6., 1);
    EXPECT_EQ(floor.raised_faces, 0u) << c.name;
    EXPECT_TRUE(g == before) << c.name;
    EXPECT_NEAR(floor.h, c.cell, 1e-9 * c.cell) << c.name;  // sqrt(area / cells), unchanged
  }
}
