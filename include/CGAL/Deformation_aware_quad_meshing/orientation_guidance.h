// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_ORIENTATION_GUIDANCE_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_ORIENTATION_GUIDANCE_H

#include <CGAL/Deformation_aware_quad_meshing/metric_policies.h>

#include <complex>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// \ingroup PkgDAQMRef
/// Guidance of one face on the reference pose: a unit world direction in the
/// face plane (defined up to quarter turns) and its weight (0 = no preference).
struct Guidance_direction {
  /// Unit world direction in the face plane (zero when there is none).
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  /// Its weight: 0 means no preference.
  double weight = 0.;
};

/// \name Models of the `OrientationGuidance` concept: d_i of section 5 in the pose face frame.
/// @{

/// No orientation preference.
struct No_guidance {
  /// No curvature needed.
  static constexpr bool requires_curvature = false;
  /// No guidance at all: the driver skips it.
  static constexpr bool is_none = true;
  /// The zero direction.
  Eigen::Vector2d operator()(const Face_pose_data&) const { return Eigen::Vector2d::Zero(); }
};

/// Minimum-curvature direction (the eigenvector of |S| of smaller eigenvalue).
/// Length: its saliency in [0, 1), the curvature anisotropy
/// (|kappa|_max - |kappa|_min) / (|kappa|_max + |kappa|_min + 1 / (c L)), L the
/// mesh scale and c = `flat_scale`: 0 at umbilics and where the surface is
/// flat at the scale of the mesh (whose curvature directions are noise),
/// near 1 on cylinders of radius well below c L. Scale-free and bounded, so a
/// threshold (`guidance_salient_threshold`) means the same on every mesh.
struct Curvature_guidance {
  /// Reads the shape operator of every pose.
  static constexpr bool requires_curvature = true;
  /// A real guidance.
  static constexpr bool is_none = false;
  /// c: a surface flatter than curvature 1 / (c L) has no salient direction.
  double flat_scale = 0.05;
  /// c = `flat_scale_`.
  explicit Curvature_guidance(double flat_scale_ = 0.05) : flat_scale(flat_scale_) {}
  /// The minimum-curvature direction of the face, of length its saliency.
  Eigen::Vector2d operator()(const Face_pose_data& d) const {
    const Tangent_tensor a = d.shape_operator.absolute();
    double lmin, lmax;
    a.eigenvalues(lmin, lmax);
    const Eigen::Vector2d major = a.major_eigenvector(), minor(-major.y(), major.x());
    const double saliency = (lmax - lmin) / (lmax + lmin + 1. / (flat_scale * d.mesh_scale));
    return (std::isfinite(saliency) ? std::max(saliency, 0.) : 0.) * minor;
  }
};

/// Principal stretch direction (Marcias et al. 2013): s_0 from the SVD of J_0i,
/// the pose-side singular vector of sigma_0 >= sigma_1. Length: its saliency,
/// the stretch anisotropy (sigma_0 - sigma_1) / (sigma_0 + sigma_1) in [0, 1).
struct Stretch_guidance {
  /// No curvature needed.
  static constexpr bool requires_curvature = false;
  /// A real guidance.
  static constexpr bool is_none = false;
  /// The principal stretch direction of the face, of length its saliency.
  Eigen::Vector2d operator()(const Face_pose_data& d) const {
    Eigen::JacobiSVD<Eigen::Matrix2d> svd(d.jacobian, Eigen::ComputeFullU);
    const Eigen::Vector2d s = svd.singularValues();
    if (!(s[1] > 0.)) return Eigen::Vector2d::Zero();
    return ((s[0] - s[1]) / (s[0] + s[1])) * svd.matrixU().col(0);
  }
};

/// @}

/// 4-RoSy averaging of section 5: each pulled-back d_0i = r e^{i theta} enters
/// as the representation vector r e^{4 i theta}; the average is mapped back to
/// the angle arg/4 with weight |average|, so conflicting directions attenuate.
class Rosy_guidance_accumulator {
public:
  /// Makes room for `faces` faces.
  void begin(std::size_t faces) { m_sum.assign(faces, {0., 0.}); m_count.assign(faces, 0); }
  /// d_0i in the reference face frame.
  void add(std::size_t f, const Eigen::Vector2d& d) {
    const std::complex<double> z(d.x(), d.y());
    const std::complex<double> z2 = z * z;
    const double r = std::abs(z);
    // r e^{4 i theta} = z^4 / r^3
    if (r > 0.) m_sum[f] += z2 * z2 / (r * r * r);
    ++m_count[f];
  }
  /// Unit direction (in the reference face frame) and weight.
  std::pair<Eigen::Vector2d, double> result(std::size_t f) const {
    if (m_count[f] == 0) return {Eigen::Vector2d::UnitX(), 0.};
    const std::complex<double> avg = m_sum[f] / double(m_count[f]);
    const double theta = std::arg(avg) / 4.;
    return {Eigen::Vector2d(std::cos(theta), std::sin(theta)), std::abs(avg)};
  }

private:
  std::vector<std::complex<double>> m_sum;
  std::vector<unsigned> m_count;
};

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
