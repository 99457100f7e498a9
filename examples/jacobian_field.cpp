// The Jacobian field alone: per face, the 2 x 2 Jacobian J_0i of the map from
// pose 0 to a pose, in orthonormal frames of the face in both poses (the
// paper's section 4.2), from two vertex point maps on one mesh. Two poses of
// a 2 x 1 plane whose Jacobians are known exactly:
//  - an affine map, x' = 2x + 0.5y, y' = y: every face's J has the singular
//    values of that matrix (the frames turn J, not its singular values) and
//    its determinant, 2;
//  - the plane rolled into half a cylinder of radius 2 / pi, an isometry:
//    singular values 1, up to the chords' shortening (1 - s^2 / 24R^2 for a
//    triangle side s).
// The example prints the largest deviation from each and fails if one is off.
//   build/examples/jacobian_field
#include <CGAL/deformation_aware_quad_meshing.h>

#include <CGAL/boost/graph/generators.h>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <iostream>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;
using Mesh = DAQM::Pose_set<>::Mesh;
using Point = Mesh::Point;

int main() {
  // 40 x 20 cells over [0, 2] x [0, 1], two triangles each.
  Mesh mesh;
  CGAL::make_grid(40, 20, mesh, [](int i, int j) { return Point(2. * i / 40, 1. * j / 20, 0.); }, true);

  // A pose is a vertex point map of the reference mesh: here a property map of it.
  auto pose_map = mesh.add_property_map<Mesh::Vertex_index, Point>("v:pose").first;
  auto jacobian = mesh.add_property_map<Mesh::Face_index, Eigen::Matrix2d>("f:jacobian").first;
  auto status = mesh.add_property_map<Mesh::Face_index, DAQM::Face_pose_status>("f:status").first;

  auto largest_deviation = [&](const Eigen::Vector2d& expected_singular_values, double expected_determinant) {
    const DAQM::Pose_face_counts counts = DAQM::face_jacobians(mesh, pose_map, jacobian, status);
    double worst = counts.valid == mesh.number_of_faces() ? 0. : 1e300;
    for (Mesh::Face_index f : mesh.faces()) {
      const Eigen::Matrix2d& J = jacobian[f];
      const Eigen::Vector2d s = Eigen::JacobiSVD<Eigen::Matrix2d>(J).singularValues();
      worst = std::max({worst, (s - expected_singular_values).cwiseAbs().maxCoeff(),
                        std::abs(J.determinant() - expected_determinant)});
    }
    return worst;
  };

  const Eigen::Matrix2d A = (Eigen::Matrix2d() << 2., 0.5, 0., 1.).finished();
  for (Mesh::Vertex_index v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    const Eigen::Vector2d q = A * Eigen::Vector2d(p.x(), p.y());
    pose_map[v] = Point(q.x(), q.y(), 0.);
  }
  const double affine = largest_deviation(Eigen::JacobiSVD<Eigen::Matrix2d>(A).singularValues(), A.determinant());

  const double R = 2. / CGAL_PI;
  for (Mesh::Vertex_index v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    pose_map[v] = Point(R * std::sin(p.x() / R), p.y(), R * (1. - std::cos(p.x() / R)));
  }
  const double side = 2. / 40;
  const double shortening = side * side / (24. * R * R);
  const double rolled = largest_deviation(Eigen::Vector2d(1., 1.), 1.);

  std::cout << "affine pose: largest deviation of J's singular values and determinant " << affine << "\n"
            << "rolled pose: largest deviation from an isometry " << rolled << " (chords shorten by up to "
            << shortening << ")\n";
  const bool ok = affine < 1e-9 && rolled < 4. * shortening;
  std::cout << (ok ? "the Jacobians are those of the maps\n" : "WRONG: a Jacobian is not that of its map\n");
  return ok ? 0 : 1;
}
