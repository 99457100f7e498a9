// Metric-aware cross field (section 6.1) on analytic cases.
#include "test_meshes.h"

#include <CGAL/Deformation_aware_quad_meshing/position_field.h>

#include <random>
#include <set>

using namespace daqm_test;

namespace {

struct Cross_maps : Face_maps {
  Mesh::Property_map<Vertex, Eigen::Vector3d> cross;
  explicit Cross_maps(Mesh& m) : Face_maps(m) {
    cross = m.add_property_map<Vertex, Eigen::Vector3d>("v:test_cross", Eigen::Vector3d::Zero()).first;
  }
  void set_metric(const Mesh& m, const Eigen::Matrix3d& g) {
    for (Face f : m.faces()) {
      const Eigen::Vector3d n = frame[f].n;
      const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
      metric[f] = P * g * P;
      guidance[f] = DAQM::Guidance_direction();
    }
  }
};

double angle_mod_90(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& n) {
  const double t = std::atan2(n.dot(a.cross(b)), a.dot(b));
  return std::abs(std::remainder(t, CGAL_PI / 2.));
}

} // namespace

TEST(CrossField, MetricTransportIsConsistentWithVectorTransport) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1., 1.);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d ni = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Eigen::Vector3d nj = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const DAQM::Tangent_frame fj = DAQM::vertex_tangent_frame(nj);
    const Eigen::Matrix3d gj = fj.world(random_metric(rng));
    const Eigen::Vector3d oj = fj.world(Eigen::Vector2d(u(rng), u(rng))), pj = fj.world(Eigen::Vector2d(u(rng), u(rng)));
    const Eigen::Matrix3d R = DAQM::rotation_between_normals(nj, ni);  // R_ji
    const Eigen::Matrix3d gji = DAQM::internal::transport_metric(gj, nj, ni);
    EXPECT_NEAR((R * oj).dot(gji * (R * pj)), oj.dot(gj * pj), 1e-12 * (1. + std::abs(oj.dot(gj * pj))));
    EXPECT_LT((gji * ni).norm(), 1e-12 * gji.norm());  // still a tangent tensor of plane i
  }
}

TEST(CrossField, TransportedMetricsAreExactlySymmetricSoTheLevelsKeepTheirUpperTriangles) {
  // The levels store their metrics as upper triangles (Symmetric_matrix3):
  // that loses nothing only while every level metric is exactly symmetric,
  // i.e. transports, their sums and quotients are.
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(-1., 1.);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix3d a;
    for (int i = 0; i < 9; ++i) a.data()[i] = u(random);
    const Eigen::Vector3d n_j = Eigen::Vector3d(u(random), u(random), u(random)).normalized();
    const Eigen::Vector3d n_i = Eigen::Vector3d(u(random), u(random), u(random)).normalized();
    const Eigen::Matrix3d g = a * a.transpose();
    const Eigen::Matrix3d t = DAQM::internal::transport_metric(g, n_j, n_i);
    ASSERT_TRUE(t == t.transpose()) << "trial " << trial;
    DAQM::internal::Symmetric_matrix3 s(t);
    ASSERT_TRUE(s.matrix() == t) << "trial " << trial;
    // Entrywise like Eigen's operators on the full matrix.
    const double w = u(random) + 2.;
    Eigen::Matrix3d full = t;
    full += w * t;
    full /= 3. * w;
    s += w * t;
    s /= 3. * w;
    ASSERT_TRUE(s.matrix() == full) << "trial " << trial;
  }
}

TEST(CrossField, PlaneFollowsGuidanceWithin2Degrees) {
  Mesh mesh = make_plane(24);
  Cross_maps maps(mesh);
  maps.set_metric(mesh, Eigen::Matrix3d::Identity());
  const Eigen::Vector3d d(std::cos(0.5), std::sin(0.5), 0.);
  for (Face f : mesh.faces()) maps.guidance[f] = {d, 1.};
  const auto r = DAQM::compute_cross_field(mesh, maps.metric, maps.guidance, maps.cross,
                                           DAQM::parameters::boundary_alignment(false));
  EXPECT_GT(r.levels, 2u);
  for (Vertex v : mesh.vertices()) EXPECT_LT(angle_mod_90(maps.cross[v], d, Eigen::Vector3d::UnitZ()), 2. * CGAL_PI / 180.);
  EXPECT_TRUE(r.singularities.empty());
}

TEST(CrossField, CrossesAreOrthonormalInTheMetricAndFollowItsEigenvectorsOnABoundedPlane) {
  Mesh mesh = make_plane(20);
  Cross_maps maps(mesh);
  maps.set_metric(mesh, Eigen::Vector3d(4., 1., 0.).asDiagonal());
  DAQM::compute_cross_field(mesh, maps.metric, maps.guidance, maps.cross);
  const Eigen::Matrix3d g = Eigen::Vector3d(4., 1., 0.).asDiagonal();
  for (Vertex v : mesh.vertices()) {
    const Eigen::Vector3d o = maps.cross[v];
    EXPECT_NEAR(o.dot(g * o), 1., 1e-9);
    // Boundary edges of the square run along x and y, the metric's eigenvectors.
    EXPECT_LT(angle_mod_90(o, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()), 0.02);
  }
}

TEST(CrossField, SphereIndicesSumToTwo) {
  Mesh mesh = make_sphere(1., 3);
  Cross_maps maps(mesh);
  maps.set_metric(mesh, Eigen::Matrix3d::Identity());
  for (unsigned seed : {0u, 1u}) {
    const auto r = DAQM::compute_cross_field(mesh, maps.metric, maps.guidance, maps.cross, CGAL::parameters::random_seed(seed));
    EXPECT_EQ(r.index_sum_quarters, 8) << "seed " << seed;  // Euler characteristic 2 = 8 x 1/4
    EXPECT_GE(r.singularities.size(), 8u);
    for (std::size_t k = 0; k + 1 < r.levels; ++k) EXPECT_LE(r.energy_after[k], r.energy_before[k] + 1e-9);
  }
}

TEST(CrossField, TorusHasNetIndexZero) {
  // Torus: R = 2, r = 0.6, as a grid of quads split in two.
  Mesh mesh;
  const int nu = 48, nv = 16;
  const double pi = CGAL_PI;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double a = 2. * pi * i / nu, b = 2. * pi * j / nv, rr = 2. + 0.6 * std::cos(b);
      mesh.add_vertex(Point(rr * std::cos(a), rr * std::sin(a), 0.6 * std::sin(b)));
    }
  auto v = [&](int i, int j) { return Vertex(std::uint32_t(((j + nv) % nv) * nu + (i + nu) % nu)); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      mesh.add_face(v(i, j), v(i + 1, j), v(i + 1, j + 1));
      mesh.add_face(v(i, j), v(i + 1, j + 1), v(i, j + 1));
    }
  Cross_maps maps(mesh);
  maps.set_metric(mesh, Eigen::Matrix3d::Identity());
  const auto r = DAQM::compute_cross_field(mesh, maps.metric, maps.guidance, maps.cross);
  EXPECT_EQ(r.index_sum_quarters, 0);
}

TEST(CrossField, CylinderWithCurvatureGuidanceFollowsAxisAndCircumference) {
  Mesh mesh = make_cylinder(0.5, 3., 48, 48);
  Poses poses(mesh);
  Cross_maps maps(mesh);
  DAQM::Reference_combiner c;
  DAQM::compute_deformation_metric(mesh, poses, DAQM::Euclidean_metric(), c, DAQM::Curvature_guidance(), maps.metric, maps.guidance);
  DAQM::compute_cross_field(mesh, maps.metric, maps.guidance, maps.cross, DAQM::parameters::boundary_alignment(false));
  for (Vertex v : mesh.vertices()) {
    const Eigen::Vector3d p = eig(mesh.point(v)), n = Eigen::Vector3d(p.x(), p.y(), 0.).normalized();
    EXPECT_LT(angle_mod_90(maps.cross[v], Eigen::Vector3d::UnitZ(), n), 3. * CGAL_PI / 180.);
  }
}

TEST(CrossField, SameFieldForAnyThreadCount) {
  Poses poses = DAQM::make_arm_poses(3);
  Mesh& mesh = poses.reference_mesh();
  Cross_maps maps(mesh);
  DAQM::Exact_maximum_combiner c;
  DAQM::compute_deformation_metric(mesh, poses, DAQM::Euclidean_metric(), c, DAQM::Stretch_guidance(), maps.metric, maps.guidance);
  std::vector<std::vector<Eigen::Vector3d>> out;
  for (int threads : {1, 2, 1}) {
    DAQM::compute_cross_field(mesh, maps.metric, maps.guidance, maps.cross,
                              DAQM::parameters::number_of_threads(threads).random_seed(3));
    out.emplace_back();
    for (Vertex v : mesh.vertices()) out.back().push_back(maps.cross[v]);
  }
  EXPECT_EQ(out[0], out[1]);
  EXPECT_EQ(out[0], out[2]);
}

TEST(CrossField, SharedDataEuclideanHasNoNaNAndEnergyDecreases) {
  const std::string data = shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent";
  for (const std::string set : {"cube", "cylinder", "cheburashka"}) {
    Poses poses = DAQM::read_pose_set({data + "/" + set + "/0000.obj"});
    Mesh& mesh = poses.reference_mesh();
    Cross_maps maps(mesh);
    maps.set_metric(mesh, Eigen::Matrix3d::Identity());
    const auto r = DAQM::compute_cross_field(mesh, maps.metric, maps.guidance, maps.cross);
    for (Vertex v : mesh.vertices()) ASSERT_TRUE(maps.cross[v].allFinite()) << set;
    for (std::size_t k = 0; k < r.levels; ++k) EXPECT_LE(r.energy_after[k], r.energy_before[k] + 1e-9) << set << " level " << k;
  }
}

TEST(PositionField, PlaneWithAnisotropicMetricGivesAConsistentOblongLattice) {
  // g = R diag(4, 1) R^T: at theta = 0 the square's boundary aligns the field,
  // rotated metrics are guided along their first eigenvector instead.
  for (const double theta : {0., 0.4, 1.1}) {
    Mesh mesh = make_plane(40);
    Cross_maps maps(mesh);
    Eigen::Matrix3d R = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Matrix3d g = R * Eigen::Vector3d(4., 1., 0.).asDiagonal() * R.transpose();
    const Eigen::Vector3d e1 = R.col(0), e2 = R.col(1);
    maps.set_metric(mesh, g);
    if (theta != 0.)
      for (Face f : mesh.faces()) maps.guidance[f] = {e1, 1.};
    DAQM::compute_cross_field(mesh, maps.metric, maps.guidance, maps.cross, DAQM::parameters::boundary_alignment(theta == 0.));
    auto q = mesh.add_property_map<Vertex, Eigen::Vector3d>("v:q", Eigen::Vector3d::Zero()).first;
    const double cells = 200.;
    const auto r = DAQM::compute_position_field(mesh, maps.metric, maps.guidance, maps.cross, q, cells,
                                                DAQM::parameters::boundary_alignment(theta == 0.));
    const double h = r.lattice_scale;
    EXPECT_NEAR(h, std::sqrt(2. / cells), 1e-9);  // g-area of the unit square is sqrt(det g) = 2
    // World lattice steps: h o along e1 and h o_perp along e2, i.e. 1/2 and 1 times the target.
    const Eigen::Matrix2d S = (R.topLeftCorner<2, 2>() * Eigen::Vector2d(2., 1.).asDiagonal() * R.topLeftCorner<2, 2>().transpose());
    auto perp = [&](const Eigen::Vector3d& o) {
      const Eigen::Vector2d u = S * o.head<2>();
      const Eigen::Vector2d p = S.inverse() * Eigen::Vector2d(-u.y(), u.x());
      return Eigen::Vector3d(p.x(), p.y(), 0.);
    };
    std::size_t inconsistent = 0, edges = 0, misaligned = 0;
    for (Vertex v : mesh.vertices()) {
      const Eigen::Vector3d o = maps.cross[v];
      const bool along_e1 = std::abs(o.dot(e1)) > std::abs(o.dot(e2));
      misaligned += angle_mod_90(o, e1, Eigen::Vector3d::UnitZ()) > 0.03;
      EXPECT_NEAR((h * o).norm(), along_e1 ? 0.5 * h : h, 0.05 * h) << "theta " << theta;
      EXPECT_NEAR((h * perp(o)).norm(), along_e1 ? h : 0.5 * h, 0.05 * h) << "theta " << theta;
      EXPECT_LT((q[v] - eig(mesh.point(v))).norm(), h);  // its lattice point stays near the vertex
      // Neighbouring lattice points differ by an integer combination of the local lattice vectors.
      Eigen::Matrix2d B;
      B << h * o.head<2>(), h * perp(o).head<2>();
      for (Vertex w : vertices_around_target(mesh.halfedge(v), mesh)) {
        const Eigen::Vector2d c = B.inverse() * (q[w] - q[v]).head<2>();
        ++edges;
        if ((c - c.array().round().matrix()).cwiseAbs().maxCoeff() > 0.1) ++inconsistent;
      }
    }
    EXPECT_EQ(misaligned, 0u) << "theta " << theta;
    EXPECT_LE(inconsistent, edges / 50) << inconsistent << " of " << edges << " edges, theta " << theta;
    // Without boundaries to match the lattice is one consistent phase; sliding
    // boundary constraints may leave a dislocation pair.
    EXPECT_LE(r.singular_faces.size(), theta == 0. ? 4u : 0u) << "position singularities, theta " << theta;
  }
}
