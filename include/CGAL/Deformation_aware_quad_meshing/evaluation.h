// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_EVALUATION_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_EVALUATION_H

#include <CGAL/Deformation_aware_quad_meshing/internal/parallel.h>
#include <CGAL/Deformation_aware_quad_meshing/mesh_quality.h>
#include <CGAL/Deformation_aware_quad_meshing/parameters.h>
#include <CGAL/Deformation_aware_quad_meshing/pose_set.h>
#include <CGAL/Deformation_aware_quad_meshing/pose_transfer.h>
#include <CGAL/Deformation_aware_quad_meshing/surface_distance.h>

#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <boost/property_map/property_map.hpp>

#include <sstream>
#include <utility>
#include <thread>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// \ingroup PkgDAQMRef
/// How well the quad mesh, deformed into one pose, approximates that pose and
/// how its quads are shaped there.
struct Pose_evaluation {
  std::size_t index = 0;      ///< the pose
  Surface_distance distance;  ///< A = deformed quad mesh (split along shorter diagonals), B = input pose
  double hausdorff_relative = 0.;      ///< `distance.hausdorff` / bounding-box diagonal of pose 0
  double mean_distance_relative = 0.;  ///< `distance.mean` / the same diagonal
  Quad_shape_statistics shape;  ///< the quads' corners and scaled Jacobians in the pose
  /// Distance of every input vertex (reference vertex index) to the deformed
  /// quad mesh; filled with `store_vertex_distances(true)`.
  std::vector<double> input_vertex_distance;
};

/// \ingroup PkgDAQMRef
/// The measures of one pose under the names reports use (JSON keys, CSV columns).
/// \param p the evaluation of one pose
/// \return (name, value) pairs, in a fixed order
inline std::vector<std::pair<const char*, double>> named_measures(const Pose_evaluation& p) {
  return {{"hausdorff", p.distance.hausdorff},
          {"hausdorff_relative", p.hausdorff_relative},
          {"hausdorff_quad_to_pose", p.distance.a_to_b},
          {"hausdorff_pose_to_quad", p.distance.b_to_a},
          {"mean_distance", p.distance.mean},
          {"mean_distance_relative", p.mean_distance_relative},
          {"corner_angle_deviation_mean_deg", p.shape.corner_angle_deviation_mean_deg},
          {"corner_angle_deviation_p95_deg", p.shape.corner_angle_deviation_p95_deg},
          {"min_angle_deg", p.shape.min_angle_deg},
          {"max_angle_deg", p.shape.max_angle_deg},
          {"scaled_jacobian_min", p.shape.scaled_jacobian_min},
          {"scaled_jacobian_p5", p.shape.scaled_jacobian_p5},
          {"folded_quads", double(p.shape.folded_quads)},
          {"quads_below_0_2", double(p.shape.poor_quads)}};
}

/// \ingroup PkgDAQMRef
/// What `evaluate_quad_mesh()` measures: the quad mesh's elements, and each pose.
struct Quad_mesh_evaluation {
  Mesh_element_counts counts;  ///< of the quad mesh (the same in every pose)
  double bounding_box_diagonal = 0.;  ///< of pose 0
  /// Largest distance of a quad vertex from pose 0 before it was located
  /// there (0 up to rounding for meshes made on pose 0).
  double embedding_distance = 0.;
  std::vector<Pose_evaluation> poses;  ///< one per pose, in order
  /// The worst value of each measure over the poses (largest distances and
  /// angle deviations, smallest angles and scaled Jacobians, largest angle,
  /// most folded and poor quads); its `shape.worst_quads` are those of
  /// `worst_shape_pose`.
  Pose_evaluation worst;
  std::size_t worst_hausdorff_pose = 0;  ///< the pose of the largest relative Hausdorff distance
  std::size_t worst_shape_pose = 0;      ///< the pose with the most folded quads, then the most below 0.2
};

namespace internal {

template <typename Mesh, typename VertexPointMap>
double bounding_box_diagonal(const Mesh& mesh, VertexPointMap vpm) {
  const CGAL::Bbox_3 b = CGAL::Polygon_mesh_processing::bbox(mesh, CGAL::parameters::vertex_point_map(vpm));
  return std::sqrt(CGAL::square(b.xmax() - b.xmin()) + CGAL::square(b.ymax() - b.ymin()) + CGAL::square(b.zmax() - b.zmin()));
}

inline void keep_worst(Pose_evaluation& w, const Pose_evaluation& p, bool first) {
  auto up = [first](double& a, double b) { a = first ? b : std::max(a, b); };
  auto down = [first](double& a, double b) { a = first ? b : std::min(a, b); };
  up(w.distance.hausdorff, p.distance.hausdorff);
  up(w.distance.a_to_b, p.distance.a_to_b);
  up(w.distance.b_to_a, p.distance.b_to_a);
  up(w.distance.mean, p.distance.mean);
  w.distance.error_bound = p.distance.error_bound;
  up(w.hausdorff_relative, p.hausdorff_relative);
  up(w.mean_distance_relative, p.mean_distance_relative);
  w.shape.quads = p.shape.quads;
  up(w.shape.corner_angle_deviation_mean_deg, p.shape.corner_angle_deviation_mean_deg);
  up(w.shape.corner_angle_deviation_p95_deg, p.shape.corner_angle_deviation_p95_deg);
  down(w.shape.min_angle_deg, p.shape.min_angle_deg);
  up(w.shape.max_angle_deg, p.shape.max_angle_deg);
  down(w.shape.scaled_jacobian_min, p.shape.scaled_jacobian_min);
  down(w.shape.scaled_jacobian_p5, p.shape.scaled_jacobian_p5);
  w.shape.folded_quads = first ? p.shape.folded_quads : std::max(w.shape.folded_quads, p.shape.folded_quads);
  w.shape.poor_quads = first ? p.shape.poor_quads : std::max(w.shape.poor_quads, p.shape.poor_quads);
}

} // namespace internal

/// \ingroup PkgDAQMRef
/// Evaluates `quad_mesh`, embedded on `reference_mesh` by `embedding`, in every
/// pose of `poses` (a PoseRange on `reference_mesh`): per pose, distances to
/// the input pose and quad shape (see `Pose_evaluation`), and the element
/// counts once.
///
/// \tparam TriangleMesh a model of `FaceListGraph` whose faces are triangles
/// \tparam PoseRange a model of `PoseRange` on `TriangleMesh`
/// \tparam PolygonMesh a model of `FaceListGraph`
/// \tparam NamedParameters a sequence of named parameters
///
/// \param reference_mesh the reference mesh (pose 0)
/// \param poses the poses, pose 0 first
/// \param quad_mesh the quad mesh (any polygons)
/// \param embedding where every vertex of `quad_mesh` lies on `reference_mesh` (from `quadrangulate_poses()` or
///   `embed_on_reference()`)
/// \param np optional named parameters among those below
///
/// \return the element counts, every pose's distances and shape, and the worst of each
///
/// \pre `quad_mesh` has faces and `reference_mesh` is a triangle mesh (else `Input_error`)
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{hausdorff_error_bound} of the Hausdorff distances, relative to the bounding-box diagonal of
///     pose 0, default 1e-4 \cgalParamNEnd
///   \cgalParamNBegin{number_of_points_on_faces} points per mesh for the mean distance, default about 20000 \cgalParamNEnd
///   \cgalParamNBegin{store_vertex_distances} keep the distance of every input vertex per pose, default `false` \cgalParamNEnd
///   \cgalParamNBegin{number_of_threads} worker threads, 0 = all cores; poses are evaluated in parallel, each
///     sequentially, so the result does not depend on it \cgalParamNEnd
///   \cgalParamNBegin{progress_callback} called with a stage name and its fraction done \cgalParamNEnd
///   \cgalParamNBegin{vertex_point_map} pose 0's points; default the reference mesh's points \cgalParamNEnd
/// \cgalNamedParamsEnd
template <typename TriangleMesh, typename PoseRange, typename PolygonMesh,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
Quad_mesh_evaluation evaluate_quad_mesh(const TriangleMesh& reference_mesh, const PoseRange& poses,
                                        const PolygonMesh& quad_mesh, const Quad_embedding<TriangleMesh>& embedding,
                                        const NamedParameters& np = CGAL::parameters::default_values()) {
  using Point = internal::Distance_kernel::Point_3;
  const auto vpm = internal::reference_point_map(reference_mesh, np);
  const int threads = internal::choose(np, internal_np::number_of_threads_t{}, 0);
  const bool store = internal::choose(np, internal_np::store_vertex_distances_t{}, false);
  const Progress_callback progress = internal::choose(np, internal_np::progress_callback_t{}, Progress_callback());
  if (CGAL::is_empty(quad_mesh) || num_faces(quad_mesh) == 0)
    throw Input_error("evaluate_quad_mesh: the quad mesh has no faces");
  if (!CGAL::is_triangle_mesh(reference_mesh))
    throw Input_error("evaluate_quad_mesh: the reference pose must be a triangle mesh");
  if (embedding.locations.size() != num_vertices(quad_mesh))
    throw std::invalid_argument("evaluate_quad_mesh: the embedding has " + std::to_string(embedding.locations.size()) +
                                " locations for " + std::to_string(num_vertices(quad_mesh)) + " quad vertices");

  Quad_mesh_evaluation result;
  result.counts = count_mesh_elements(quad_mesh);
  result.embedding_distance = embedding.max_distance;
  result.bounding_box_diagonal = internal::bounding_box_diagonal(reference_mesh, vpm);
  const double diagonal = result.bounding_box_diagonal > 0. ? result.bounding_box_diagonal : 1.;
  Surface_distance_options distance_options;
  distance_options.error_bound = internal::choose(np, internal_np::hausdorff_error_bound_t{}, 1e-4) * diagonal;
  distance_options.samples = internal::choose(np, CGAL::internal_np::number_of_points_on_faces, std::size_t(20000));
  if (!(distance_options.error_bound > 0.)) throw std::invalid_argument("evaluate_quad_mesh: hausdorff_error_bound must be positive");

  auto rvim = CGAL::get_initialized_vertex_index_map(reference_mesh);
  auto qvim = CGAL::get_initialized_vertex_index_map(quad_mesh);
  const std::size_t n = poses.number_of_poses();
  result.poses.resize(n);

  auto evaluate_one = [&](std::size_t i, const std::vector<Point>& pose_points) {
    Pose_evaluation& e = result.poses[i];
    e.index = i;
    const auto pose_map = boost::make_iterator_property_map(pose_points.begin(), rvim);
    std::vector<Point> quad_points(num_vertices(quad_mesh));
    const auto quad_map = boost::make_iterator_property_map(quad_points.begin(), qvim);
    deform_to_pose(embedding, reference_mesh, pose_map, quad_mesh, quad_map);
    const internal::Distance_mesh triangles = triangulate_along_shorter_diagonals(quad_mesh, quad_points);
    e.distance = surface_distance(triangles, triangles.points(), reference_mesh, pose_map, distance_options,
                                  store ? &e.input_vertex_distance : nullptr);
    e.hausdorff_relative = e.distance.hausdorff / diagonal;
    e.mean_distance_relative = e.distance.mean / diagonal;
    e.shape = quad_shape_statistics(quad_mesh, quad_map);
  };

  // Poses are read one at a time (a PoseRange may stream them from disk) and
  // evaluated in parallel batches.
  const std::size_t cores = threads > 0 ? std::size_t(threads) : std::max(1u, std::thread::hardware_concurrency());
  const std::size_t batch = threads == 1 ? 1 : 2 * cores;
  std::vector<std::vector<Point>> buffers(std::min(batch, n));
  internal::with_threads(threads, [&] {
    for (std::size_t first = 0; first < n; first += batch) {
      const std::size_t count = std::min(batch, n - first);
      for (std::size_t k = 0; k < count; ++k)
        poses.visit_pose(first + k, [&](const auto& pose_vpm) {
          std::vector<Point>& b = buffers[k];
          b.resize(num_vertices(reference_mesh));
          for (auto v : vertices(reference_mesh)) {
            const auto& p = get(pose_vpm, v);
            b[get(rvim, v)] = Point(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
          }
        });
      internal::parallel_for_each_index(count, threads, [&](std::size_t k) { evaluate_one(first + k, buffers[k]); }, 1);
      if (progress) progress("evaluation", double(first + count) / double(n));
    }
  });
  for (std::size_t i = 0; i < n; ++i) {
    internal::keep_worst(result.worst, result.poses[i], i == 0);
    if (result.poses[i].distance.hausdorff > result.poses[result.worst_hausdorff_pose].distance.hausdorff)
      result.worst_hausdorff_pose = i;
    const Quad_shape_statistics &s = result.poses[i].shape, &w = result.poses[result.worst_shape_pose].shape;
    if (s.folded_quads > w.folded_quads || (s.folded_quads == w.folded_quads && s.poor_quads > w.poor_quads))
      result.worst_shape_pose = i;
  }
  if (n > 0) result.worst.shape.worst_quads = result.poses[result.worst_shape_pose].shape.worst_quads;
  return result;
}

/// \ingroup PkgDAQMRef
/// `evaluate_quad_mesh()` for a polygon mesh made elsewhere (another remesher,
/// a modelling tool): each of its vertices is first located on pose 0 by
/// closest point, and the mesh is evaluated as so snapped. Throws
/// `Input_error` naming the farthest vertex when a vertex lies farther than
/// `maximum_embedding_distance` (0.01, relative to the bounding-box diagonal
/// of pose 0) from pose 0: such a mesh was not made on this pose, and its
/// deformation would be meaningless. The distance found is reported in
/// `Quad_mesh_evaluation::embedding_distance`.
///
/// \tparam TriangleMesh, PoseRange, PolygonMesh, NamedParameters as for the overload with an embedding
/// \param reference_mesh, poses, quad_mesh as for the overload with an embedding
/// \param np its named parameters, and `maximum_embedding_distance` (relative, default 0.01)
/// \return as for the overload with an embedding, with `embedding_distance` set
/// \pre every vertex of `quad_mesh` lies within `maximum_embedding_distance` of pose 0 (else `Input_error`)
template <typename TriangleMesh, typename PoseRange, typename PolygonMesh,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
Quad_mesh_evaluation evaluate_quad_mesh(const TriangleMesh& reference_mesh, const PoseRange& poses,
                                        const PolygonMesh& quad_mesh,
                                        const NamedParameters& np = CGAL::parameters::default_values()) {
  const auto vpm = internal::reference_point_map(reference_mesh, np);
  if (num_vertices(quad_mesh) == 0) throw Input_error("evaluate_quad_mesh: the quad mesh has no vertices");
  const Quad_embedding<TriangleMesh> embedding = embed_on_reference(quad_mesh, reference_mesh, np);
  const double diagonal = internal::bounding_box_diagonal(reference_mesh, vpm);
  const double accepted = internal::choose(np, internal_np::maximum_embedding_distance_t{}, 0.01);
  if (!(embedding.max_distance <= accepted * diagonal)) {
    std::ostringstream s;
    s << "the quad mesh does not lie on reference pose 0: its vertex " << embedding.farthest_vertex << " is "
      << embedding.max_distance << " away (" << 100. * embedding.max_distance / diagonal
      << " % of the bounding-box diagonal; accepted: " << 100. * accepted << " %)";
    throw Input_error(s.str());
  }
  return evaluate_quad_mesh(reference_mesh, poses, quad_mesh, embedding, np);
}

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
