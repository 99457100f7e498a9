// Extraction, pure quads and transfer (section 6): topology, counts, shapes.
#include "test_meshes.h"

using namespace daqm_test;

namespace {

/// Counts of a polygon mesh, as the issue states them.
struct Topology {
  std::size_t faces = 0, quads = 0, vertices = 0, boundary_edges = 0, components = 0;
  long euler = 0;
  bool valid = false;
};

Topology topology(const Mesh& m) {
  Topology t;
  t.valid = CGAL::is_valid_polygon_mesh(m);
  t.faces = m.number_of_faces();
  t.vertices = m.number_of_vertices();
  for (Face f : m.faces()) t.quads += CGAL::degree(f, m) == 4;
  for (auto e : m.edges()) t.boundary_edges += m.is_border(e);
  t.euler = long(m.number_of_vertices()) - long(m.number_of_edges()) + long(m.number_of_faces());
  return t;
}

/// Torus of radii R, r around the z axis.
Mesh make_torus(double R, double r, int around, int tube) {
  Mesh m;
  const double pi = 3.14159265358979323846;
  for (int j = 0; j < around; ++j)
    for (int i = 0; i < tube; ++i) {
      const double a = 2. * pi * j / around, b = 2. * pi * i / tube;
      m.add_vertex(Point((R + r * std::cos(b)) * std::cos(a), (R + r * std::cos(b)) * std::sin(a), r * std::sin(b)));
    }
  auto v = [&](int i, int j) { return Vertex(std::uint32_t((j % around) * tube + (i % tube))); };
  for (int j = 0; j < around; ++j)
    for (int i = 0; i < tube; ++i) {
      m.add_face(v(i, j), v(i + 1, j), v(i + 1, j + 1));
      m.add_face(v(i, j), v(i + 1, j + 1), v(i, j + 1));
    }
  return m;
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
    EXPECT_EQ(t.euler, 2 - 2 * genus);
    EXPECT_NEAR(double(t.faces), 800., 40.) << "genus " << genus;
    EXPECT_LT(r.embedding.max_distance, 1e-9);
  }
}
