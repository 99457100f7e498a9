// The pipeline on a FaceGraph other than Surface_mesh: CGAL::Polyhedron_3 as
// input and as output, its poses as dynamic property maps, through the same
// calls a Surface_mesh user makes.
#include "test_meshes.h"

#include <CGAL/Polyhedron_3.h>
#include <CGAL/boost/graph/copy_face_graph.h>
#include <CGAL/boost/graph/graph_traits_Polyhedron_3.h>
#include <CGAL/boost/graph/properties_Polyhedron_3.h>

namespace {

using Polyhedron = CGAL::Polyhedron_3<CGAL::Epick>;
using Polyhedron_vertex = boost::graph_traits<Polyhedron>::vertex_descriptor;
using Pose_map = boost::property_map<Polyhedron, CGAL::dynamic_vertex_property_t<Point>>::const_type;

/// A model of PoseRange on a Polyhedron_3: one dynamic vertex point map per pose.
struct Polyhedron_poses {
  std::vector<Pose_map> maps;
  std::size_t number_of_poses() const { return maps.size(); }
  template <typename F>
  void visit_pose(std::size_t i, F&& f) const { f(maps[i]); }
};

TEST(FaceGraphs, Polyhedron3GivesTheSurfaceMeshPipelinesQuadMeshInEveryPose) {
  const Poses poses = DAQM::make_arm_poses(3);
  const Mesh& mesh = poses.reference_mesh();
  Polyhedron poly;
  std::vector<std::pair<Vertex, Polyhedron_vertex>> copied;
  CGAL::copy_face_graph(mesh, poly, CGAL::parameters::vertex_to_vertex_output_iterator(std::back_inserter(copied)));
  ASSERT_EQ(copied.size(), mesh.number_of_vertices());
  Polyhedron_poses poly_poses;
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
  Polyhedron poly_quad;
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
    Polyhedron poly_moved = poly_quad;
    DAQM::deform_to_pose(got.embedding, poly, poly_poses.maps[i], poly_moved, get(CGAL::vertex_point, poly_moved));
    const auto qim = CGAL::get_initialized_vertex_index_map(poly_moved);
    double worst = 0.;
    for (auto v : vertices(poly_moved)) {
      const Point on = CGAL::Polygon_mesh_processing::construct_point(
          got.embedding.locations[get(qim, v)], poly, CGAL::parameters::vertex_point_map(poly_poses.maps[i]));
      worst = std::max(worst, std::sqrt(CGAL::squared_distance(v->point(), on)));
    }
    EXPECT_LT(worst, 1e-9) << "pose " << i;
  }
  const DAQM::Quad_mesh_evaluation e = DAQM::evaluate_quad_mesh(poly, poly_poses, poly_quad, got.embedding);
  const DAQM::Quad_mesh_evaluation f = DAQM::evaluate_quad_mesh(mesh, poses, quad, expected.embedding);
  EXPECT_EQ(e.poses.size(), poses.number_of_poses());
  EXPECT_LT(e.embedding_distance, 1e-9);
  EXPECT_LT(e.worst.hausdorff_relative, 1.5 * f.worst.hausdorff_relative + 1e-3);
  EXPECT_GT(e.worst.shape.scaled_jacobian_p5, f.worst.shape.scaled_jacobian_p5 - 0.1);
  std::cout << "Polyhedron_3 / Surface_mesh: " << counts.faces << " / " << expected_counts.faces << " faces, "
            << counts.irregular_vertices << " / " << expected_counts.irregular_vertices << " irregular, worst Hausdorff "
            << e.worst.hausdorff_relative << " / " << f.worst.hausdorff_relative << ", scaled Jacobian p5 "
            << e.worst.shape.scaled_jacobian_p5 << " / " << f.worst.shape.scaled_jacobian_p5 << '\n';
}

} // namespace
