// A pose metric of one's own, a model of PoseMetric: quads sized by a signal
// painted on the surface (a texture, a simulation field: one value per
// vertex, the same in every pose) rather than by the shape. In each pose the
// metric of a face is (|H| + eps) I, |H| the largest absolute eigenvalue of
// the signal's Hessian H on the deformed surface (the paper's section 4
// suggests a texture's Hessian): a signal sin(w x) asks for edges about 1/w
// long, square quads, and where a pose stretches the signal, longer ones.
// (|H| itself, anisotropic, would ask for quads ten times longer around the
// arm than along it here.)
//
// The Hessian of a per-vertex signal: each vertex's gradient is the area-
// weighted mean of its faces' gradients (of the linear interpolant), and a
// face's Hessian is the gradient of those vertex gradients across it,
// symmetrized. On a regular planar grid this is exact for a quadratic
// signal, which the example checks first; then it paints a chirp on the arm
// (faster toward the hand), checks that the metric asks for denser quads at
// the hand, and remeshes the arm with it.
//   build/examples/scalar_hessian_metric [FACES [QUADS.obj]]
#include <CGAL/deformation_aware_quad_meshing.h>

#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <vector>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;
using Pose_set = DAQM::Pose_set<>;
using Mesh = Pose_set::Mesh;

class Scalar_hessian_metric {
public:
  static constexpr bool requires_curvature = false;
  static constexpr bool is_scaled_identity = false;

  /// `signal`: one value per vertex of the reference mesh; `floor`: eps of
  /// (|H| + eps) I, the metric where the signal is flat.
  Scalar_hessian_metric(const Pose_set& poses, std::vector<double> signal, double floor)
      : m_poses(&poses), m_signal(std::move(signal)), m_floor(floor) {
    const Mesh& m = poses.reference_mesh();
    m_vertex_faces.resize(m.number_of_vertices());
    for (Mesh::Face_index f : m.faces()) {
      std::array<std::size_t, 3> t{};
      int k = 0;
      for (Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m)) t[k++] = std::size_t(v);
      for (std::size_t v : t) m_vertex_faces[v].push_back(m_triangles.size());
      m_triangles.push_back(t);
    }
  }

  /// The signal's Hessian on face f of pose i, a symmetric 3 x 3 world tensor
  /// (zero along the face's normal).
  Eigen::Matrix3d hessian(std::size_t pose, std::size_t f) const {
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    const auto& t = m_triangles[f];
    std::array<Eigen::Vector3d, 3> hat;  // gradients of the face's three hat functions
    face_gradient(pose, f, &hat);
    for (int k = 0; k < 3; ++k) h += vertex_gradient(pose, t[k]) * hat[k].transpose();
    return 0.5 * (h + h.transpose());
  }

  DAQM::Tangent_tensor operator()(const DAQM::Face_pose_data& d) const {
    const Eigen::Matrix2d h = d.frame.local(hessian(d.pose, d.face)).matrix();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> e(h);
    return DAQM::Tangent_tensor::identity(e.eigenvalues().cwiseAbs().maxCoeff() + m_floor);
  }

private:
  Eigen::Vector3d point(std::size_t pose, std::size_t v) const {
    const auto& p = m_poses->positions(pose)[v];
    return {p.x(), p.y(), p.z()};
  }
  // The gradient of the signal's linear interpolant on face f (and, if
  // asked, of its hat functions); returns it with the face's area.
  std::pair<Eigen::Vector3d, double> face_gradient(std::size_t pose, std::size_t f,
                                                   std::array<Eigen::Vector3d, 3>* hat = nullptr) const {
    const auto& t = m_triangles[f];
    const Eigen::Vector3d p[3] = {point(pose, t[0]), point(pose, t[1]), point(pose, t[2])};
    const Eigen::Vector3d n2 = (p[1] - p[0]).cross(p[2] - p[0]);  // twice the area times the normal
    const double twice_area = n2.norm();
    if (!(twice_area > 0.)) return {Eigen::Vector3d::Zero(), 0.};
    const Eigen::Vector3d n = n2 / twice_area;
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      // The hat function of corner k rises toward it, across the opposite edge.
      const Eigen::Vector3d grad = n.cross(p[(k + 2) % 3] - p[(k + 1) % 3]) / twice_area;
      if (hat) (*hat)[k] = grad;
      g += m_signal[t[k]] * grad;
    }
    return {g, 0.5 * twice_area};
  }
  Eigen::Vector3d vertex_gradient(std::size_t pose, std::size_t v) const {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double area = 0.;
    for (std::size_t f : m_vertex_faces[v]) {
      const auto [g, a] = face_gradient(pose, f);
      sum += a * g;
      area += a;
    }
    return area > 0. ? Eigen::Vector3d(sum / area) : Eigen::Vector3d::Zero();
  }

  const Pose_set* m_poses;
  std::vector<double> m_signal;
  double m_floor;
  std::vector<std::array<std::size_t, 3>> m_triangles;
  std::vector<std::vector<std::size_t>> m_vertex_faces;
};

namespace {

// A planar grid of n x n squares, each cut along the same diagonal.
Pose_set planar_grid(int n) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.add_vertex(Mesh::Point(double(i) / n, double(j) / n, 0.));
  auto v = [n](int i, int j) { return Mesh::Vertex_index(Mesh::size_type(j * (n + 1) + i)); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.add_face(v(i, j), v(i + 1, j), v(i + 1, j + 1));
      m.add_face(v(i, j), v(i + 1, j + 1), v(i, j + 1));
    }
  return Pose_set(std::move(m));
}

} // namespace

int main(int argc, char** argv) {
  const double faces = argc > 1 ? std::atof(argv[1]) : 1000.;

  // 1. Exact on a quadratic signal: u = x^2 + 3xy has H = [[2, 3], [3, 0]],
  //    on every face whose corners' rings are whole (away from the border).
  const int n = 16;
  const Pose_set grid = planar_grid(n);
  std::vector<double> u;
  for (const auto& p : grid.positions(0)) u.push_back(p.x() * p.x() + 3. * p.x() * p.y());
  const Scalar_hessian_metric on_grid(grid, u, 0.);
  Eigen::Matrix3d exact = Eigen::Matrix3d::Zero();
  exact.topLeftCorner<2, 2>() << 2., 3., 3., 0.;
  double worst = 0.;
  std::size_t interior = 0;
  for (Mesh::Face_index f : grid.reference_mesh().faces()) {
    bool inside = true;
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(grid.reference_mesh().halfedge(f), grid.reference_mesh())) {
      const auto& p = grid.positions(0)[std::size_t(v)];
      inside = inside && p.x() > 0.5 / n && p.x() < 1. - 0.5 / n && p.y() > 0.5 / n && p.y() < 1. - 0.5 / n;
    }
    if (!inside) continue;
    ++interior;
    worst = std::max(worst, (on_grid.hessian(0, std::size_t(f)) - exact).norm());
  }
  std::cout << "quadratic signal on a grid: largest Hessian error " << worst << " over " << interior << " faces\n";
  if (!(worst < 1e-9) || interior == 0) return 1;

  // 2. A chirp painted on the arm: u = sin(2 pi (x + 0.4 x^2)) along the
  //    straight arm (x in [0, 4]), four times faster at the hand than at the
  //    shoulder. The metric's density sqrt(det G) (combined over the poses)
  //    must be higher at the hand.
  Pose_set arm = DAQM::make_arm_poses(4);
  Mesh& mesh = arm.reference_mesh();
  std::vector<double> chirp;
  for (const auto& p : arm.positions(0)) {
    const double x = std::clamp(p.x(), 0., 4.);
    chirp.push_back(std::sin(2. * CGAL_PI * (x + 0.4 * x * x)));
  }
  const Scalar_hessian_metric signal_metric(arm, chirp, 2.);
  auto metric = mesh.add_property_map<Mesh::Face_index, Eigen::Matrix3d>("f:metric").first;
  auto guidance = mesh.add_property_map<Mesh::Face_index, DAQM::Guidance_direction>("f:guidance").first;
  DAQM::Approximate_maximum_combiner g_max;
  DAQM::compute_deformation_metric(mesh, arm, signal_metric, g_max, DAQM::No_guidance(), metric, guidance,
                                   DAQM::parameters::number_of_threads(2));
  double density[2] = {0., 0.}, area[2] = {0., 0.};
  for (Mesh::Face_index f : mesh.faces()) {
    const Mesh::Point c = CGAL::centroid(mesh.point(mesh.source(mesh.halfedge(f))), mesh.point(mesh.target(mesh.halfedge(f))),
                                         mesh.point(mesh.target(mesh.next(mesh.halfedge(f)))));
    const int part = c.x() < 1. ? 0 : c.x() > 3. ? 1 : -1;  // shoulder, hand
    if (part < 0) continue;
    const double a = std::sqrt(CGAL::Polygon_mesh_processing::face_area(f, mesh));
    // G is stored as a world tensor: its two nonzero eigenvalues are the face's.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e(metric[f]);
    density[part] += a * a * std::sqrt(std::max(e.eigenvalues()(1), 0.) * std::max(e.eigenvalues()(2), 0.));
    area[part] += a * a;
  }
  const double shoulder = density[0] / area[0], hand = density[1] / area[1];
  std::cout << "metric density (unit quads per unit area): shoulder " << shoulder << ", hand " << hand << '\n';
  if (!(hand > 2. * shoulder)) return 1;

  // 3. The whole pipeline with it: the quads follow the signal.
  Mesh quad;
  const auto result = DAQM::quadrangulate_poses(mesh, arm, quad,
                                                DAQM::parameters::pose_metric(signal_metric)
                                                    .number_of_output_faces(faces)
                                                    .number_of_threads(2));
  std::size_t quads[2] = {0, 0};
  for (Mesh::Face_index f : quad.faces()) {
    const double x = quad.point(quad.source(quad.halfedge(f))).x();
    if (x < 1.) ++quads[0];
    else if (x > 3.) ++quads[1];
  }
  if (argc > 2 && !CGAL::IO::write_polygon_mesh(argv[2], quad, CGAL::parameters::stream_precision(17))) {
    std::cerr << argv[2] << ": cannot be written\n";
    return 1;
  }
  std::cout << quad.number_of_faces() << " quads (" << result.report.sizing_attempts() << " sizing attempts): "
            << quads[0] << " at the shoulder, " << quads[1] << " at the hand (x beyond 3)\n";
  return std::abs(double(quad.number_of_faces()) - faces) <= 0.1 * faces && quads[1] > quads[0] ? 0 : 1;
}
