// End to end on the shared pose sets (skipped when ../shared/data is absent).
#include "test_meshes.h"

#include <cfenv>

using namespace daqm_test;

namespace {

/// Pulled-back Euclidean metrics g_0i = J^T J of every valid face, recomputed
/// independently of the combiners, to check G >= g_0i.
std::vector<std::vector<DAQM::Tangent_tensor>> pose_metrics(Poses& poses) {
  Mesh& mesh = poses.reference_mesh();
  auto J = mesh.add_property_map<Face, Eigen::Matrix2d>("f:e2e_J").first;
  auto st = mesh.add_property_map<Face, DAQM::Face_pose_status>("f:e2e_st").first;
  std::vector<std::vector<DAQM::Tangent_tensor>> g(mesh.number_of_faces());
  for (std::size_t i = 0; i < poses.number_of_poses(); ++i) {
    DAQM::face_jacobians(mesh, poses.pose_point_map(i), J, st);
    for (Face f : mesh.faces())
      if (st[f] == DAQM::Face_pose_status::valid)
        g[std::size_t(f)].push_back(DAQM::Tangent_tensor(Eigen::Matrix2d(J[f].transpose() * J[f])));
  }
  return g;
}

class Shared_sets : public ::testing::TestWithParam<std::string> {};

} // namespace

TEST_P(Shared_sets, ExtremalMetricsDominateEveryPose) {
  const std::string data = shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent";
  Poses poses = DAQM::read_pose_set({data + "/" + GetParam()});
  Mesh& mesh = poses.reference_mesh();
  Face_maps maps(mesh);
  const auto g = pose_metrics(poses);

  std::map<std::string, double> complexity;
  for (const std::string name : {"reference", "average", "max", "exact-max", "min"}) {
    DAQM::Any_combiner c(name, /*conservative*/ false);
    const auto r = DAQM::compute_deformation_metric(mesh, poses, DAQM::Euclidean_metric(), c, DAQM::Any_guidance("stretch"),
                                                    maps.metric, maps.guidance);
    EXPECT_EQ(r.poses, poses.number_of_poses());
    complexity[name] = DAQM::metric_complexity(mesh, maps.metric);
    double worst_violation = 0.;
    for (Face f : mesh.faces()) {
      const DAQM::Tangent_tensor G = maps.local(f);
      ASSERT_TRUE(G.is_finite() && G.min_eigenvalue() > 0.) << name << " face " << std::size_t(f);
      ASSERT_TRUE(std::isfinite(maps.guidance[f].weight));
      if (name == "exact-max")
        for (const auto& gi : g[std::size_t(f)]) worst_violation = std::max(worst_violation, G.max_ratio(gi) - 1.);
      if (name == "min")
        for (const auto& gi : g[std::size_t(f)]) worst_violation = std::max(worst_violation, gi.max_ratio(G) - 1.);
    }
    EXPECT_LT(worst_violation, 1e-8) << name;
  }
  EXPECT_GE(complexity["exact-max"], complexity["reference"]);
  EXPECT_GE(complexity["max"] * 2., complexity["exact-max"]);  // c <= 2 per direction
  EXPECT_LE(complexity["min"], complexity["reference"]);

  // Curvature metric and guidance run on real data too.
  DAQM::Exact_maximum_combiner exact;
  DAQM::compute_deformation_metric(mesh, poses, DAQM::Shape_operator_metric(), exact, DAQM::Curvature_guidance(),
                                   maps.metric, maps.guidance, DAQM::parameters::guidance_salient_threshold(0.2));
  std::size_t guided = 0;
  for (Face f : mesh.faces()) {
    ASSERT_TRUE(maps.metric[f].allFinite());
    ASSERT_GE(maps.guidance[f].weight, 0.);
    ASSERT_LE(maps.guidance[f].weight, 1. + 1e-12);  // a mean of unit 4-RoSy vectors
    guided += maps.guidance[f].weight > 0.;
  }
  // Salient on the box's edges, not on its flat sides.
  if (std::string(GetParam()) == "cube") {
    EXPECT_GT(guided, 0u);
    EXPECT_LT(guided, mesh.number_of_faces() / 2);
  }
}

INSTANTIATE_TEST_SUITE_P(Data, Shared_sets, ::testing::Values("cube", "cylinder"));

namespace {

class Trapped_sets : public ::testing::TestWithParam<std::string> {};

#if defined(__GLIBC__)
/// Division by zero and invalid operations trap while it lives.
struct Floating_point_traps {
  const int before = fegetexcept();
  Floating_point_traps() {
    feclearexcept(FE_ALL_EXCEPT);
    feenableexcept(FE_DIVBYZERO | FE_INVALID);
  }
  ~Floating_point_traps() {
    fedisableexcept(FE_ALL_EXCEPT);
    feenableexcept(before);
  }
};
#endif

} // namespace

TEST_P(Trapped_sets, WholePipelineDividesByZeroAndMakesNaNNowhere) {
  // With division by zero and invalid operations trapping, a NaN or an
  // infinity made anywhere in the pipeline ends the process with SIGFPE
  // (the test then fails as a crash). The worker threads trap too: a TBB
  // arena takes the floating-point settings of the thread that creates it,
  // and the pipeline creates its own after the traps are on.
#if defined(__GLIBC__)
  const std::string data = shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent";
  const Floating_point_traps traps;
  const Poses poses = DAQM::read_pose_set({data + "/" + GetParam()}, 2);
  for (const std::string combine : {"reference", "max"})
    for (int threads : {1, 2}) {
      Mesh quad;
      DAQM::quadrangulate_poses(poses.reference_mesh(), poses, quad,
                                DAQM::parameters::number_of_output_faces(2000.)
                                    .extremal_combiner(DAQM::Any_combiner(combine))
                                    .number_of_threads(threads));
      EXPECT_GT(quad.number_of_faces(), 0u) << combine << ", " << threads << " threads";
    }
#else
  GTEST_SKIP() << "floating-point traps need glibc's feenableexcept";
#endif
}

INSTANTIATE_TEST_SUITE_P(Data, Trapped_sets,
                         ::testing::Values("cube", "cylinder", "cheburashka", "cat-poses", "lion-poses", "horse-gallop", "samba"));

TEST(FieldFile, RoundTripsMetricAndGuidance) {
  Poses poses = DAQM::make_arm_poses(3);
  Mesh& mesh = poses.reference_mesh();
  Face_maps maps(mesh);
  DAQM::Exact_maximum_combiner c;
  DAQM::compute_deformation_metric(mesh, poses, DAQM::Euclidean_metric(), c, DAQM::Stretch_guidance(), maps.metric, maps.guidance);
  const std::string file = (std::filesystem::temp_directory_path() / "daqm_fields_roundtrip.ply").string();
  DAQM::write_field_ply(file, mesh, maps.metric, maps.guidance);
  Mesh back;
  DAQM::read_field_ply(file, back);
  ASSERT_EQ(back.number_of_faces(), mesh.number_of_faces());
  auto metric = back.property_map<Face, Eigen::Matrix3d>("f:metric").first;
  auto guidance = back.property_map<Face, DAQM::Guidance_direction>("f:guidance").first;
  for (Face f : mesh.faces()) {
    EXPECT_EQ(metric[f], maps.metric[f]) << "face " << std::size_t(f);
    EXPECT_EQ(guidance[f].weight, maps.guidance[f].weight);
    // Tangent tensor: zero along the normal.
    EXPECT_LT((metric[f] * maps.frame[f].n).norm(), 1e-12 * metric[f].norm());
  }
  std::filesystem::remove(file);
}

TEST(NamedParameters, ChainsMixTheirOwnAndCgalsParametersAndGiveWhatNestingGives) {
  namespace P = DAQM::parameters;
  using DAQM::internal::choose;
  const auto chain = P::number_of_output_faces(300.).random_seed(3u).number_of_threads(1).extremal_combiner(
      DAQM::Reference_combiner()).number_of_threads(2);
  EXPECT_EQ(choose(chain, DAQM::internal_np::number_of_output_faces_t{}, 0.), 300.);
  EXPECT_EQ(choose(chain, DAQM::internal_np::number_of_threads_t{}, 0), 2) << "the last value of a tag wins";
  EXPECT_EQ(CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(chain, CGAL::internal_np::random_seed), 0u), 3u);
  EXPECT_TRUE((CGAL::parameters::is_default_parameter<decltype(chain), CGAL::internal_np::verbose_t>::value));
  EXPECT_FALSE((CGAL::parameters::is_default_parameter<decltype(chain), DAQM::internal_np::number_of_threads_t>::value));

  // The pipeline reads a chain that starts with a CGAL parameter and has one
  // in the middle as it reads the same values nested.
  Poses poses = DAQM::make_arm_poses(3);
  Mesh& mesh = poses.reference_mesh();
  Mesh chained, nested;
  DAQM::quadrangulate_poses(mesh, poses, chained,
                            P::vertex_point_map(mesh.points()).number_of_output_faces(400.).random_seed(2u).crease_angle(
                                30.).number_of_threads(2));
  DAQM::quadrangulate_poses(mesh, poses, nested,
                            P::number_of_output_faces(400., P::crease_angle(30., P::number_of_threads(
                                2, CGAL::parameters::vertex_point_map(mesh.points()).random_seed(2u)))));
  ASSERT_GT(chained.number_of_faces(), 0u);
  ASSERT_EQ(chained.number_of_vertices(), nested.number_of_vertices());
  ASSERT_EQ(chained.number_of_faces(), nested.number_of_faces());
  for (auto v : chained.vertices()) EXPECT_EQ(chained.point(v), nested.point(v)) << "vertex " << std::size_t(v);
  Mesh unseeded;
  DAQM::quadrangulate_poses(mesh, poses, unseeded, P::number_of_output_faces(400.).crease_angle(30.));
  bool same = unseeded.number_of_vertices() == chained.number_of_vertices();
  for (auto v : unseeded.vertices())
    if (same) same = unseeded.point(v) == chained.point(v);
  EXPECT_FALSE(same) << "random_seed in the chain was not read";
}

TEST(PoseRepair, DirtySharedSetRemeshesAsTheCleanOneInEveryPose) {
  // The test: a shared set dirtied alike in every pose
  // (write_dirty_pose_files), read with repair, gives a valid quad mesh whose
  // evaluation in every pose matches that of the clean set's mesh.
  const std::string data = shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent";
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "daqm_test_repair_e2e";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const Dirty_pose_files files = write_dirty_pose_files(DAQM::read_pose_set({data + "/cube"}), dir.string());
  DAQM::Pose_repair_report report;
  const Poses clean = DAQM::read_pose_set(files.clean, 2), repaired = DAQM::read_pose_set(files.dirty, 2, &report);
  std::filesystem::remove_all(dir);
  EXPECT_TRUE(report.changed());
  auto run = [](const Poses& poses) {
    Mesh quad;
    const auto result = DAQM::quadrangulate_poses(poses.reference_mesh(), poses, quad,
                                                  DAQM::parameters::number_of_output_faces(3000.)
                                                      .extremal_combiner(DAQM::Any_combiner("max"))
                                                      .number_of_threads(2));
    return std::make_pair(quad, DAQM::evaluate_quad_mesh(poses.reference_mesh(), poses, quad, result.embedding,
                                                         DAQM::parameters::number_of_threads(2)));
  };
  const auto [clean_quad, clean_e] = run(clean);
  const auto [repaired_quad, repaired_e] = run(repaired);
  const DAQM::Mesh_element_counts& c = repaired_e.counts;
  EXPECT_EQ(c.quads, c.faces);
  EXPECT_EQ(c.non_manifold_edges + c.non_manifold_vertices, 0u);
  EXPECT_EQ(c.euler_characteristic, clean_e.counts.euler_characteristic);
  EXPECT_EQ(c.boundary_edges, 0u);
  EXPECT_NEAR(double(c.faces), double(clean_e.counts.faces), 0.01 * double(clean_e.counts.faces));
  ASSERT_EQ(repaired_e.poses.size(), clean_e.poses.size());
  for (std::size_t i = 0; i < clean_e.poses.size(); ++i) {
    const DAQM::Pose_evaluation &r = repaired_e.poses[i], &k = clean_e.poses[i];
    std::cout << "pose " << i << ": Hausdorff / diagonal " << r.hausdorff_relative << " (clean " << k.hausdorff_relative
              << "), mean " << r.mean_distance_relative << " (" << k.mean_distance_relative << "), scaled Jacobian p5 "
              << r.shape.scaled_jacobian_p5 << " (" << k.shape.scaled_jacobian_p5 << ")\n";
    EXPECT_NEAR(r.hausdorff_relative, k.hausdorff_relative, 0.01 * k.hausdorff_relative) << "pose " << i;
    EXPECT_NEAR(r.mean_distance_relative, k.mean_distance_relative, 0.01 * k.mean_distance_relative) << "pose " << i;
    EXPECT_NEAR(r.shape.scaled_jacobian_p5, k.shape.scaled_jacobian_p5, 0.01) << "pose " << i;
  }
}
