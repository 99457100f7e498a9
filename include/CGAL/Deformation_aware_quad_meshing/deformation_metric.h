// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_DEFORMATION_METRIC_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_DEFORMATION_METRIC_H

#include <CGAL/Deformation_aware_quad_meshing/curvature.h>
#include <CGAL/Deformation_aware_quad_meshing/extremal_combiners.h>
#include <CGAL/Deformation_aware_quad_meshing/metric_policies.h>
#include <CGAL/Deformation_aware_quad_meshing/orientation_guidance.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// \ingroup PkgDAQMRef
/// What `compute_deformation_metric()` did.
struct Deformation_metric_report {
  std::size_t faces = 0;     ///< faces of the reference
  std::size_t vertices = 0;  ///< its vertices
  std::size_t poses = 0;     ///< poses streamed, the reference included
  /// Face statuses per pose (degenerate or flipped faces are skipped for that pose).
  std::vector<Pose_face_counts> pose_faces;
  std::size_t skipped_contributions = 0;  ///< face-poses left out of the combination (degenerate or flipped)
  /// Faces without any valid contribution (degenerate in pose 0): their metric
  /// is the average of their neighbours' (breadth first), world tensors.
  std::size_t filled_faces = 0;
  std::size_t guided_poses = 0;    ///< poses the guidance was averaged over (`guidance_poses`)
  unsigned passes = 0;             ///< passes over the poses the combiner asked for
  double seconds_total = 0.;       ///< wall time of the whole stage
  double seconds_curvature = 0.;   ///< of it, the jet fitting of every pose
};

namespace internal {

template <typename M, typename = void>
struct is_scaled_identity_metric : std::false_type {};
template <typename M>
struct is_scaled_identity_metric<M, std::enable_if_t<M::is_scaled_identity>> : std::true_type {};

template <typename G, typename = void>
struct is_no_guidance : std::false_type {};
template <typename G>
struct is_no_guidance<G, std::enable_if_t<G::is_none>> : std::true_type {};

template <typename G, typename = void>
struct selects_guidance_at_run_time : std::false_type {};
template <typename G>
struct selects_guidance_at_run_time<G, std::void_t<decltype(std::declval<const G&>().selects_none())>> : std::true_type {};

/// No guidance, known at compile time or chosen at run time (`Any_guidance("none")`).
template <typename G>
bool guides_nothing(const G& g) {
  if constexpr (is_no_guidance<G>::value) return true;
  else if constexpr (selects_guidance_at_run_time<G>::value) return g.selects_none();
  else return false;
}

/// Faces that received no contribution take the average world tensor of their
/// already-known neighbours, ring by ring; returns how many were filled.
template <typename Domain>
std::size_t fill_missing_metrics(const Domain& d, std::vector<Eigen::Matrix3d>& world, std::vector<char>& known) {
  std::size_t filled = 0;
  for (bool progress = true; progress;) {
    progress = false;
    std::vector<std::size_t> now;
    std::vector<Eigen::Matrix3d> value;
    for (std::size_t f = 0; f < d.number_of_faces(); ++f) {
      if (known[f]) continue;
      Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
      int n = 0;
      for (int k = 0; k < 3; ++k) {
        const std::int32_t g = d.face_neighbours[f][k];
        if (g >= 0 && known[g]) { s += world[g]; ++n; }
      }
      if (n > 0) { now.push_back(f); value.push_back(s / n); }
    }
    for (std::size_t j = 0; j < now.size(); ++j) { world[now[j]] = value[j]; known[now[j]] = 1; ++filled; progress = true; }
  }
  for (std::size_t f = 0; f < d.number_of_faces(); ++f)
    if (!known[f]) { world[f] = d.frame(f).world(Tangent_tensor::identity()); ++filled; }  // no valid face in its component
  return filled;
}

/// The poses the guidance is averaged over: all of them when there are at
/// most `limit` (or `limit` is 0), else `limit` evenly spaced ones, the first
/// and the last included. A curvature fit costs about a thousand times the
/// combining of a pose, so this is what bounds long animations' metric stage;
/// the combiner still sees every pose, so no pose is undersampled.
inline std::vector<char> guidance_pose_sample(std::size_t poses, std::size_t limit) {
  if (limit == 0 || poses <= limit) return std::vector<char>(poses, 1);
  std::vector<char> guided(poses, 0);
  if (limit == 1) { guided[0] = 1; return guided; }
  for (std::size_t k = 0; k < limit; ++k)
    guided[(k * (poses - 1) + (limit - 1) / 2) / (limit - 1)] = 1;  // round(k (poses - 1) / (limit - 1))
  return guided;
}

/// Sees each pose's points (indexed as the domain's vertices) once, as the
/// metric stage loads it for the combiner.
using Pose_observer = std::function<void(std::size_t pose, const std::vector<Eigen::Vector3d>& points)>;

/// `compute_deformation_metric()` on a domain already built (the whole
/// pipeline shares its own: at 844k triangles a second one was 186 MB of the
/// metric stage's peak), showing `observe` the poses the combiner uses. The
/// results go to `face_metric` and `face_guidance`, indexed as the domain's
/// faces and allocated only once the poses are done: at 844k triangles, with
/// the poses' data still held, they and a copy of the world tensors made the
/// peak of the whole pipeline (629 MB of heap).
template <typename TriangleMesh, typename PoseRange, typename PoseMetric, typename ExtremalCombiner,
          typename OrientationGuidance, typename NamedParameters>
Deformation_metric_report compute_deformation_metric_on(const Triangle_domain<TriangleMesh>& domain,
                                                        const PoseRange& poses, const PoseMetric& metric,
                                                        ExtremalCombiner& combiner, const OrientationGuidance& guidance,
                                                        std::vector<Eigen::Matrix3d>& face_metric,
                                                        std::vector<Guidance_direction>& face_guidance,
                                                        const NamedParameters& np,
                                                        const Pose_observer& observe = Pose_observer()) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const int threads = internal::choose(np, internal_np::number_of_threads_t{}, 0);
  const int rings = internal::choose(np, internal_np::jet_fitting_rings_t{}, 2);
  const Progress_callback progress = internal::choose(np, internal_np::progress_callback_t{}, Progress_callback());
  const double cache_bytes = internal::choose(np, internal_np::pullback_cache_bytes_t{}, double(256u << 20));
  const double salient = internal::choose(np, internal_np::guidance_salient_threshold_t{}, 0.5);
  const std::size_t guidance_limit = internal::choose(np, internal_np::guidance_poses_t{}, std::size_t(64));

  using Domain = Triangle_domain<TriangleMesh>;
  const std::size_t nf = domain.number_of_faces(), np_ = poses.number_of_poses();
  constexpr bool fast_metric = internal::is_scaled_identity_metric<PoseMetric>::value;
  constexpr bool no_guidance = internal::is_no_guidance<OrientationGuidance>::value;
  // A member, not necessarily constexpr: runtime-selected policies decide per object.
  const bool need_curvature = metric.requires_curvature || guidance.requires_curvature;

  Deformation_metric_report report;
  report.faces = nf;
  report.vertices = domain.number_of_vertices();
  report.poses = np_;
  report.pose_faces.resize(np_);
  // A guidance of none chosen at run time adds nothing either: the result is
  // the same (weight 0 along the frame's first axis), and the report says so.
  std::vector<char> guided = internal::guidance_pose_sample(np_, guidance_limit);
  if (internal::guides_nothing(guidance)) guided.assign(np_, 0);
  report.guided_poses = std::size_t(std::count(guided.begin(), guided.end(), 1));

  Rosy_guidance_accumulator rosy;
  rosy.begin(nf);
  combiner.begin(nf);

  // The poses' data lives in this lambda only, so that it is freed before the
  // results are written.
  internal::with_threads(threads, [&] {
  internal::Pose_geometry<Domain> pose(domain);
  std::unique_ptr<internal::Jet_fitter> fitter;
  if (need_curvature) fitter = std::make_unique<internal::Jet_fitter>(domain, rings);
  std::vector<Principal_curvatures> curvatures;
  // Later passes replay the pulled-back metrics of pass 0 when they fit in the
  // cache budget; otherwise every pass streams the poses again (memory O(faces)).
  const bool use_cache = double(nf) * double(np_) * sizeof(Tangent_tensor) <= cache_bytes;
  std::vector<Tangent_tensor> cache;
  bool cache_filled = false;
  auto skipped = [](const Tangent_tensor& g) { return std::isnan(g.xx); };
  for (unsigned pass = 0;; ++pass) {
    combiner.begin_pass(pass);
    for (std::size_t i = 0; i < np_; ++i) {
      const bool guide = pass == 0 && guided[i];  // `guided` is all 0 without a guidance
      const bool combine = combiner.uses_pose(i, pass);
      if (!combine && !guide) continue;
      if (cache_filled) {
        const Tangent_tensor* row = cache.data() + i * nf;
        internal::parallel_chunks(nf, threads, [&](std::size_t b, std::size_t e) {
          for (std::size_t f = b; f < e; ++f)
            if (!skipped(row[f])) combiner.add(f, i, row[f]);
        });
        continue;
      }
      poses.visit_pose(i, [&](const auto& pose_vpm) { pose.load(pose_vpm, threads); });
      if (observe && combine && pass == 0) observe(i, pose.points());
      const bool fit = metric.requires_curvature || (guide && guidance.requires_curvature);
      if (fit) {
        const auto t0 = Clock::now();
        fitter->fit(pose.points(), pose.vertex_normals(), curvatures, threads);
        report.seconds_curvature += std::chrono::duration<double>(Clock::now() - t0).count();
      }
      Tangent_tensor* row = nullptr;
      if (use_cache && pass == 0) {
        if (cache.empty()) cache.resize(nf * np_);
        row = cache.data() + i * nf;
      }
      std::atomic<std::size_t> counts[4] = {{0}, {0}, {0}, {0}};
      internal::parallel_chunks(nf, threads, [&](std::size_t b, std::size_t e) {
        std::size_t local[4] = {0, 0, 0, 0};
        Face_pose_data data;
        data.pose = i;
        data.mesh_scale = domain.mesh_scale;
        for (std::size_t f = b; f < e; ++f) {
          const Face_pose_status s = pose.status(f);
          ++local[int(s)];
          if (s != Face_pose_status::valid) {
            if (row) row[f] = Tangent_tensor(std::nan(""), 0., 0.);
            continue;
          }
          Tangent_tensor g;
          if constexpr (fast_metric && no_guidance) {
            g = pose.euclidean_pullback(f) * metric.scale();
          } else {
            data.face = f;
            pose.jacobian(f, data.frame, data.jacobian);
            if (fit) data.shape_operator = internal::face_shape_operator(curvatures, domain.triangles[f], data.frame);
            g = pullback(metric(data), data.jacobian);
            if constexpr (!no_guidance)
              if (guide) {
                const Eigen::Vector2d d = guidance(data), back = data.jacobian.inverse() * d;
                rosy.add(f, d.norm() > salient && back.norm() > 0. ? Eigen::Vector2d(back.normalized()) : Eigen::Vector2d::Zero());
              }
          }
          if (combine) combiner.add(f, i, g);
          if (row) row[f] = g;
        }
        for (int k = 0; k < 4; ++k) counts[k] += local[k];
      });
      if (pass == 0) {
        Pose_face_counts& c = report.pose_faces[i];
        c.valid = counts[0];
        c.degenerate_reference = counts[1];
        c.degenerate = counts[2];
        c.flipped = counts[3];
        report.skipped_contributions += c.degenerate + c.flipped;
      }
      if (progress) progress("metric pass " + std::to_string(pass + 1), double(i + 1) / double(np_));
    }
    // The cache is complete only if pass 0 visited every pose.
    if (use_cache && pass == 0) {
      cache_filled = true;
      for (std::size_t i = 0; i < np_; ++i) cache_filled = cache_filled && combiner.uses_pose(i, 0);
    }
    if (!combiner.end_pass()) { report.passes = pass + 1; break; }
  }
  });

  face_metric.assign(nf, Eigen::Matrix3d::Zero());
  std::vector<char> known(nf, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    const Tangent_tensor g = combiner.result(f);
    known[f] = !domain.degenerate[f] && g.determinant() > 0. && g.is_finite();
    if (known[f]) face_metric[f] = domain.frame(f).world(g);
  }
  report.filled_faces = internal::fill_missing_metrics(domain, face_metric, known);
  face_guidance.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const auto r = rosy.result(f);
    face_guidance[f].direction = domain.frame(f).world(r.first);
    face_guidance[f].weight = domain.degenerate[f] ? 0. : r.second;
  }
  report.seconds_total = std::chrono::duration<double>(Clock::now() - start).count();
  return report;
}

} // namespace internal

/// \ingroup PkgDAQMRef
/// The deformation-aware metric and orientation guidance on the reference
/// pose (sections 4 and 5): for every pose streamed from `poses` (a
/// `PoseRange`), per-face Jacobians J_0i, the pose metric g_i of `metric` (a
/// `PoseMetric`) pulled back as g_0i = J_0i^T g_i J_0i and fed to `combiner`
/// (an `ExtremalCombiner`, which may ask for several passes), and the guidance
/// d_i of `guidance` pulled back with J_0i^-1 and 4-RoSy averaged.
///
/// Outputs: `face_metric_map` (face -> `Eigen::Matrix3d`, the combined metric as
/// a symmetric world tensor acting on tangent vectors of pose 0, zero along the
/// normal) and `face_guidance_map` (face -> `Guidance_direction`).
///
/// A face that is degenerate or flipped in a pose contributes nothing for that
/// pose (counted in the report); a face degenerate in pose 0 takes its
/// neighbours' metric.
///
/// \tparam TriangleMesh a model of `FaceListGraph` whose faces are triangles
/// \tparam PoseRange a model of `PoseRange` on `TriangleMesh`
/// \tparam PoseMetric a model of `PoseMetric`
/// \tparam ExtremalCombiner a model of `ExtremalCombiner`
/// \tparam OrientationGuidance a model of `OrientationGuidance`
/// \tparam FaceMetricMap a writable property map, face -> `Eigen::Matrix3d`
/// \tparam FaceGuidanceMap a writable property map, face -> `Guidance_direction`
/// \tparam NamedParameters a sequence of named parameters
///
/// \param mesh the reference mesh (pose 0)
/// \param poses the poses, pose 0 first
/// \param metric the metric of each pose
/// \param combiner combines the pulled-back metrics over the poses
/// \param guidance the orientation guidance of each pose
/// \param face_metric_map receives the combined metric of every face
/// \param face_guidance_map receives the guidance direction and weight of every face
/// \param np optional named parameters among those below
///
/// \return counts of the faces per pose and status, the passes and the timings
///
/// \pre `poses.number_of_poses() >= 1`, and every pose has the reference mesh's vertices
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{vertex_point_map} pose 0's points; default the mesh's points \cgalParamNEnd
///   \cgalParamNBegin{number_of_threads} worker threads, 0 = all cores (the result does not depend on it) \cgalParamNEnd
///   \cgalParamNBegin{jet_fitting_rings} rings of the curvature fit, default 2 \cgalParamNEnd
///   \cgalParamNBegin{progress_callback} called with a stage name and its fraction done \cgalParamNEnd
///   \cgalParamNBegin{pullback_cache_bytes} 256 MiB: multi-pass combiners replay the pulled-back
///     metrics of the first pass when faces x poses x 24 bytes fit, else the poses are streamed again \cgalParamNEnd
///   \cgalParamNBegin{guidance_salient_threshold} 0.5: a pose's guidance direction counts only
///     where its saliency (the length `guidance` returns, in [0, 1)) exceeds it, and then with
///     weight 1; the face weight is the length of the 4-RoSy mean over all poses, in [0, 1]
///     (poses that disagree or are not salient lower it) \cgalParamNEnd
///   \cgalParamNBegin{guidance_poses} 64: the guidance is averaged over at most this many poses,
///     evenly spaced, the first and the last included (0 = every pose). The metric combines every
///     pose regardless; only a curvature guidance fits curvatures for its poses alone, and the
///     fit is what makes the metric stage of a long animation slow \cgalParamNEnd
/// \cgalNamedParamsEnd
template <typename TriangleMesh, typename PoseRange, typename PoseMetric, typename ExtremalCombiner,
          typename OrientationGuidance, typename FaceMetricMap, typename FaceGuidanceMap,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
Deformation_metric_report compute_deformation_metric(const TriangleMesh& mesh, const PoseRange& poses,
                                                     const PoseMetric& metric, ExtremalCombiner& combiner,
                                                     const OrientationGuidance& guidance, FaceMetricMap face_metric_map,
                                                     FaceGuidanceMap face_guidance_map,
                                                     const NamedParameters& np = CGAL::parameters::default_values()) {
  const internal::Triangle_domain<TriangleMesh> domain(mesh, internal::reference_point_map(mesh, np));
  std::vector<Eigen::Matrix3d> face_metric;
  std::vector<Guidance_direction> face_guidance;
  const Deformation_metric_report report =
      internal::compute_deformation_metric_on(domain, poses, metric, combiner, guidance, face_metric, face_guidance, np);
  for (std::size_t f = 0; f < domain.number_of_faces(); ++f) {
    put(face_metric_map, domain.faces[f], face_metric[f]);
    put(face_guidance_map, domain.faces[f], face_guidance[f]);
  }
  return report;
}

/// \ingroup PkgDAQMRef
/// Complexity of a metric: integral of sqrt(det g) dA over the reference
/// pose, the g-area, i.e. the number of unit squares of g. The paper writes
/// det g; sqrt(det g) is the area element of g, so it is what equal element
/// counts require (scaling g by s scales it by s, det g by s^2).
///
/// \tparam TriangleMesh a model of `FaceListGraph` whose faces are triangles
/// \tparam FaceMetricMap a readable property map, face -> `Eigen::Matrix3d` (a world tangent tensor)
/// \tparam NamedParameters a sequence of named parameters
/// \param mesh the reference mesh
/// \param face_metric_map the metric of every face
/// \param np optional: `vertex_point_map`, pose 0's points (default the mesh's)
/// \return the g-area
template <typename TriangleMesh, typename FaceMetricMap,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
double metric_complexity(const TriangleMesh& mesh, FaceMetricMap face_metric_map,
                         const NamedParameters& np = CGAL::parameters::default_values()) {
  auto vpm = internal::reference_point_map(mesh, np);
  return internal::g_area(internal::Triangle_domain<TriangleMesh>(mesh, vpm), face_metric_map);
}

/// \ingroup PkgDAQMRef
/// Scales the metric in place so that its complexity equals `target`
/// (normalisation to equal complexity, section 7).
///
/// \tparam TriangleMesh, FaceMetricMap, NamedParameters as for `metric_complexity()`, but `FaceMetricMap` is read-write
/// \param mesh, face_metric_map, np as for `metric_complexity()`
/// \param target the g-area wanted
/// \return the factor applied
/// \pre the metric's complexity is positive (else `std::invalid_argument`)
template <typename TriangleMesh, typename FaceMetricMap,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
double normalize_metric_complexity(const TriangleMesh& mesh, FaceMetricMap face_metric_map, double target,
                                   const NamedParameters& np = CGAL::parameters::default_values()) {
  const double current = metric_complexity(mesh, face_metric_map, np);
  if (!(current > 0.)) throw std::invalid_argument("normalize_metric_complexity: the metric has zero complexity");
  const double s = target / current;
  for (auto f : faces(mesh)) put(face_metric_map, f, Eigen::Matrix3d(get(face_metric_map, f) * s));
  return s;
}

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
