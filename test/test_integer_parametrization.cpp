// Integer-consistent parametrization: face sums of the lattice offsets, the
// rotation-aware flow that zeroes them, flip removal, and what the extraction
// makes of them (regular quads).
#include "test_meshes.h"

#include <CGAL/Deformation_aware_quad_meshing/quadrangulate_poses.h>

#include <random>

using namespace daqm_test;

namespace {

using Problem = DAQM::internal::Field_problem<Mesh>;

/// A plane of n x n cells of size 1/n with the identity metric, a constant
/// cross along x and lattice points exactly on a lattice of step h: every
/// offset is known, every face sums to zero.
struct Plane_lattice {
  Mesh mesh;
  Face_maps maps;
  std::unique_ptr<Problem> problem;
  DAQM::internal::Integer_lattice lattice;
  DAQM::Integer_parametrization_report report;
  double h = 0.;

  Plane_lattice(int n, double h_) : mesh(make_plane(n)), maps(mesh), h(h_) {
    for (Face f : mesh.faces()) maps.metric[f] = Eigen::Vector3d(1., 1., 0.).asDiagonal();
    problem = std::make_unique<Problem>(mesh, mesh.points(), maps.metric, maps.guidance);
    const std::size_t nv = problem->domain.number_of_vertices();
    std::vector<Eigen::Vector3d> cross(nv, Eigen::Vector3d::UnitX()), q(nv);
    for (std::size_t v = 0; v < nv; ++v) {
      const Eigen::Vector3d p = problem->domain.reference_points[v];
      q[v] = Eigen::Vector3d(h * std::round(p.x() / h), h * std::round(p.y() / h), 0.);
    }
    lattice = DAQM::internal::build_integer_lattice(problem->domain, problem->levels[0], cross, q, h, report);
  }
  std::size_t singular_faces() const { return DAQM::internal::position_singular_faces(problem->domain, lattice).size(); }
  std::uint32_t vertex_at(double x, double y) const {
    const auto& d = problem->domain;
    for (std::uint32_t i = 0; i < d.number_of_vertices(); ++i)
      if ((d.reference_points[i] - Eigen::Vector3d(x, y, 0.)).norm() < 1e-9) return i;
    throw std::logic_error("no vertex there");
  }
  /// Rounds vertex v `delta` cells off (a gradient: every face sum stays); returns its edge count.
  std::size_t round_off(std::uint32_t v, const Eigen::Vector2i& delta) {
    std::size_t edges = 0;
    for (std::size_t e = 0; e < lattice.edge_vertices.size(); ++e) {
      const auto& ev = lattice.edge_vertices[e];
      if (ev[0] == v) lattice.offset[e] -= delta;
      if (ev[1] == v) lattice.offset[e] += delta;
      edges += ev[0] == v || ev[1] == v;
    }
    return edges;
  }
};

std::size_t irregular_interior_vertices(const Mesh& m) {
  std::size_t n = 0;
  for (Vertex v : m.vertices()) n += !m.is_border(v) && CGAL::degree(v, m) != 4;
  return n;
}

} // namespace

TEST(IntegerParametrization, ExactLatticeHasTheRoundedOffsetsAndNoSingularity) {
  Plane_lattice p(20, 0.1);
  const auto& L = p.lattice;
  EXPECT_EQ(p.report.cross_singular_faces, 0u);
  EXPECT_EQ(p.report.combed_rotations, 0u);
  for (std::size_t e = 0; e < L.edge_vertices.size(); ++e) {
    const Eigen::Vector3d a = p.problem->domain.reference_points[L.edge_vertices[e][0]];
    const Eigen::Vector3d b = p.problem->domain.reference_points[L.edge_vertices[e][1]];
    const Eigen::Vector2i expected(int(std::lround(b.x() / p.h) - std::lround(a.x() / p.h)),
                                   int(std::lround(b.y() / p.h) - std::lround(a.y() / p.h)));
    ASSERT_EQ(L.offset[e], expected) << "edge " << e;
    EXPECT_EQ(L.rotation[e], 0);
  }
  EXPECT_EQ(p.singular_faces(), 0u);
}

TEST(IntegerParametrization, OneWrongOffsetMakesADipoleThatTheFlowCancelsWithOneChange) {
  Plane_lattice p(20, 0.1);
  // An interior edge changed by one cell: its two faces sum to +-1 unit.
  std::size_t interior = 0;
  for (std::size_t e = 0; e < p.lattice.edge_vertices.size(); ++e) {
    const Eigen::Vector3d a = p.problem->domain.reference_points[p.lattice.edge_vertices[e][0]];
    if (!p.lattice.feature[e] && std::abs(a.x() - 0.5) < 0.05 && std::abs(a.y() - 0.5) < 0.05) { interior = e; break; }
  }
  const Eigen::Vector2i original = p.lattice.offset[interior];
  p.lattice.offset[interior] += Eigen::Vector2i(1, 0);
  EXPECT_EQ(p.singular_faces(), 2u);
  DAQM::Integer_parametrization_report r;
  DAQM::internal::cancel_residuals(p.problem->domain, p.lattice, r);
  EXPECT_EQ(r.position_singularities_before, 2u);
  EXPECT_EQ(p.singular_faces(), 0u);
  EXPECT_EQ(r.unit_moves, 1u);
  EXPECT_EQ(r.edge_changes, 1u);  // the cheapest correction undoes the change
  EXPECT_EQ(p.lattice.offset[interior], original);
}

TEST(IntegerParametrization, AFlowSteeredTowardMoreCellsKeepsMoreAndTowardFewerKeepsFewer) {
  // Dipoles from wrong offsets, several per face pair: the flow cancels them
  // all, steered or not; steered to twice the count it starts with, the weight
  // goes against removals and no fewer cells are left than unsteered; to half
  // of it, against additions and no more.
  auto perturbed = [] {
    Plane_lattice p(20, 0.1);
    std::mt19937 random(7);
    for (std::size_t e = 0; e < p.lattice.edge_vertices.size(); ++e) {
      const Eigen::Vector3d a = p.problem->domain.reference_points[p.lattice.edge_vertices[e][0]];
      if (p.lattice.feature[e] || a.x() < 0.15 || a.x() > 0.85 || a.y() < 0.15 || a.y() > 0.85 || random() % 4 != 0) continue;
      p.lattice.offset[e] += random() % 2 ? Eigen::Vector2i(1, 0) : Eigen::Vector2i(0, -1);
    }
    return p;
  };
  auto cells_after = [](Plane_lattice& p, const DAQM::internal::Lattice_cell_target& target,
                        DAQM::Integer_parametrization_report& r) {
    DAQM::internal::cancel_residuals(p.problem->domain, p.lattice, r, 30., 200000, target);
    return DAQM::internal::lattice_defects(p.problem->domain, p.lattice).cells;
  };
  Plane_lattice free_flow = perturbed(), more = perturbed(), fewer = perturbed();
  ASSERT_GT(free_flow.singular_faces(), 20u);
  const double start = DAQM::internal::lattice_defects(free_flow.problem->domain, free_flow.lattice).cells;
  DAQM::Integer_parametrization_report r0, r_more, r_fewer;
  const double unsteered = cells_after(free_flow, {}, r0);
  const double steered_up = cells_after(more, {2. * start, 0.01}, r_more);
  const double steered_down = cells_after(fewer, {0.5 * start, 0.01}, r_fewer);
  EXPECT_EQ(r0.steered_moves, 0u);
  EXPECT_GT(r_more.largest_steering, 0.);
  EXPECT_LT(r_fewer.largest_steering, 0.);
  EXPECT_GT(r_more.steered_moves, 0u);
  EXPECT_GE(steered_up, unsteered);
  EXPECT_LE(steered_down, unsteered);
  for (const Plane_lattice* p : {&free_flow, &more, &fewer}) EXPECT_EQ(p->singular_faces(), 0u);
}

TEST(IntegerParametrization, SingularPointOfAQuarterTurnFaceIsWhereItsTwoChartsAgree) {
  // One face (0, 1, 2) whose matching turns a quarter on edge (1, 2): v2's
  // lattice seen from v0 through v1 and seen straight differ by that turn.
  struct One_face { std::vector<std::array<std::uint32_t, 3>> triangles{{0u, 1u, 2u}}; } d;
  DAQM::internal::Integer_lattice L;
  L.edge_vertices = {{0u, 1u}, {1u, 2u}, {0u, 2u}};
  L.rotation = {0, 1, 0};
  L.face_edges = {{0u, 1u, 2u}};
  L.vertex_edge_offsets = {0, 2, 3, 3};
  L.vertex_edges = {0u, 2u, 1u};
  L.offset = {{0, 0}, {0, 0}, {0, 0}};  // one lattice point: the singular point is it
  EXPECT_DOUBLE_EQ(DAQM::internal::singular_point_offset(d, L, 0), 0.);
  L.offset = {{1, 0}, {0, 0}, {1, 0}};  // both charts put v2 on (1, 0): the point is v2
  EXPECT_DOUBLE_EQ(DAQM::internal::singular_point_offset(d, L, 0), 0.);
  // v2 on (1, 0) through v1, on (0, 0) straight: the fixed point of the quarter
  // turn that maps one chart to the other is the centre (1/2, 1/2) of a cell,
  // one unit (L1) from the nearest corner; the extraction would get a triangle.
  L.offset = {{1, 0}, {0, 0}, {0, 0}};
  EXPECT_DOUBLE_EQ(DAQM::internal::singular_point_offset(d, L, 0), 1.);
  // Two units apart: the point is the lattice point (0, 1), one step off v0.
  L.offset = {{1, 0}, {0, 1}, {0, 0}};
  EXPECT_NEAR(DAQM::internal::singular_point_offset(d, L, 0), 1., 1e-12);
}

TEST(IntegerParametrization, VertexMovesKeepEveryFaceSumAndRemoveAFlip) {
  Plane_lattice p(20, 0.1);
  // Move one interior vertex two cells along x: the sums stay zero (a move is
  // a gradient), but its triangles fold over; remove_flips moves it back.
  const auto& d = p.problem->domain;
  p.round_off(p.vertex_at(0.5, 0.5), Eigen::Vector2i(2, 0));
  EXPECT_EQ(p.singular_faces(), 0u);
  DAQM::Integer_parametrization_report r;
  DAQM::internal::count_lattice_defects(d, p.lattice, r);
  EXPECT_GT(r.flipped_faces + r.long_edges, 0u);
  DAQM::internal::remove_flips(d, p.lattice, r);
  DAQM::internal::count_lattice_defects(d, p.lattice, r);
  EXPECT_EQ(r.flipped_faces, 0u);
  EXPECT_EQ(r.long_edges, 0u);
  EXPECT_EQ(p.singular_faces(), 0u);
}

TEST(IntegerParametrization, AnIslandOfRoundingJoinsTheClusterAroundIt) {
  // Cells of 0.2 on a grid of 0.05: the vertex at (0.4, 0.4) is inside the
  // cluster of lattice point (2, 2). Rounded one cell off, it is an island:
  // no flip, no long edge, every face sum zero, but the extraction could not
  // collapse the ring around it. remove_flips moves it back.
  Plane_lattice p(20, 0.2);
  const auto& d = p.problem->domain;
  const std::uint32_t v = p.vertex_at(0.4, 0.4);
  for (std::size_t e = 0; e < p.lattice.edge_vertices.size(); ++e)
    if (p.lattice.edge_vertices[e][0] == v || p.lattice.edge_vertices[e][1] == v)
      ASSERT_EQ(p.lattice.offset[e], Eigen::Vector2i::Zero());
  const std::size_t edges_of_v = p.round_off(v, Eigen::Vector2i(1, 0));
  ASSERT_GT(edges_of_v, 0u);
  EXPECT_EQ(p.singular_faces(), 0u);
  DAQM::Integer_parametrization_report r;
  DAQM::internal::count_lattice_defects(d, p.lattice, r);
  EXPECT_EQ(r.flipped_faces + r.long_edges, 0u);  // nothing for flip removal to see
  DAQM::internal::remove_flips(d, p.lattice, r);
  EXPECT_EQ(r.islands_joined, 1u);
  for (std::size_t e = 0; e < p.lattice.edge_vertices.size(); ++e)
    if (p.lattice.edge_vertices[e][0] == v || p.lattice.edge_vertices[e][1] == v)
      EXPECT_EQ(p.lattice.offset[e], Eigen::Vector2i::Zero());
  EXPECT_EQ(p.singular_faces(), 0u);
}

TEST(IntegerParametrization, NoPositionSingularityLeftOnSphereTorusAndOpenCylinder) {
  const Mesh meshes[3] = {make_sphere(1., 4), make_torus(1., 0.4, 60, 24), make_cylinder(0.5, 2., 48, 48)};
  const char* names[3] = {"sphere", "torus", "open cylinder"};
  for (int k = 0; k < 3; ++k) {
    const Poses poses(meshes[k]);
    Mesh quad;
    const auto r = DAQM::quadrangulate_poses(poses.reference_mesh(), poses, quad, static_options(800));
    const auto& ip = r.report.integer_parametrization;
    EXPECT_EQ(ip.position_singularities_after, 0u) << names[k] << " (before: " << ip.position_singularities_before << ")";
    // The flow leaves a unit where no path improves it (a singular point that
    // no single edge change brings nearer a corner); the later steps mend it,
    // as the checks below show. On this torus that happens at some scales
    // (727 and 790 quads, one and two units) and not at others (698, 775, 859).
    EXPECT_LE(ip.unresolved_units, k == 1 ? 2u : 0u) << names[k];
    EXPECT_EQ(ip.singularities_off_corners, 0u) << names[k] << " (before: " << ip.singularities_off_corners_before << ")";
    EXPECT_EQ(r.report.extraction.triangles + r.report.extraction.other_faces, 0u) << names[k];
    EXPECT_EQ(DAQM::count_mesh_elements(quad).quads, quad.number_of_faces()) << names[k];
    // With every face sum zero and the singular points on corners, the offsets
    // span as many cells as the extraction makes quads.
    const double quads = double(r.report.extraction.quads);
    EXPECT_NEAR(ip.lattice_cells, quads, 0.02 * quads + 4.) << names[k] << " (before the flow: " << ip.lattice_cells_before << ")";
  }
}

TEST(IntegerParametrization, ReSolvedLatticePointsStayInTheirTangentPlanesOnASphereAFewCellsAround) {
  // Each re-solved point lies in its vertex's tangent plane, so on the unit
  // sphere it is never inside, and a point t away from its vertex is
  // sqrt(1 + t^2) - 1 outside. Free in space (the solve before 2026-12-22)
  // the points sank up to a quarter of a cell inside on this sphere (and a
  // cell into samba's hand).
  const Poses poses(make_sphere(1., 3));
  for (double faces : {100., 200.}) {
    Mesh quad;
    const auto r = DAQM::quadrangulate_poses(poses.reference_mesh(), poses, quad, static_options(faces).store_fields(true));
    const double h = r.report.position_field.lattice_scale;
    const auto& fields = r.fields;
    ASSERT_EQ(fields.lattice_point.size(), fields.points.size());
    double farthest = 0., lowest = 1e300, highest = -1e300;
    for (std::size_t v = 0; v < fields.points.size(); ++v) {
      const double t = (fields.lattice_point[v] - fields.points[v]).norm();
      const double height = fields.lattice_point[v].norm() - fields.points[v].norm();
      farthest = std::max(farthest, t / h);
      lowest = std::min(lowest, height / h);
      highest = std::max(highest, (height - (std::sqrt(1. + t * t) - 1.)) / h);
    }
    EXPECT_LT(farthest, 1.2) << faces;        // a lattice point of its own cell or the next
    EXPECT_GT(lowest, -0.01) << faces;        // never inside
    EXPECT_LT(highest, 0.05) << faces;        // no higher than its tangent plane
  }
}

TEST(IntegerParametrization, TorusIsAlmostAllRegular) {
  const Poses poses(make_torus(1., 0.4, 90, 36));
  Mesh quad;
  DAQM::quadrangulate_poses(poses.reference_mesh(), poses, quad, static_options(1500));
  const std::size_t irregular = irregular_interior_vertices(quad);
  EXPECT_LE(double(irregular), 0.05 * double(quad.number_of_vertices())) << irregular << " of " << quad.number_of_vertices();
}

TEST(IntegerParametrization, SharedSetsHaveNoPositionSingularityAndFewIrregularVertices) {
  const std::string dir = shared_data_dir();
  if (dir.empty()) GTEST_SKIP() << "../shared/data is absent";
  for (const std::string& set : shared_sets_present(dir)) {
    const Poses poses = DAQM::read_pose_set({dir + "/" + set + "/0000.obj"});
    Mesh quad;
    const auto r = DAQM::quadrangulate_poses(
        poses.reference_mesh(), poses, quad,
        DAQM::parameters::number_of_output_faces(3000.).extremal_combiner(DAQM::Reference_combiner()).steered_face_count(true));
    const auto& ip = r.report.integer_parametrization;
    EXPECT_EQ(ip.position_singularities_after, 0u) << set << " (before: " << ip.position_singularities_before << ")";
    // Nearly every singular point sits on a corner of its face, where the
    // extraction puts the irregular vertex (the few left are where no
    // partner was found). Measured on samba, 2800-4000 quads: 0-5 of 58-62;
    // before the flow's corner rule, 16-41.
    EXPECT_LE(double(ip.singularities_off_corners), 0.1 * double(ip.cross_singular_faces) + 2.)
        << set << " (before: " << ip.singularities_off_corners_before << " of " << ip.cross_singular_faces << ")";
    const std::size_t irregular = irregular_interior_vertices(quad);
    EXPECT_LT(double(irregular), 0.10 * double(quad.number_of_vertices()))
        << set << ": " << irregular << " of " << quad.number_of_vertices();
    // The flow steered toward the face count (`steered_face_count`): the first attempt fits within
    // 4 % (unsteered, the flow lost 4-16 % of the cells on the characters).
    EXPECT_NEAR(double(r.report.attempt_faces.front()), 3000., 120.)
        << set << ": attempts " << r.report.sizing_attempts() << ", lattice cells before the flow " << ip.lattice_cells_before;
  }
}

TEST(CrossField, SalientGuidanceAddsAtMostHalfTheSingularitiesOfNoGuidance) {
  const std::string dir = shared_data_dir();
  if (dir.empty()) GTEST_SKIP() << "../shared/data is absent";
  for (const std::string& set : shared_sets_present(dir)) {
    const Poses poses = DAQM::read_pose_set({dir + "/" + set + "/0000.obj"});
    std::size_t count[2];
    for (int guided = 0; guided < 2; ++guided) {
      Mesh quad;
      const auto common = DAQM::parameters::number_of_output_faces(3000.).extremal_combiner(DAQM::Reference_combiner());
      const auto r = guided ? DAQM::quadrangulate_poses(poses.reference_mesh(), poses, quad, common)
                            : DAQM::quadrangulate_poses(poses.reference_mesh(), poses, quad,
                                                        common.orientation_guidance(DAQM::No_guidance()));
      count[guided] = r.report.cross_field.singularities.size();
    }
    EXPECT_LE(double(count[1]), 1.5 * double(count[0]) + 2.) << set << ": curvature " << count[1] << ", none " << count[0];
  }
}

TEST(IntegerParametrization, GroupedKeepsEachKeysValuesInOrderLikeAVectorPerKey) {
  // The extraction's clusters and the island join's members: flat arrays
  // instead of a vector per vertex, the same groups in the same order.
  std::mt19937 random(3);
  const std::size_t keys = 50;
  std::vector<std::pair<std::size_t, int>> pairs;
  for (int i = 0; i < 400; ++i) pairs.push_back({std::size_t(random() % 37), int(random() % 1000)});
  std::vector<std::vector<int>> expected(keys);
  for (const auto& [k, v] : pairs) expected[k].push_back(v);
  const DAQM::internal::Grouped<int> grouped(keys, [&](const auto& put) {
    for (const auto& [k, v] : pairs) put(k, v);
  });
  ASSERT_EQ(grouped.number_of_keys(), keys);
  std::size_t empty = 0;
  for (std::size_t k = 0; k < keys; ++k) {
    const auto range = grouped[k];
    EXPECT_EQ(std::vector<int>(range.begin(), range.end()), expected[k]) << "key " << k;
    EXPECT_EQ(range.size(), expected[k].size());
    empty += range.empty();
  }
  EXPECT_EQ(empty, keys - 37);  // keys 37 .. 49 never emitted
}
