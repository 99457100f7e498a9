// Analytic meshes and pose ranges shared by the tests.
#ifndef DAQM_TEST_MESHES_H
#define DAQM_TEST_MESHES_H

#include <CGAL/deformation_aware_quad_meshing.h>

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;
using Point = CGAL::Epick::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Face = Mesh::Face_index;
using Vertex = Mesh::Vertex_index;
using Poses = DAQM::Pose_set<Point>;

namespace daqm_test {

inline Eigen::Vector3d eig(const Point& p) { return {p.x(), p.y(), p.z()}; }
inline Point pt(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

/// The static mesh's options: `faces` quads, combine reference, no guidance.
inline auto static_options(double faces) {
  return DAQM::parameters::number_of_output_faces(
      faces, DAQM::parameters::extremal_combiner(DAQM::Reference_combiner(),
                                                 DAQM::parameters::orientation_guidance(DAQM::No_guidance())));
}

/// Grid of the unit square [0,1]^2 (z = 0), n x n cells, two triangles each.
inline Mesh make_plane(int n, double size = 1.) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.add_vertex(Point(size * i / n, size * j / n, 0.));
  auto v = [&](int i, int j) { return Vertex(std::uint32_t(j * (n + 1) + i)); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.add_face(v(i, j), v(i + 1, j), v(i + 1, j + 1));
      m.add_face(v(i, j), v(i + 1, j + 1), v(i, j + 1));
    }
  return m;
}

/// Triangles split 1-to-4 `levels` times; the point between a and b is midpoint(a, b).
inline void subdivide_1_to_4(std::vector<Eigen::Vector3d>& p, std::vector<std::array<std::size_t, 3>>& f, int levels,
                             const std::function<Eigen::Vector3d(const Eigen::Vector3d&, const Eigen::Vector3d&)>& midpoint) {
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::size_t, std::size_t>, std::size_t> mid;
    auto m = [&](std::size_t a, std::size_t b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      p.push_back(midpoint(p[a], p[b]));
      return mid[key] = p.size() - 1;
    };
    std::vector<std::array<std::size_t, 3>> g;
    for (auto& tri : f) {
      const std::size_t a = m(tri[0], tri[1]), b = m(tri[1], tri[2]), c = m(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f.swap(g);
  }
}

inline Mesh mesh_of(const std::vector<Eigen::Vector3d>& p, const std::vector<std::array<std::size_t, 3>>& f) {
  Mesh mesh;
  for (auto& q : p) mesh.add_vertex(pt(q));
  for (auto& tri : f) mesh.add_face(Vertex(std::uint32_t(tri[0])), Vertex(std::uint32_t(tri[1])), Vertex(std::uint32_t(tri[2])));
  return mesh;
}

/// Icosphere of radius r after `levels` 1-to-4 subdivisions, vertices projected.
inline Mesh make_sphere(double r, int levels) {
  const double t = (1. + std::sqrt(5.)) / 2.;
  std::vector<Eigen::Vector3d> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<std::size_t, 3>> f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11},
                                               {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                               {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9},
                                               {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (auto& q : p) q.normalize();
  subdivide_1_to_4(p, f, levels, [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return Eigen::Vector3d((a + b).normalized()); });
  for (auto& q : p) q *= r;
  return mesh_of(p, f);
}

/// The unit sphere (icosphere of `levels`) with a horn of radius `rho` and
/// length `length` along +z: the cap within 0.35 rad of the pole becomes a
/// round tip, a tube, and a smooth flare into the sphere.
inline Mesh make_sphere_with_horn(int levels, double rho, double length) {
  Mesh m = make_sphere(1., levels);
  const double cap = 0.35;
  for (auto v : m.vertices()) {
    const Eigen::Vector3d p = eig(m.point(v));
    const double theta = std::acos(std::clamp(p.z(), -1., 1.));
    if (theta >= cap) continue;
    const double s = theta / cap, phi = std::atan2(p.y(), p.x());
    double r, z;
    if (s < 0.15) {
      const double a = s / 0.15 * CGAL_PI / 2.;
      r = rho * std::sin(a);
      z = 1. + length - rho + rho * std::cos(a);
    } else if (s < 0.7) {
      r = rho;
      z = 1. + length - rho - (s - 0.15) / 0.55 * (length - rho);
    } else {
      const double u = (s - 0.7) / 0.3, w = u * u * (3. - 2. * u);
      r = rho * (1. - w) + std::sin(cap) * w;
      z = 1. - w + std::cos(cap) * w;
    }
    m.point(v) = Point(r * std::cos(phi), r * std::sin(phi), z);
  }
  return m;
}

/// The unit cube's surface, its 12 triangles split 1-to-4 at edge midpoints `levels` times.
inline Mesh make_fine_box(int levels) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 8; ++i) p.push_back(Eigen::Vector3d(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  std::vector<std::array<std::size_t, 3>> f = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                                               {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  subdivide_1_to_4(p, f, levels, [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return Eigen::Vector3d(0.5 * (a + b)); });
  return mesh_of(p, f);
}

/// Open cylinder of radius r around the z axis, z in [0, h].
inline Mesh make_cylinder(double r, double h, int around, int along) {
  Mesh m;
  const double pi = CGAL_PI;
  for (int j = 0; j <= along; ++j)
    for (int i = 0; i < around; ++i) {
      const double a = 2. * pi * i / around;
      m.add_vertex(Point(r * std::cos(a), r * std::sin(a), h * j / along));
    }
  auto v = [&](int i, int j) { return Vertex(std::uint32_t(j * around + (i % around))); };
  for (int j = 0; j < along; ++j)
    for (int i = 0; i < around; ++i) {
      m.add_face(v(i, j), v(i + 1, j), v(i + 1, j + 1));
      m.add_face(v(i, j), v(i + 1, j + 1), v(i, j + 1));
    }
  return m;
}

/// Torus of radii R, r around the z axis.
inline Mesh make_torus(double R, double r, int around, int tube) {
  Mesh m;
  const double pi = CGAL_PI;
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

/// The pose x -> f(x) of every vertex of the mesh.
inline std::vector<Point> deformed(const Mesh& m, const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& f) {
  std::vector<Point> p(m.number_of_vertices());
  for (auto v : m.vertices()) p[std::size_t(v)] = pt(f(eig(m.point(v))));
  return p;
}

/// Random symmetric positive definite tangent tensor with eigenvalues in [e^-s, e^s].
inline DAQM::Tangent_tensor random_metric(std::mt19937& rng, double s = 2.) {
  std::uniform_real_distribution<double> u(-s, s), a(0., CGAL_PI);
  const double th = a(rng);
  const Eigen::Vector2d d(std::cos(th), std::sin(th)), e(-d.y(), d.x());
  return DAQM::Tangent_tensor::from_eigen(std::exp(u(rng)), d, std::exp(u(rng)), e);
}

/// A PoseRange that streams another range in a given order.
template <typename Range>
struct Permuted_poses {
  const Range& base;
  std::vector<std::size_t> order;
  std::size_t number_of_poses() const { return order.size(); }
  template <typename F>
  void visit_pose(std::size_t i, F&& f) const { base.visit_pose(order[i], std::forward<F>(f)); }
};

/// Folder of the shared test data, or empty when it is absent.
inline std::string shared_data_dir() {
  for (const char* c : {static_cast<const char*>(std::getenv("DAQM_DATA_DIR")), DAQM_DEFAULT_DATA_DIR})
    if (c && std::filesystem::is_directory(c)) return c;
  return {};
}

/// Pose i as OBJ text with the face list `faces` (indices of `points`).
inline void write_obj(const std::string& file, const std::vector<Point>& points, const std::vector<std::array<std::size_t, 3>>& faces) {
  std::ofstream out(file);
  out.precision(17);
  for (const Point& p : points) out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  for (const auto& f : faces) out << "f " << f[0] + 1 << ' ' << f[1] + 1 << ' ' << f[2] + 1 << '\n';
}

inline std::vector<std::array<std::size_t, 3>> face_list(const Mesh& m) {
  std::vector<std::array<std::size_t, 3>> faces;
  for (Face f : m.faces()) {
    std::array<std::size_t, 3> t{};
    std::size_t k = 0;
    for (Vertex v : CGAL::vertices_around_face(m.halfedge(f), m)) t[k++] = std::size_t(v);
    faces.push_back(t);
  }
  return faces;
}

/// A pose set written twice, clean and dirty. Clean: the set and a copy of it
/// whose vertex `far` lies on the set's vertex `touch` in every pose (two
/// pieces touching at a point, by two vertices). Dirty, the same way in every
/// file: the touching vertex shared (a pinched, non-manifold vertex), a
/// duplicate of a vertex used by one face, a face on that vertex and its
/// duplicate (zero area, degenerate once merged), a flipped face, a repeated
/// face and an unused vertex.
struct Dirty_pose_files {
  std::vector<std::string> clean, dirty;
  std::size_t touch = 0, far = 0;  // far: in the copy, vertex n + far of the clean files
};

inline Dirty_pose_files write_dirty_pose_files(const Poses& set, const std::string& dir) {
  const Mesh& m = set.reference_mesh();
  const std::size_t n = m.number_of_vertices(), a = 7;
  Dirty_pose_files out;
  out.far = n - 1;
  const std::vector<std::array<std::size_t, 3>> faces = face_list(m);
  std::vector<std::array<std::size_t, 3>> dirty = faces, clean = faces;
  for (const auto& f : faces) {
    std::array<std::size_t, 3> g{f[0] + n, f[1] + n, f[2] + n}, pinched = g;
    for (std::size_t& v : pinched)
      if (v == out.far + n) v = out.touch;
    clean.push_back(g);
    dirty.push_back(pinched);
  }
  const std::size_t duplicate = 2 * n;
  std::size_t with_a = 0;
  while (std::find(dirty[with_a].begin(), dirty[with_a].end(), a) == dirty[with_a].end()) ++with_a;
  for (std::size_t& v : dirty[with_a])
    if (v == a) v = duplicate;
  dirty.push_back({a, duplicate, dirty[with_a][0] == duplicate ? dirty[with_a][1] : dirty[with_a][0]});
  std::swap(dirty[40][1], dirty[40][2]);
  dirty.push_back(dirty[100]);
  for (std::size_t i = 0; i < set.number_of_poses(); ++i) {
    std::vector<Point> p = set.positions(i);
    const Eigen::Vector3d shift = eig(p[out.touch]) - eig(p[out.far]);
    for (std::size_t v = 0; v < n; ++v) p.push_back(pt(eig(p[v]) + shift));
    out.clean.push_back((std::filesystem::path(dir) / ("clean" + std::to_string(i) + ".obj")).string());
    write_obj(out.clean.back(), p, clean);
    p.push_back(p[a]);
    p.push_back(Point(double(i), 5., 5.));
    out.dirty.push_back((std::filesystem::path(dir) / ("dirty" + std::to_string(i) + ".obj")).string());
    write_obj(out.dirty.back(), p, dirty);
  }
  return out;
}

/// The folders of `names` present in the shared test data `dir` (all seven sets by default).
inline std::vector<std::string> shared_sets_present(
    const std::string& dir, const std::vector<std::string>& names = {"cube", "cylinder", "cheburashka", "cat-poses",
                                                                     "lion-poses", "horse-gallop", "samba"}) {
  std::vector<std::string> present;
  for (const std::string& set : names)
    if (std::filesystem::is_directory(dir + "/" + set)) present.push_back(set);
  return present;
}

struct Face_maps {
  Mesh::Property_map<Face, Eigen::Matrix3d> metric;
  Mesh::Property_map<Face, DAQM::Guidance_direction> guidance;
  Mesh::Property_map<Face, DAQM::Tangent_frame> frame;
  explicit Face_maps(Mesh& m) {
    metric = m.add_property_map<Face, Eigen::Matrix3d>("f:test_metric", Eigen::Matrix3d::Zero()).first;
    guidance = m.add_property_map<Face, DAQM::Guidance_direction>("f:test_guidance").first;
    frame = m.add_property_map<Face, DAQM::Tangent_frame>("f:test_frame").first;
    DAQM::reference_face_frames(m, frame);
  }
  DAQM::Tangent_tensor local(Face f) const { return frame[f].local(metric[f]); }
};

} // namespace daqm_test

#endif
