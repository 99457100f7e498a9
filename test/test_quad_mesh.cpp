// Extraction, pure quads and transfer (section 6): topology, counts, shapes.
#include "test_meshes.h"

#include <CGAL/Polygon_mesh_processing/connected_components.h>

using namespace daqm_test;

namespace {

/// The library's element counts, and whether the mesh is a valid polygon mesh.
struct Topology : DAQM::Mesh_element_counts {
  bool valid = false;
};

Topology topology(const Mesh& m) {
  Topology t;
  static_cast<DAQM::Mesh_element_counts&>(t) = DAQM::count_mesh_elements(m);
  t.valid = CGAL::is_valid_polygon_mesh(m);
  return t;
}

const auto static_options = [](double faces) {
  return DAQM::parameters::number_of_output_faces(
      faces, DAQM::parameters::extremal_combiner(DAQM::Reference_combiner(),
                                                 DAQM::parameters::orientation_guidance(DAQM::No_guidance())));
};

} // namespace

TEST(QuadMesh, ClosedGenusZeroAndOneStayClosedWithTheirEulerCharacteristic) {
  for (int genus = 0; genus < 2; ++genus) {
    const Mesh tri = genus == 0 ? make_sphere(1., 4) : make_torus(1., 0.4, 60, 24);
    const Poses poses(tri);
    Mesh quad;
    const auto r = DAQM::quadrangulate_poses(poses.reference_mesh(), poses, quad, static_options(800));
    const Topology t = topology(quad);
    EXPECT_TRUE(t.valid);
    EXPECT_EQ(t.quads, t.faces) << "genus " << genus;
    EXPECT_EQ(t.boundary_edges, 0u);
    EXPECT_EQ(t.euler_characteristic, 2 - 2 * genus);
    EXPECT_NEAR(double(t.faces), 800., 40.) << "genus " << genus << " attempts " << r.report.sizing_attempts;
    if (std::getenv("DAQM_DUMP")) CGAL::IO::write_polygon_mesh("/tmp/dev/genus" + std::to_string(genus) + ".obj", quad);
    EXPECT_LT(r.embedding.max_distance, 1e-9);
  }
}

TEST(QuadMesh, EuclideanPlaneIsARegularGridInsideAndHitsTheFaceCount) {
  const Mesh tri = make_plane(48);
  const Poses poses(tri);
  Mesh quad;
  DAQM::quadrangulate_poses(poses.reference_mesh(), poses, quad, DAQM::parameters::quad_dominant(true, static_options(400)));
  const Topology t = topology(quad);
  if (std::getenv("DAQM_DUMP")) CGAL::IO::write_polygon_mesh("/tmp/dev/plane.obj", quad);
  EXPECT_TRUE(t.valid);
  EXPECT_NEAR(double(t.faces), 400., 20.);
  // Lattice cells are 1/20 wide; away from the boundary every vertex is regular.
  std::size_t interior = 0, irregular = 0;
  for (Vertex v : quad.vertices()) {
    const Point& p = quad.point(v);
    if (std::min({p.x(), p.y(), 1. - p.x(), 1. - p.y()}) < 0.15) continue;
    ++interior;
    irregular += CGAL::degree(v, quad) != 4;
  }
  EXPECT_GT(interior, 150u);
  EXPECT_EQ(irregular, 0u);
}

TEST(QuadMesh, StretchedPoseGivesQuadsOfAspectRatioTwo) {
  Mesh tri = make_plane(40);
  Poses poses(tri);
  poses.add_pose(deformed(tri, [](const Eigen::Vector3d& x) { return Eigen::Vector3d(2. * x.x(), x.y(), 0.); }), "stretched");
  Mesh quad;
  // The max of I and diag(4, 1) is diag(4, 1): unit quads are half as wide as they are high.
  DAQM::quadrangulate_poses(poses.reference_mesh(), poses, quad,
                            DAQM::parameters::number_of_output_faces(
                                600., DAQM::parameters::orientation_guidance(DAQM::No_guidance())));
  std::vector<double> aspect;
  for (Face f : quad.faces()) {
    std::vector<Eigen::Vector3d> c;
    for (Vertex v : CGAL::vertices_around_face(quad.halfedge(f), quad)) c.push_back(eig(quad.point(v)));
    ASSERT_EQ(c.size(), 4u);
    if (std::min({c[0].x(), c[0].y(), 1. - c[0].x(), 1. - c[0].y()}) < 0.15) continue;
    const double a = 0.5 * ((c[1] - c[0]).norm() + (c[3] - c[2]).norm()), b = 0.5 * ((c[2] - c[1]).norm() + (c[0] - c[3]).norm());
    aspect.push_back(std::max(a, b) / std::min(a, b));
  }
  ASSERT_GT(aspect.size(), 50u);
  std::nth_element(aspect.begin(), aspect.begin() + std::ptrdiff_t(aspect.size() / 2), aspect.end());
  EXPECT_NEAR(aspect[aspect.size() / 2], 2., 0.2);
}

TEST(QuadMesh, BentRegionGetsDenserWithTheMaximumOverPoses) {
  // The paper's Fig. 6: a strip whose middle third bends into a half cylinder in pose 1.
  Mesh tri = make_plane(60);
  Poses poses(tri);
  const double pi = 3.14159265358979323846, r = (1. / 3.) / pi;
  poses.add_pose(deformed(tri, [&](const Eigen::Vector3d& x) -> Eigen::Vector3d {
                   if (x.x() < 1. / 3.) return x;
                   if (x.x() > 2. / 3.) return {1. / 3. - (x.x() - 2. / 3.), x.y(), 2. * r};
                   const double a = (x.x() - 1. / 3.) / r;
                   return {1. / 3. + r * std::sin(a), x.y(), r - r * std::cos(a)};
                 }),
                 "bent");
  auto share_in_bend = [&](auto combiner) {
    Mesh quad;
    DAQM::quadrangulate_poses(poses.reference_mesh(), poses, quad,
                              DAQM::parameters::number_of_output_faces(
                                  800., DAQM::parameters::pose_metric(DAQM::Shape_operator_metric(),
                                                                      DAQM::parameters::extremal_combiner(combiner))));
    EXPECT_NEAR(double(quad.number_of_faces()), 800., 40.);
    double in = 0.;
    for (Face f : quad.faces()) {
      const Point c = CGAL::centroid(quad.point(quad.source(quad.halfedge(f))), quad.point(quad.target(quad.halfedge(f))),
                                     quad.point(quad.target(quad.next(quad.halfedge(f)))));
      in += c.x() > 0.4 && c.x() < 0.6;
    }
    return in / double(quad.number_of_faces());
  };
  const double reference = share_in_bend(DAQM::Reference_combiner()), maximum = share_in_bend(DAQM::Approximate_maximum_combiner());
  EXPECT_GT(maximum, 1.5 * reference) << "reference " << reference << " max " << maximum;
}

TEST(QuadMesh, SameMeshForOneAndTwoThreads) {
  const Mesh tri = make_sphere(1., 3);
  const Poses poses(tri);
  Mesh a, b;
  DAQM::quadrangulate_poses(poses.reference_mesh(), poses, a, DAQM::parameters::number_of_threads(1, static_options(300)));
  DAQM::quadrangulate_poses(poses.reference_mesh(), poses, b, DAQM::parameters::number_of_threads(2, static_options(300)));
  ASSERT_EQ(a.number_of_vertices(), b.number_of_vertices());
  ASSERT_EQ(a.number_of_faces(), b.number_of_faces());
  for (Vertex v : a.vertices()) EXPECT_EQ(a.point(v), b.point(v));
}

namespace {

/// Share of faces with a corner angle under `degrees` (slivers along lines,
/// folds): what the placement merges and flips of the extraction remove.
double share_of_faces_with_an_angle_under(const Mesh& m, double degrees) {
  std::size_t bad = 0;
  for (Face f : m.faces()) {
    std::vector<Eigen::Vector3d> p;
    for (Vertex v : CGAL::vertices_around_face(m.halfedge(f), m)) p.push_back(eig(m.point(v)));
    for (std::size_t k = 0; k < p.size(); ++k) {
      const Eigen::Vector3d a = p[(k + p.size() - 1) % p.size()] - p[k], b = p[(k + 1) % p.size()] - p[k];
      if (std::atan2(a.cross(b).norm(), a.dot(b)) < degrees * 3.14159265358979323846 / 180.) { ++bad; break; }
    }
  }
  return double(bad) / double(m.number_of_faces());
}

} // namespace

TEST(QuadMesh, SharedPoseSetsGiveValidQuadMeshesInEveryPose) {
  const std::string dir = shared_data_dir();
  if (dir.empty()) GTEST_SKIP() << "../shared/data is absent";
  for (const std::string& set : shared_sets_present(dir)) {
    const Poses poses = DAQM::read_pose_set({dir + "/" + set});
    const Mesh& ref = poses.reference_mesh();
    const Topology input = topology(ref);
    for (int combine = 0; combine < 2; ++combine) {
      Mesh quad;
      const auto common = DAQM::parameters::number_of_output_faces(3000.);
      const auto r = combine == 0
                         ? DAQM::quadrangulate_poses(ref, poses, quad, DAQM::parameters::extremal_combiner(DAQM::Reference_combiner(), common))
                         : DAQM::quadrangulate_poses(ref, poses, quad, common);
      const Topology t = topology(quad);
      const std::string what = set + (combine ? " max" : " reference");
      EXPECT_TRUE(t.valid) << what;
      EXPECT_EQ(t.quads, t.faces) << what;
      EXPECT_EQ(t.boundary_edges == 0, input.boundary_edges == 0) << what;
      EXPECT_EQ(t.euler_characteristic, input.euler_characteristic) << what;
      EXPECT_NEAR(double(t.faces), 3000., 150.) << what;
      EXPECT_EQ(t.non_manifold_vertices, 0u) << what;
      // Measured 0.2-6 % at 3000 faces; 8-15 % (cat, lion, horse) before flat triangles were
      // flipped and clusters brought together by placement merged.
      EXPECT_LT(share_of_faces_with_an_angle_under(quad, 10.), 0.08) << what;
      // Every pose: same connectivity, vertices on that pose's surface.
      for (std::size_t i = 0; i < poses.number_of_poses(); ++i) {
        Mesh pose_mesh = ref;
        for (Vertex v : pose_mesh.vertices()) pose_mesh.point(v) = poses.positions(i)[std::size_t(v)];
        const DAQM::Reference_locator<Mesh> on_pose(pose_mesh);
        Mesh moved = quad;
        DAQM::deform_to_pose(r.embedding, ref, poses.pose_point_map(i), moved, moved.points());
        const double diag = DAQM::internal::bounding_box_diagonal(pose_mesh, pose_mesh.points());
        double worst = 0.;
        for (Vertex v : moved.vertices())
          worst = std::max(worst, std::sqrt(CGAL::squared_distance(moved.point(v), on_pose.closest_point(moved.point(v)))));
        EXPECT_LT(worst, 1e-9 * diag) << what << " pose " << i;
        EXPECT_EQ(moved.number_of_faces(), quad.number_of_faces());
      }
    }
  }
}

TEST(QuadMesh, SeveralComponentsEachKeepTheirTopology) {
  Mesh two = make_sphere(1., 3);
  const Mesh other = make_torus(1., 0.4, 48, 20);
  std::vector<Vertex> map;
  for (Vertex v : other.vertices()) map.push_back(two.add_vertex(Point(other.point(v).x() + 4., other.point(v).y(), other.point(v).z())));
  for (Face f : other.faces()) {
    std::vector<Vertex> c;
    for (Vertex v : CGAL::vertices_around_face(other.halfedge(f), other)) c.push_back(map[std::size_t(v)]);
    two.add_face(c);
  }
  const Poses poses(two);
  Mesh quad;
  DAQM::quadrangulate_poses(poses.reference_mesh(), poses, quad, static_options(1200));
  const Topology t = topology(quad);
  EXPECT_TRUE(t.valid);
  EXPECT_EQ(t.quads, t.faces);
  EXPECT_EQ(t.euler_characteristic, 2 + 0);  // sphere 2, torus 0
  std::vector<std::size_t> component(quad.number_of_faces());
  auto fcm = CGAL::make_property_map(component);
  EXPECT_EQ(CGAL::Polygon_mesh_processing::connected_components(quad, fcm), 2u);
}

TEST(QuadMesh, BadRequestsFailClearly) {
  const Mesh tri = make_sphere(1., 2);
  const Poses poses(tri);
  Mesh quad;
  EXPECT_THROW(DAQM::quadrangulate_poses(poses.reference_mesh(), poses, quad, static_options(0.)), std::invalid_argument);
  DAQM::Quad_embedding<Mesh> e;  // made for no vertices
  Mesh other = tri;
  EXPECT_THROW(DAQM::deform_to_pose(e, tri, poses.pose_point_map(0), other, other.points()), std::invalid_argument);
}
