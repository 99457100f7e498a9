// Local clean-up of the extracted quad mesh: valence-lowering changes undo
// known defects on a planar grid, leave a regular grid alone, and on the
// shared sets lower the irregular vertices and raise the scaled Jacobian.
#include "test_meshes.h"

#include <CGAL/Deformation_aware_quad_meshing/internal/quad_cleanup.h>
#include <CGAL/Deformation_aware_quad_meshing/quadrangulate_poses.h>

#include <set>

using namespace daqm_test;

namespace {

using Cleanup = DAQM::internal::Quad_cleanup;
using Work_mesh = Cleanup::Mesh;
using Quad = std::array<std::uint32_t, 4>;

/// n x n unit quads of the plane z = 0, counter-clockwise seen from +z.
struct Grid {
  int n;
  std::vector<Eigen::Vector3d> points;
  std::vector<Quad> quads;
  explicit Grid(int n_) : n(n_) {
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) points.emplace_back(i, j, 0.);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  }
  std::uint32_t id(int i, int j) const { return std::uint32_t(j * (n + 1) + i); }
  std::size_t quad_at(int i, int j) const { return std::size_t(j * n + i); }
  Work_mesh mesh() const {
    Work_mesh m;
    for (const Eigen::Vector3d& p : points) m.add_vertex(Work_mesh::Point(p.x(), p.y(), p.z()));
    for (const Quad& q : quads) {
      const auto f = m.add_face(Work_mesh::Vertex_index(q[0]), Work_mesh::Vertex_index(q[1]),
                                Work_mesh::Vertex_index(q[2]), Work_mesh::Vertex_index(q[3]));
      EXPECT_NE(f, Work_mesh::null_face());
    }
    return m;
  }
};

const Cleanup::Projection onto_plane = [](const Eigen::Vector3d& p, std::uint32_t&, Eigen::Vector3d& on, Eigen::Vector3d& n) {
  on = Eigen::Vector3d(p.x(), p.y(), 0.);
  n = Eigen::Vector3d::UnitZ();
};

/// Every vertex on a face of the surface (the plane has one, 0): the
/// untangling moves only vertices that know theirs, as the pipeline's do.
Work_mesh on_surface(Work_mesh m) {
  m.add_property_map<Work_mesh::Vertex_index, std::uint32_t>("v:face", 0);
  return m;
}

std::size_t irregular_interior(const Work_mesh& m) {
  std::size_t k = 0;
  for (auto v : m.vertices()) k += !m.is_border(v) && CGAL::degree(v, m) != 4;
  return k;
}
long euler(const Work_mesh& m) {
  return long(m.number_of_vertices()) - long(m.number_of_edges()) + long(m.number_of_faces());
}
std::size_t border_halfedges(const Work_mesh& m) {
  std::size_t k = 0;
  for (auto h : m.halfedges()) k += m.is_border(h);
  return k;
}

} // namespace

TEST(QuadCleanup, RegularGridIsLeftAsItIs) {
  const Grid g(6);
  const Work_mesh in = g.mesh();
  DAQM::Quad_cleanup_report r;
  const Work_mesh out = Cleanup(in, onto_plane).run(10, r);
  EXPECT_EQ(r.doublets + r.diagonal_collapses + r.edge_rotations + r.vertex_splits, 0u);
  EXPECT_EQ(r.valence_energy_before, 0);
  ASSERT_EQ(out.number_of_vertices(), in.number_of_vertices());
  // A regular grid is a fixed point of the relaxation.
  for (auto v : out.vertices()) EXPECT_LT(CGAL::squared_distance(out.point(v), in.point(v)), 1e-20);
}

TEST(QuadCleanup, RemovesAnInjectedDoublet) {
  Grid g(5);
  // Quad (a, b, c, d) cut in two by a vertex v joined to a and c only.
  const Quad q = g.quads[g.quad_at(2, 2)];
  const std::uint32_t v = std::uint32_t(g.points.size());
  g.points.emplace_back(2.5, 2.5, 0.);
  g.quads[g.quad_at(2, 2)] = {q[0], q[1], q[2], v};
  g.quads.push_back({q[0], v, q[2], q[3]});
  const Work_mesh in = g.mesh();
  ASSERT_EQ(irregular_interior(in), 3u);  // v (2) and a, c (5)
  DAQM::Quad_cleanup_report r;
  const Work_mesh out = Cleanup(in, onto_plane).run(10, r);
  EXPECT_FALSE(r.reverted);
  // Either the doublet goes, or v merges with b across their quad: both give the grid back.
  EXPECT_EQ(r.doublets + r.diagonal_collapses, 1u);
  EXPECT_EQ(out.number_of_faces(), 25u);
  EXPECT_EQ(irregular_interior(out), 0u);
  EXPECT_EQ(r.valence_energy_after, 0);
  EXPECT_EQ(euler(out), euler(in));
  EXPECT_EQ(border_halfedges(out), border_halfedges(in));
}

TEST(QuadCleanup, TurnsBackARotatedEdge) {
  Grid g(6);
  // The edge between quads (2,2) and (3,2) turned: its ends drop to valence 3,
  // the new diagonal's ends rise to 5.
  const Quad q1 = g.quads[g.quad_at(2, 2)], q2 = g.quads[g.quad_at(3, 2)];
  // q1 = (p, a, b, s) with the shared edge a-b (right side), q2 = (a, x, y, b).
  const std::uint32_t p = q1[0], a = q1[1], b = q1[2], s = q1[3], x = q2[1], y = q2[2];
  g.quads[g.quad_at(2, 2)] = {p, a, x, s};   // hexagon p a x y b s, diagonal s-x
  g.quads[g.quad_at(3, 2)] = {s, x, y, b};
  const Work_mesh in = g.mesh();
  ASSERT_EQ(irregular_interior(in), 4u);
  DAQM::Quad_cleanup_report r;
  const Work_mesh out = Cleanup(in, onto_plane).run(0, r);
  EXPECT_FALSE(r.reverted);
  EXPECT_GE(r.edge_rotations, 1u);
  EXPECT_EQ(irregular_interior(out), 0u);
  EXPECT_EQ(out.number_of_faces(), in.number_of_faces());
  EXPECT_EQ(euler(out), euler(in));
}

TEST(QuadCleanup, UntanglingRaisesConcaveQuadsAboveTheThreshold) {
  // Two interior vertices of a planar grid pushed across their neighbours'
  // diagonals: quads concave against their own diagonals, which the
  // relaxation's fan-normal test does not see.
  Grid g(6);
  g.points[g.id(2, 2)] = Eigen::Vector3d(1.25, 1.2, 0.);
  g.points[g.id(4, 3)] = Eigen::Vector3d(4.85, 3.9, 0.);
  const Work_mesh in = on_surface(g.mesh());
  const DAQM::Quad_shape_statistics before = DAQM::quad_shape_statistics(in, in.points());
  ASSERT_GE(before.folded_quads, 2u);
  DAQM::Quad_cleanup_report kept, untangled;
  const Work_mesh same = Cleanup(in, onto_plane).run(0, kept, false);
  EXPECT_EQ(DAQM::quad_shape_statistics(same, same.points()).folded_quads, before.folded_quads);
  const Work_mesh out = Cleanup(in, onto_plane).untangling(0.2).run(0, untangled, false);
  const DAQM::Quad_shape_statistics after = DAQM::quad_shape_statistics(out, out.points());
  EXPECT_EQ(after.folded_quads, 0u);
  EXPECT_EQ(after.poor_quads, 0u);
  EXPECT_GE(after.scaled_jacobian_min, 0.2);
  // Only corners of the quads that were poor move.
  std::set<std::size_t> corners;
  for (const Quad& q : g.quads) {
    std::vector<Eigen::Vector3d> p;
    for (std::uint32_t v : q) p.push_back(g.points[v]);
    double j = 1.;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d a = p[(k + 1) % 4] - p[k], b = p[(k + 3) % 4] - p[k];
      j = std::min(j, a.cross(b).z() / (a.norm() * b.norm()));
    }
    if (j < 0.2) corners.insert(q.begin(), q.end());
  }
  ASSERT_EQ(out.number_of_vertices(), in.number_of_vertices());
  std::size_t moved = 0;
  for (auto v : out.vertices())
    if (out.point(v) != in.point(v)) {
      ++moved;
      EXPECT_TRUE(corners.count(std::size_t(v))) << std::size_t(v);
    }
  EXPECT_EQ(untangled.untangled_vertices, moved);
  EXPECT_GE(moved, 2u);
}

TEST(QuadCleanup, UntanglingRaisesTheQuadsInEveryPoseGiven) {
  // A vertex pushed along a diagonal: its quads are fine in pose 0 (scaled
  // Jacobians above 0.5) but pose 1, the plane squashed ten times along y,
  // flattens their slanted corners below 0.2. Untangled in pose 0 alone
  // nothing moves; with pose 1 given, every quad ends above 0.2 in both.
  Grid g(6);
  g.points[g.id(3, 3)] = Eigen::Vector3d(3.35, 3.35, 0.);
  const Work_mesh in = on_surface(g.mesh());
  const Cleanup::Pose_positions squashed = [](const Eigen::Vector3d& p, std::uint32_t, std::vector<Eigen::Vector3d>& in_poses) {
    in_poses.assign(1, Eigen::Vector3d(p.x(), 0.1 * p.y(), 0.));
  };
  auto in_pose_1 = [](Work_mesh m) {
    for (auto v : m.vertices()) m.point(v) = Work_mesh::Point(m.point(v).x(), 0.1 * m.point(v).y(), 0.);
    return m;
  };
  const Work_mesh squashed_in = in_pose_1(in);
  ASSERT_GT(DAQM::quad_shape_statistics(in, in.points()).scaled_jacobian_min, 0.5);
  ASSERT_GT(DAQM::quad_shape_statistics(squashed_in, squashed_in.points()).poor_quads, 0u);
  DAQM::Quad_cleanup_report pose_0, both;
  const Work_mesh alone = Cleanup(in, onto_plane).untangling(0.2).run(0, pose_0, false);
  EXPECT_EQ(pose_0.untangled_vertices, 0u);
  const Work_mesh out = Cleanup(in, onto_plane).untangling(0.2, 2, squashed).run(0, both, false);
  EXPECT_GE(both.untangled_vertices, 1u);
  const Work_mesh squashed_out = in_pose_1(out);
  EXPECT_GE(DAQM::quad_shape_statistics(out, out.points()).scaled_jacobian_min, 0.2);
  EXPECT_GE(DAQM::quad_shape_statistics(squashed_out, squashed_out.points()).scaled_jacobian_min, 0.2);
}

TEST(QuadCleanup, AFoldNoVertexMoveUnfoldsIsMendedByAChangeOfConnectivity) {
  // Corner (2, 2) of a planar grid pushed to (3.6, 3.6), past the opposite
  // corner (3, 3) of its quad, every other vertex pinned (its "face" names
  // it, and the projection keeps it where it is): unfolding its quads needs
  // it back below x + y = 5, 1.56 edges away, and the untangling moves a
  // vertex at most one. Collapsing that quad's diagonal onto it leaves one
  // vertex of valence 6 whose quads unfold within reach.
  Grid g(6);
  const std::uint32_t pushed = g.id(2, 2);
  g.points[pushed] = Eigen::Vector3d(3.6, 3.6, 0.);
  Work_mesh in = g.mesh();
  auto face = in.add_property_map<Work_mesh::Vertex_index, std::uint32_t>("v:face", 0).first;
  for (auto v : in.vertices()) face[v] = std::uint32_t(v);
  const Cleanup::Projection pinned = [&](const Eigen::Vector3d& p, std::uint32_t& f, Eigen::Vector3d& on, Eigen::Vector3d& n) {
    on = f == pushed ? Eigen::Vector3d(p.x(), p.y(), 0.) : g.points[f];
    n = Eigen::Vector3d::UnitZ();
  };
  ASSERT_GE(DAQM::quad_shape_statistics(in, in.points()).folded_quads, 1u);
  DAQM::Quad_cleanup_report report;
  const Work_mesh out = Cleanup(in, pinned).untangling(0.2).run(0, report, false);
  const DAQM::Quad_shape_statistics after = DAQM::quad_shape_statistics(out, out.points());
  EXPECT_GE(report.mended_folds, 1u);
  EXPECT_EQ(after.folded_quads, 0u);
  EXPECT_GT(after.scaled_jacobian_min, 0.);
  EXPECT_LT(out.number_of_faces(), in.number_of_faces());
  EXPECT_EQ(euler(out), euler(in));
  EXPECT_EQ(border_halfedges(out), border_halfedges(in));
}

TEST(QuadCleanup, FixedBoundaryAndTopologyOnSharedSets) {
  const std::string dir = shared_data_dir();
  if (dir.empty()) GTEST_SKIP() << "../shared/data is absent";
  for (const std::string& set : shared_sets_present(dir, {"cheburashka", "samba"})) {
    const Poses poses = DAQM::read_pose_set({dir + "/" + set + "/0000.obj"});
    Mesh raw, clean;
    const auto common = DAQM::parameters::number_of_output_faces(3000.).extremal_combiner(DAQM::Reference_combiner());
    DAQM::quadrangulate_poses(poses.reference_mesh(), poses, raw, common.quad_cleanup(false));
    const auto r = DAQM::quadrangulate_poses(poses.reference_mesh(), poses, clean, common);
    EXPECT_FALSE(r.report.cleanup.reverted) << set;
    EXPECT_LT(r.report.cleanup.valence_energy_after, r.report.cleanup.valence_energy_before) << set;
    std::size_t irregular[2] = {0, 0};
    int k = 0;
    for (const Mesh* m : {&raw, &clean}) {
      for (Vertex v : m->vertices()) irregular[k] += !m->is_border(v) && CGAL::degree(v, *m) != 4;
      ++k;
    }
    // Measured at 3000 quads: cheburashka 83 -> 64 (with islands joined and sharp
    // edges kept the extraction leaves less to clean: 191 -> 67 before, and
    // 228 -> 133 at 4000 before folded knots could be untied).
    EXPECT_LT(double(irregular[1]), 0.85 * double(irregular[0])) << set << ": " << irregular[0] << " -> " << irregular[1];
    const auto shape_raw = DAQM::quad_shape_statistics(raw, raw.points());
    const auto shape_clean = DAQM::quad_shape_statistics(clean, clean.points());
    // Not worse than the raw mesh although the clean-up ends by pulling
    // vertices onto protrusions (a hand), which shears the quads around them:
    // measured 0.820 -> 0.816 on cheburashka since the lattice points are
    // re-solved in their tangent planes (0.795 -> 0.798 before).
    EXPECT_GT(shape_clean.scaled_jacobian_p5, shape_raw.scaled_jacobian_p5 - 0.01) << set;
    EXPECT_NEAR(double(clean.number_of_faces()), 3000., 0.05 * 3000.) << set;
    EXPECT_EQ(DAQM::count_mesh_elements(clean).quads, clean.number_of_faces()) << set;
    EXPECT_EQ(long(clean.number_of_vertices()) - long(clean.number_of_edges()) + long(clean.number_of_faces()), 2) << set;
  }
}
