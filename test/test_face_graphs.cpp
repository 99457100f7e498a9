// The pipeline on FaceGraphs other than Surface_mesh: CGAL::Polyhedron_3 and,
// where it is installed, OpenMesh (through CGAL's BGL adapter), as input and
// as output, their poses as dynamic property maps, through the same calls a
// Surface_mesh user makes; the library's pose containers and field writer on
// a Polyhedron_3.
#include "test_meshes.h"

#include <CGAL/Polyhedron_3.h>
#include <CGAL/boost/graph/copy_face_graph.h>
#include <CGAL/boost/graph/graph_traits_Polyhedron_3.h>
#include <CGAL/boost/graph/properties_Polyhedron_3.h>
#ifdef DAQM_HAVE_OPENMESH
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <CGAL/boost/graph/graph_traits_PolyMesh_ArrayKernelT.h>
#include <CGAL/boost/graph/properties_PolyMesh_ArrayKernelT.h>
#endif

#include <map>

namespace {

using Polyhedron = CGAL::Polyhedron_3<CGAL::Epick>;
#ifdef DAQM_HAVE_OPENMESH
struct Double_traits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
};
using Open_mesh = OpenMesh::PolyMesh_ArrayKernelT<Double_traits>;
#endif

/// A model of PoseRange on any graph: one dynamic vertex point map per pose.
template <typename Graph>
struct Graph_poses {
  // What `get` returns (for OpenMesh not the property_map trait's const_type).
  std::vector<decltype(get(CGAL::dynamic_vertex_property_t<Point>(), std::declval<Graph&>()))> maps;
  std::size_t number_of_poses() const { return maps.size(); }
  template <typename F>
  void visit_pose(std::size_t i, F&& f) const { f(maps[i]); }
};

/// `point_tolerance`: how far a point put into the graph's point map may be read back.
template <typename Graph>
void expect_the_surface_mesh_pipelines_quad_mesh_in_every_pose(const char* name, double point_tolerance) {
  using Graph_vertex = typename boost::graph_traits<Graph>::vertex_descriptor;
  const Poses poses = DAQM::make_arm_poses(3);
  const Mesh& mesh = poses.reference_mesh();
  Graph poly;
  std::vector<std::pair<Vertex, Graph_vertex>> copied;
  CGAL::copy_face_graph(mesh, poly, CGAL::parameters::vertex_to_vertex_output_iterator(std::back_inserter(copied)));
  ASSERT_EQ(copied.size(), mesh.number_of_vertices());
  Graph_poses<Graph> poly_poses;
  for (std::size_t i = 0; i < poses.number_of_poses(); ++i) {
    auto map = get(CGAL::dynamic_vertex_property_t<Point>(), poly);
    const auto pose = poses.pose_point_map(i);
    for (const auto& [v, w] : copied) put(map, w, get(pose, v));
    poly_poses.maps.push_back(map);
  }

  const auto options = DAQM::parameters::number_of_output_faces(500)
                           .extremal_combiner(DAQM::Approximate_maximum_combiner())
                           .pose_metric(DAQM::Shape_operator_metric())
                           .number_of_threads(2);
  Mesh quad;
  const auto expected = DAQM::quadrangulate_poses(mesh, poses, quad, options);
  Graph poly_quad;
  const auto got = DAQM::quadrangulate_poses(poly, poly_poses, poly_quad, options.vertex_point_map(poly_poses.maps[0]));

  // A mesh as good as the Surface_mesh run's. Not the same one: the faces'
  // first halfedges differ between the two graphs, so the triangles' corners
  // come in another order, and rounding moves the fields.
  const auto counts = DAQM::count_mesh_elements(poly_quad);
  const auto expected_counts = DAQM::count_mesh_elements(quad);
  EXPECT_EQ(counts.quads, counts.faces);
  EXPECT_NEAR(double(counts.faces), 500., 25.);
  EXPECT_EQ(counts.euler_characteristic, expected_counts.euler_characteristic);
  EXPECT_EQ(counts.non_manifold_edges + counts.non_manifold_vertices, 0u);
  EXPECT_LE(counts.irregular_vertices, expected_counts.irregular_vertices + expected_counts.irregular_vertices / 2 + 4);

  // Every pose: each quad vertex where its location on the pose's point map puts it.
  for (std::size_t i = 0; i < poses.number_of_poses(); ++i) {
    Graph poly_moved = poly_quad;
    DAQM::deform_to_pose(got.embedding, poly, poly_poses.maps[i], poly_moved, get(CGAL::vertex_point, poly_moved));
    const auto qim = CGAL::get_initialized_vertex_index_map(poly_moved);
    double worst = 0.;
    for (auto v : vertices(poly_moved)) {
      const Point on = CGAL::Polygon_mesh_processing::construct_point(
          got.embedding.locations[get(qim, v)], poly, CGAL::parameters::vertex_point_map(poly_poses.maps[i]));
      worst = std::max(worst, std::sqrt(CGAL::squared_distance(Point(get(CGAL::vertex_point, poly_moved, v)), on)));
    }
    EXPECT_LT(worst, point_tolerance) << "pose " << i;
  }
  const DAQM::Quad_mesh_evaluation e = DAQM::evaluate_quad_mesh(poly, poly_poses, poly_quad, got.embedding);
  const DAQM::Quad_mesh_evaluation f = DAQM::evaluate_quad_mesh(mesh, poses, quad, expected.embedding);
  EXPECT_EQ(e.poses.size(), poses.number_of_poses());
  EXPECT_LT(e.embedding_distance, 1e-9);
  EXPECT_LT(e.worst.hausdorff_relative, 1.5 * f.worst.hausdorff_relative + 1e-3);
  EXPECT_GT(e.worst.shape.scaled_jacobian_p5, f.worst.shape.scaled_jacobian_p5 - 0.1);
  std::cout << name << " / Surface_mesh: " << counts.faces << " / " << expected_counts.faces << " faces, "
            << counts.irregular_vertices << " / " << expected_counts.irregular_vertices << " irregular, worst Hausdorff "
            << e.worst.hausdorff_relative << " / " << f.worst.hausdorff_relative << ", scaled Jacobian p5 "
            << e.worst.shape.scaled_jacobian_p5 << " / " << f.worst.shape.scaled_jacobian_p5 << '\n';
}

} // namespace

TEST(FaceGraphs, Polyhedron3GivesTheSurfaceMeshPipelinesQuadMeshInEveryPose) {
  expect_the_surface_mesh_pipelines_quad_mesh_in_every_pose<Polyhedron>("Polyhedron_3", 1e-9);
}

TEST(FaceGraphs, OpenMeshGivesTheSurfaceMeshPipelinesQuadMeshInEveryPose) {
#ifdef DAQM_HAVE_OPENMESH
  // CGAL 5.5's OpenMesh point map casts what it puts to float
  // (boost/graph/properties_OpenMesh.h), whatever the mesh's point type: the
  // deformed quad vertices are single precision there (arm about 5 long).
  expect_the_surface_mesh_pipelines_quad_mesh_in_every_pose<Open_mesh>("OpenMesh", 5. * 6e-8);
#else
  GTEST_SKIP() << "OpenMesh (libopenmesh-dev) was not found when the tests were configured";
#endif
}

TEST(FaceGraphs, FieldFileOfAPolyhedronHoldsWhatTheSurfaceMeshsHolds) {
  const Poses poses = DAQM::make_arm_poses(1);
  const Mesh& mesh = poses.reference_mesh();
  Polyhedron poly;
  CGAL::copy_face_graph(mesh, poly);
  // A field that only each face's place decides (its centroid): the two
  // graphs may start a face at different corners.
  auto centroid = [](const auto& g, auto f) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (auto v : CGAL::vertices_around_face(halfedge(f, g), g)) c += DAQM::internal::to_eigen(get(CGAL::vertex_point, g, v));
    return Eigen::Vector3d(c / 3.);
  };
  auto write = [&](const auto& g, const std::string& name) {
    using Graph_face = typename boost::graph_traits<std::decay_t<decltype(g)>>::face_descriptor;
    const auto metric = boost::make_function_property_map<Graph_face>(
        [&](Graph_face f) { return Eigen::Matrix3d(centroid(g, f).asDiagonal()); });
    const auto guidance = boost::make_function_property_map<Graph_face>(
        [&](Graph_face f) { return DAQM::Guidance_direction{centroid(g, f).normalized(), centroid(g, f).x()}; });
    const std::string file = (std::filesystem::temp_directory_path() / name).string();
    DAQM::write_field_ply(file, g, metric, guidance);
    Mesh back;
    DAQM::read_field_ply(file, back);
    std::filesystem::remove(file);
    return back;
  };
  const Mesh from_mesh = write(mesh, "daqm_fields_surface_mesh.ply");
  const Mesh from_poly = write(poly, "daqm_fields_polyhedron.ply");
  ASSERT_EQ(from_poly.number_of_vertices(), mesh.number_of_vertices());
  ASSERT_EQ(from_poly.number_of_faces(), mesh.number_of_faces());
  const auto metric_mesh = from_mesh.property_map<Face, Eigen::Matrix3d>("f:metric").first;
  const auto metric_poly = from_poly.property_map<Face, Eigen::Matrix3d>("f:metric").first;
  const auto guidance_poly = from_poly.property_map<Face, DAQM::Guidance_direction>("f:guidance").first;
  for (Face f : from_poly.faces()) {
    // Faces in the order the graphs list them, at the same places, with their fields.
    // (Equal up to the order of the centroid's sum.)
    const Eigen::Vector3d c = centroid(mesh, f);
    EXPECT_LT((centroid(from_poly, f) - c).norm(), 1e-12) << "face " << std::size_t(f);
    EXPECT_LT((metric_poly[f] - metric_mesh[f]).norm(), 1e-12) << "face " << std::size_t(f);
    EXPECT_LT((metric_poly[f] - Eigen::Matrix3d(c.asDiagonal())).norm(), 1e-12) << "face " << std::size_t(f);
    EXPECT_NEAR(guidance_poly[f].weight, c.x(), 1e-12) << "face " << std::size_t(f);
  }
}

// The library's own pose containers on a Polyhedron_3: a Pose_set made from
// one (and copied, so that its vertex index map, keyed by handles, must be
// made again), and a Pose_file_sequence reading the files into one. Vertex k
// of each (in the graph's order) must hold vertex k's position in every pose,
// and the pipeline must run on them as on the Surface_mesh set.
TEST(FaceGraphs, PoseSetAndFileSequenceHoldAPolyhedron) {
  const Poses poses = DAQM::make_arm_poses(3);
  const std::string dir = (std::filesystem::temp_directory_path() / "daqm_polyhedron_poses").string();
  std::filesystem::remove_all(dir);
  DAQM::write_pose_set(poses, dir);
  // Pose 0's points are distinct: they name the Surface_mesh's vertices.
  std::map<std::array<double, 3>, Vertex> surface_vertex;
  for (Vertex v : poses.reference_mesh().vertices()) {
    const Point& p = poses.reference_mesh().point(v);
    surface_vertex[{p.x(), p.y(), p.z()}] = v;
  }
  ASSERT_EQ(surface_vertex.size(), poses.reference_mesh().number_of_vertices());
  auto surface_index = [&](const Point& p0) { return std::size_t(surface_vertex.at({p0.x(), p0.y(), p0.z()})); };
  using Polyhedron_poses = DAQM::Pose_set<Point, Polyhedron>;
  Polyhedron_poses copy;
  {
    Polyhedron poly;
    CGAL::copy_face_graph(poses.reference_mesh(), poly);
    // copy_face_graph numbers the vertices in the order of the edges: the
    // positions of the later poses go in that order too.
    std::vector<Point> p0;
    for (auto v : vertices(poly)) p0.push_back(get(CGAL::vertex_point, poly, v));
    Polyhedron_poses built(std::move(poly), "polyhedron pose 0");
    for (std::size_t i = 1; i < poses.number_of_poses(); ++i) {
      std::vector<Point> positions;
      for (const Point& p : p0) positions.push_back(poses.positions(i)[surface_index(p)]);
      built.add_pose(std::move(positions), "polyhedron pose " + std::to_string(i));
    }
    copy = built;
  }  // the original set and its Polyhedron are gone
  const DAQM::Pose_file_sequence<Point, Polyhedron> files({dir});
  ASSERT_EQ(files.number_of_poses(), poses.number_of_poses());
  ASSERT_EQ(num_vertices(files.reference_mesh()), poses.reference_mesh().number_of_vertices());
  ASSERT_EQ(num_faces(files.reference_mesh()), poses.reference_mesh().number_of_faces());
  for (std::size_t i = 0; i < poses.number_of_poses(); ++i) {
    // The files: vertex k is the file's (and the Surface_mesh's) vertex k.
    files.visit_pose(i, [&](const auto& map) {
      std::size_t k = 0, wrong = 0;
      for (auto v : vertices(files.reference_mesh())) wrong += get(map, v) != poses.positions(i)[k++];
      EXPECT_EQ(wrong, 0u) << "pose file sequence, pose " << i;
    });
    // The copy: every vertex where the Surface_mesh's vertex at its pose-0 point is.
    std::size_t wrong = 0;
    for (auto v : vertices(copy.reference_mesh()))
      wrong += get(copy.pose_point_map(i), v) != poses.positions(i)[surface_index(get(CGAL::vertex_point, copy.reference_mesh(), v))];
    EXPECT_EQ(wrong, 0u) << "copied pose set, pose " << i;
  }
  // The pipeline on both, as on the Surface_mesh set.
  const auto options = DAQM::parameters::number_of_output_faces(500).number_of_threads(2);
  for (int which = 0; which < 2; ++which) {
    Polyhedron quad;
    const auto r = which == 0 ? DAQM::quadrangulate_poses(copy.reference_mesh(), copy, quad, options)
                              : DAQM::quadrangulate_poses(files.reference_mesh(), files, quad, options);
    const auto counts = DAQM::count_mesh_elements(quad);
    EXPECT_EQ(counts.quads, counts.faces) << which;
    EXPECT_NEAR(double(counts.faces), 500., 25.) << which;
    EXPECT_EQ(counts.euler_characteristic, 2) << which;
    const DAQM::Quad_mesh_evaluation e = which == 0 ? DAQM::evaluate_quad_mesh(copy.reference_mesh(), copy, quad, r.embedding)
                                                    : DAQM::evaluate_quad_mesh(files.reference_mesh(), files, quad, r.embedding);
    EXPECT_EQ(e.poses.size(), poses.number_of_poses()) << which;
    EXPECT_LT(e.embedding_distance, 1e-9) << which;
    EXPECT_LT(e.worst.hausdorff_relative, 0.05) << which;
  }
  std::filesystem::remove_all(dir);
}
