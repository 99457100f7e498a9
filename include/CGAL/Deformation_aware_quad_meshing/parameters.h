// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_PARAMETERS_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_PARAMETERS_H

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/number_type_config.h>  // CGAL_PI

#include <cmath>
#include <functional>
#include <string>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// Progress report: stage name, fraction done in [0,1].
using Progress_callback = std::function<void(const std::string&, double)>;

// Every tag of the package, once: the tags, and the chaining members below.
#define DAQM_PARAMETER_LIST(X)                                                                            \
  X(number_of_threads) X(jet_fitting_rings) X(progress_callback) X(guidance_salient_threshold)           \
  X(pullback_cache_bytes) X(guidance_weight) X(boundary_alignment) X(pose_metric) X(extremal_combiner)    \
  X(orientation_guidance) X(number_of_output_faces) X(quad_dominant) X(face_count_tolerance)              \
  X(hausdorff_error_bound) X(maximum_embedding_distance) X(store_vertex_distances) X(crease_angle)       \
  X(store_fields) X(quad_cleanup) X(relaxation_iterations) X(guidance_poses) X(quads_around_thin_parts) \
  X(maximum_stretch) X(steered_face_count)

namespace internal_np {
#define DAQM_PARAMETER_TAG(name) struct name##_t {};
DAQM_PARAMETER_LIST(DAQM_PARAMETER_TAG)
#undef DAQM_PARAMETER_TAG
} // namespace internal_np

/// The package's named parameters chain as CGAL's do:
/// `DAQM::parameters::number_of_output_faces(5000).extremal_combiner(g).number_of_threads(2)`.
/// CGAL 5.5 gives chaining members only to its own tags, so the pack here is
/// a `CGAL::Named_function_parameters` (CGAL's functions read it as theirs)
/// with a member for every tag, the package's and CGAL's
/// (`...vertex_point_map(vpm).random_seed(3)`), each returning the same kind
/// of pack. Every free function also starts a chain, and still takes an
/// optional base pack: `number_of_threads(2, CGAL::parameters::verbose(true))`.
namespace parameters {

/// A pack of named parameters: CGAL's, with a chaining member for every
/// parameter of the package (the functions below, by the same names) and of CGAL.
template <typename T, typename Tag, typename Base = CGAL::internal_np::No_property>
struct Named_function_parameters : CGAL::Named_function_parameters<T, Tag, Base> {
  using CGAL::Named_function_parameters<T, Tag, Base>::Named_function_parameters;
#ifndef DOXYGEN_RUNNING  // one chaining member per parameter below and per CGAL parameter, generated
  using self = Named_function_parameters<T, Tag, Base>;

#define DAQM_CHAIN_MEMBER(TAG, NAME)                                                  \
  template <typename K>                                                               \
  Named_function_parameters<K, TAG, self> NAME(const K& k) const {                    \
    return Named_function_parameters<K, TAG, self>(k, *this);                         \
  }
#define DAQM_OWN_MEMBER(name) DAQM_CHAIN_MEMBER(internal_np::name##_t, name)
  DAQM_PARAMETER_LIST(DAQM_OWN_MEMBER)
#undef DAQM_OWN_MEMBER
#define CGAL_add_named_parameter(X, Y, Z) DAQM_CHAIN_MEMBER(CGAL::internal_np::X, Z)
#include <CGAL/STL_Extension/internal/parameters_interface.h>
#undef CGAL_add_named_parameter
#undef DAQM_CHAIN_MEMBER
#endif
};

// CGAL's parameters as chain starts too: `vertex_point_map(vpm).number_of_threads(2)`.
#define CGAL_add_named_parameter(X, Y, Z)                                            \
  template <typename K>                                                               \
  Named_function_parameters<K, CGAL::internal_np::X> Z(const K& k) {                  \
    return Named_function_parameters<K, CGAL::internal_np::X>(k);                     \
  }
#ifndef DOXYGEN_RUNNING  // CGAL's tag list: generated members, documented by CGAL
#include <CGAL/STL_Extension/internal/parameters_interface.h>
#endif
#undef CGAL_add_named_parameter

#ifdef DOXYGEN_RUNNING  // the overload taking a base pack is left out of the manual
#define DAQM_PARAMETER_FUNCTION(name) \
  template <typename T>               \
  Named_function_parameters<T, internal_np::name##_t> name(const T& value);
#else
#define DAQM_PARAMETER_FUNCTION(name)                                                                  \
  template <typename T>                                                                                \
  Named_function_parameters<T, internal_np::name##_t> name(const T& value) {                           \
    return Named_function_parameters<T, internal_np::name##_t>(value);                                 \
  }                                                                                                    \
  template <typename T, typename Base>                                                                 \
  Named_function_parameters<T, internal_np::name##_t, Base> name(const T& value, const Base& base) {  \
    return Named_function_parameters<T, internal_np::name##_t, Base>(value, base);                     \
  }
#endif
/// Number of worker threads (TBB); 0 = all cores. Results do not depend on it.
DAQM_PARAMETER_FUNCTION(number_of_threads)
/// Rings of neighbours used by jet fitting (default 2).
DAQM_PARAMETER_FUNCTION(jet_fitting_rings)
/// A `Progress_callback`.
DAQM_PARAMETER_FUNCTION(progress_callback)
/// Saliency (in [0, 1)) above which a pose's guidance direction counts (default 0.5).
DAQM_PARAMETER_FUNCTION(guidance_salient_threshold)
/// Most poses the guidance is averaged over, evenly spaced (default 64; 0 = every pose).
DAQM_PARAMETER_FUNCTION(guidance_poses)
/// Memory budget (bytes, double) for replaying pulled-back metrics across passes (default 256 MiB; 0 = always re-stream).
DAQM_PARAMETER_FUNCTION(pullback_cache_bytes)
/// Weight of the guidance alignment term of the cross field relative to smoothness (default 1).
DAQM_PARAMETER_FUNCTION(guidance_weight)
/// Align the cross field to boundary edges (default true).
DAQM_PARAMETER_FUNCTION(boundary_alignment)
/// The `PoseMetric` of `quadrangulate_poses()` (default `Euclidean_metric`).
DAQM_PARAMETER_FUNCTION(pose_metric)
/// The `ExtremalCombiner` of `quadrangulate_poses()` (default `Approximate_maximum_combiner`).
DAQM_PARAMETER_FUNCTION(extremal_combiner)
/// The `OrientationGuidance` of `quadrangulate_poses()` (default `Curvature_guidance`).
DAQM_PARAMETER_FUNCTION(orientation_guidance)
/// Faces of the final quad mesh wanted by `quadrangulate_poses()` (default 1000).
DAQM_PARAMETER_FUNCTION(number_of_output_faces)
/// Output the quad-dominant mesh instead of its pure-quad subdivision (default false).
DAQM_PARAMETER_FUNCTION(quad_dominant)
/// Relative face-count error at which `quadrangulate_poses()` stops rescaling (default 0.02).
DAQM_PARAMETER_FUNCTION(face_count_tolerance)
/// Steer the integer step's flow toward the face count, so that the first sizing attempt fits (default false).
DAQM_PARAMETER_FUNCTION(steered_face_count)
/// Error bound of the Hausdorff distances of `evaluate_quad_mesh()`, relative to the bounding-box diagonal of pose 0 (default 1e-4).
DAQM_PARAMETER_FUNCTION(hausdorff_error_bound)
/// Largest distance of a quad vertex from pose 0 accepted by `evaluate_quad_mesh()` when it locates the mesh, relative to the bounding-box diagonal (default 0.01).
DAQM_PARAMETER_FUNCTION(maximum_embedding_distance)
/// Keep, per pose, the distance of every input vertex to the deformed quad mesh (default false).
DAQM_PARAMETER_FUNCTION(store_vertex_distances)
/// Dihedral angle in degrees (between face normals) above which an edge of the reference is a
/// crease: the fields align to it and the quad mesh keeps it, like a boundary (default 0: none).
DAQM_PARAMETER_FUNCTION(crease_angle)
/// `quadrangulate_poses()` keeps the refined reference and its fields in the result (default false).
DAQM_PARAMETER_FUNCTION(store_fields)
/// Local clean-up of the pure quad mesh by valence-lowering operations (doublet removal, diagonal collapse,
/// edge rotation, vertex split; default true).
DAQM_PARAMETER_FUNCTION(quad_cleanup)
/// Tangential relaxation steps of the quad vertices on the surface after the clean-up (default 10; 0: none).
DAQM_PARAMETER_FUNCTION(relaxation_iterations)
/// Quads wanted around a thin part (a tube: a finger, a horn, a tail; its local radius is half its thickness,
/// but at least half its curvature radius) whose circumference is small against the lattice cell: the metric
/// is raised there, inside the face budget (default 0: off; doc/extraction.md, "Thin parts", measures 6).
DAQM_PARAMETER_FUNCTION(quads_around_thin_parts)
/// `quadrangulate_poses()`: the combined metric's stretch relative to pose 0's metric is capped at this
/// factor (`Stretch_capped_combiner`; default 4, 0: off).
DAQM_PARAMETER_FUNCTION(maximum_stretch)
#undef DAQM_PARAMETER_FUNCTION
#undef DAQM_PARAMETER_LIST
} // namespace parameters

namespace internal {
template <typename NP, typename Tag, typename D>
auto choose(const NP& np, Tag tag, const D& d) {
  return CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, tag), d);
}
/// `Triangle_domain::crease_cosine` from the `crease_angle` named parameter.
template <typename NP>
double crease_cosine(const NP& np) {
  const double degrees = choose(np, internal_np::crease_angle_t{}, 0.);
  return degrees > 0. ? std::cos(degrees * CGAL_PI / 180.) : -2.;
}
/// The `vertex_point_map` named parameter, or the mesh's own points.
template <typename Mesh, typename NP>
auto reference_point_map(const Mesh& mesh, const NP& np) {
  return CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, CGAL::internal_np::vertex_point),
                                            get_const_property_map(CGAL::vertex_point, mesh));
}
} // namespace internal

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
