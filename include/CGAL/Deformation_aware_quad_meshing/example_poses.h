// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_EXAMPLE_POSES_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_EXAMPLE_POSES_H

#include <CGAL/Deformation_aware_quad_meshing/pose_set.h>

#include <CGAL/number_type_config.h>  // CGAL_PI

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// Parameters of the bundled example: a capsule "arm" along x, upper arm on
/// [0, length/2], forearm beyond, bent at the elbow about z by linear blend
/// skinning while the forearm stretches along its axis.
struct Arm_example {
  double length = 4.;              ///< of the cylindrical part, on [0, length] along x (each cap adds a radius)
  double radius = 0.5;             ///< of the cylinder and the caps
  int around = 48;                 ///< vertices per ring
  int along = 64;                  ///< rings on the cylindrical part
  int cap_rings = 12;              ///< rings per hemispherical cap
  double max_bend_degrees = 100.;  ///< elbow angle of the last pose
  double max_stretch = 1.35;       ///< forearm stretch factor of the last pose
  double blend_width = 0.5;        ///< half width of the skinning blend around the elbow
};

/// The arm in `poses` poses (pose 0 straight and unstretched, then bending
/// and stretching linearly to the maximum) as a `Pose_set`.
template <typename Point = CGAL::Epick::Point_3>
Pose_set<Point> make_arm_poses(std::size_t poses, const Arm_example& a = Arm_example()) {
  if (poses == 0) throw std::invalid_argument("make_arm_poses: at least one pose");
  // Profile (x, rho): cap, cylinder, cap; the tips are single vertices.
  std::vector<std::pair<double, double>> profile;
  const double pi = CGAL_PI;
  for (int k = 1; k <= a.cap_rings; ++k) {
    const double phi = pi / 2. * (1. - double(k) / a.cap_rings);
    profile.push_back({-a.radius * std::sin(phi), a.radius * std::cos(phi)});
  }
  for (int k = 1; k < a.along; ++k) profile.push_back({a.length * k / a.along, a.radius});
  for (int k = 0; k < a.cap_rings; ++k) {
    const double phi = pi / 2. * double(k) / a.cap_rings;
    profile.push_back({a.length + a.radius * std::sin(phi), a.radius * std::cos(phi)});
  }
  std::vector<Eigen::Vector3d> rest;
  rest.push_back({-a.radius, 0., 0.});
  for (const auto& [x, rho] : profile)
    for (int j = 0; j < a.around; ++j) {
      const double t = 2. * pi * j / a.around;
      rest.push_back({x, rho * std::cos(t), rho * std::sin(t)});
    }
  rest.push_back({a.length + a.radius, 0., 0.});
  const std::size_t tip = rest.size() - 1, rings = profile.size();
  auto ring_vertex = [&](std::size_t r, int j) { return std::size_t(1 + r * a.around + (j % a.around)); };

  CGAL::Surface_mesh<Point> mesh;
  for (const auto& p : rest) mesh.add_vertex(Point(p.x(), p.y(), p.z()));
  using V = typename CGAL::Surface_mesh<Point>::Vertex_index;
  auto tri = [&](std::size_t i, std::size_t j, std::size_t k) { mesh.add_face(V(i), V(j), V(k)); };
  for (int j = 0; j < a.around; ++j) tri(0, ring_vertex(0, j + 1), ring_vertex(0, j));
  for (std::size_t r = 0; r + 1 < rings; ++r)
    for (int j = 0; j < a.around; ++j) {
      tri(ring_vertex(r, j), ring_vertex(r, j + 1), ring_vertex(r + 1, j + 1));
      tri(ring_vertex(r, j), ring_vertex(r + 1, j + 1), ring_vertex(r + 1, j));
    }
  for (int j = 0; j < a.around; ++j) tri(tip, ring_vertex(rings - 1, j), ring_vertex(rings - 1, j + 1));

  Pose_set<Point> set(mesh, "arm pose 0");
  const Eigen::Vector3d elbow(a.length / 2., 0., 0.);
  for (std::size_t i = 1; i < poses; ++i) {
    const double s = double(i) / double(poses - 1);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(s * a.max_bend_degrees * pi / 180., Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Matrix3d S = Eigen::Vector3d(1. + s * (a.max_stretch - 1.), 1., 1.).asDiagonal();
    std::vector<Point> p;
    for (const auto& x : rest) {
      const double u = std::clamp((x.x() - (elbow.x() - a.blend_width)) / (2. * a.blend_width), 0., 1.);
      const double w = u * u * (3. - 2. * u);
      const Eigen::Vector3d y = (1. - w) * x + w * (elbow + R * S * (x - elbow));
      p.emplace_back(y.x(), y.y(), y.z());
    }
    set.add_pose(std::move(p), "arm pose " + std::to_string(i));
  }
  return set;
}

/// Parameters of the second example: a head (a sphere along z) with a mouth,
/// a slit along the equator facing +x whose two lips coincide in pose 0 and
/// part in the later poses. The slit is a boundary loop that pose 0 cannot
/// show: a remesher that joins the lips by closeness fills the open mouth.
struct Mouth_example {
  double radius = 1.;                ///< of the sphere
  int around = 96;                   ///< vertices per latitude ring
  int rings = 48;                    ///< latitude bands, pole to pole (even)
  double mouth_half_width = 0.6;     ///< half the mouth's angular width, radians
  double max_opening = 0.35;         ///< how far each lip moves (along z) in the last pose
  double lip_falloff = 0.7;          ///< latitude, radians, over which the opening fades
  /// The opening across the mouth is `cos(pi / 2 * t)^corner_exponent` at a
  /// fraction `t` of the half-width: 2 lets the corners open gently, 1 or
  /// less opens them wide, so that the triangles at a corner stretch several
  /// times (the case where quads make webs across the corner).
  double corner_exponent = 2.;
};

/// The head in `poses` poses: pose 0 with the mouth shut, then opening
/// linearly to `max_opening`. The lips are separate vertices of one boundary
/// loop; the mouth's corners are shared.
template <typename Point = CGAL::Epick::Point_3>
Pose_set<Point> make_mouth_poses(std::size_t poses, const Mouth_example& a = Mouth_example()) {
  if (poses == 0) throw std::invalid_argument("make_mouth_poses: at least one pose");
  if (a.rings < 4 || a.rings % 2 || a.around < 8) throw std::invalid_argument("make_mouth_poses: rings must be even and >= 4, around >= 8");
  const double pi = CGAL_PI;
  auto longitude = [&](int j) { return 2. * pi * j / a.around - pi; };  // 0 at +x for j = around / 2
  auto in_mouth = [&](int j) { return std::abs(longitude(j)) < a.mouth_half_width; };
  // Rest positions with a side: +1 on the upper lip, -1 on the lower, 0 elsewhere.
  std::vector<Eigen::Vector3d> rest;
  std::vector<int> side;
  auto add = [&](double lat, int j, int s) {
    const double t = longitude(j);
    rest.push_back(a.radius * Eigen::Vector3d(std::cos(lat) * std::cos(t), std::cos(lat) * std::sin(t), std::sin(lat)));
    side.push_back(s);
    return rest.size() - 1;
  };
  const int equator = a.rings / 2;
  std::vector<std::vector<std::size_t>> upper(a.rings + 1, std::vector<std::size_t>(a.around)), lower = upper;
  for (int k = 0; k <= a.rings; ++k) {
    const double lat = -pi / 2. + pi * k / a.rings;
    for (int j = 0; j < a.around; ++j) {
      if ((k == 0 || k == a.rings) && j > 0) { upper[k][j] = lower[k][j] = upper[k][0]; continue; }
      const int s = k > equator ? 1 : k < equator ? -1 : 0;
      upper[k][j] = lower[k][j] = add(lat, j, s);
      if (k == equator && in_mouth(j)) { upper[k][j] = rest.size() - 1; side.back() = 1; lower[k][j] = add(lat, j, -1); }
    }
  }
  CGAL::Surface_mesh<Point> mesh;
  for (const auto& p : rest) mesh.add_vertex(Point(p.x(), p.y(), p.z()));
  using V = typename CGAL::Surface_mesh<Point>::Vertex_index;
  auto tri = [&](std::size_t i, std::size_t j, std::size_t k) {
    if (i != j && j != k && k != i) mesh.add_face(V(i), V(j), V(k));
  };
  for (int k = 0; k < a.rings; ++k) {
    // A band below the equator uses the lower lip, one above it the upper.
    const auto& lip = k < equator ? lower : upper;
    for (int j = 0; j < a.around; ++j) {
      const int j1 = (j + 1) % a.around;
      tri(lip[k][j], lip[k][j1], lip[k + 1][j1]);
      tri(lip[k][j], lip[k + 1][j1], lip[k + 1][j]);
    }
  }
  Pose_set<Point> set(mesh, "mouth pose 0");
  for (std::size_t i = 1; i < poses; ++i) {
    const double s = double(i) / double(poses - 1);
    std::vector<Point> p;
    for (std::size_t v = 0; v < rest.size(); ++v) {
      const Eigen::Vector3d& x = rest[v];
      const double t = std::atan2(x.y(), x.x()), lat = std::asin(std::clamp(x.z() / a.radius, -1., 1.));
      const double across = std::abs(t) / a.mouth_half_width, up = std::abs(lat) / a.lip_falloff;
      const double bump = across < 1. ? std::pow(std::cos(pi / 2. * across), a.corner_exponent) : 0.;
      const double fade = up < 1. ? std::pow(1. - up, 2) : 0.;
      const Eigen::Vector3d y = x + Eigen::Vector3d(0., 0., side[v] * s * a.max_opening * bump * fade);
      p.emplace_back(y.x(), y.y(), y.z());
    }
    set.add_pose(std::move(p), "mouth pose " + std::to_string(i));
  }
  return set;
}

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
