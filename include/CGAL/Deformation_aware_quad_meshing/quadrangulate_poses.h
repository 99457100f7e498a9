// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_QUADRANGULATE_POSES_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_QUADRANGULATE_POSES_H

#include <CGAL/Deformation_aware_quad_meshing/deformation_metric.h>
#include <CGAL/Deformation_aware_quad_meshing/extremal_combiners.h>
#include <CGAL/Deformation_aware_quad_meshing/metric_policies.h>
#include <CGAL/Deformation_aware_quad_meshing/pose_transfer.h>
#include <CGAL/Deformation_aware_quad_meshing/quad_extraction.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/boundary_chords.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/quad_cleanup.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/reference_coarsening.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/reference_refinement.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/sheet_projection.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/thin_parts.h>

#include <boost/property_map/function_property_map.hpp>
#include <boost/property_map/property_map.hpp>

#include <chrono>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// \ingroup PkgDAQMRef
/// What `quadrangulate_poses()` did, stage by stage.
struct Quadrangulation_report {
  Deformation_metric_report metric;                        ///< the metric stage
  Cross_field_report cross_field;                          ///< the cross field
  Position_field_report position_field;                    ///< the position field of the mesh kept
  Integer_parametrization_report integer_parametrization;  ///< its integer offsets
  Extraction_report extraction;                            ///< its extraction
  Quad_cleanup_report cleanup;                             ///< and its clean-up
  int refinement_levels = 0;      ///< bisection passes over the reference before the fields (edges to one cell)
  std::size_t field_vertices = 0; ///< vertices the fields were solved on
  /// Vertices of the decimated reference the fields started from when the
  /// input has over 32 vertices per lattice cell (16 per cell then); 0: not decimated.
  std::size_t coarse_reference_vertices = 0;
  /// Reference faces whose metric `quads_around_thin_parts` raised, and the
  /// share of the lattice cells that this added.
  std::size_t thin_part_faces = 0;
  double thin_part_share = 0.;  ///< of the final g-area
  std::vector<std::size_t> attempt_faces;  ///< per position-field solve to hit the face count, the count it gave, in order
  std::vector<double> attempt_scales;      ///< the lattice scale h of each of them
  /// Position-field solves made to hit the face count.
  int sizing_attempts() const { return int(attempt_faces.size()); }
  std::size_t target_faces = 0;  ///< the `number_of_output_faces` asked for
  std::size_t faces = 0;         ///< faces of the quad mesh made
  double seconds_metric = 0.;      ///< wall time of the metric stage
  double seconds_fields = 0.;      ///< of the cross and position fields (every attempt)
  double seconds_extraction = 0.;  ///< of the integer step, the extraction and the clean-up (every attempt)
};

/// \ingroup PkgDAQMRef
/// The refined reference the fields were solved on, and the fields the quad
/// mesh was extracted from (with `store_fields(true)`): what `daqm fields` shows.
struct Quadrangulation_fields {
  std::vector<Eigen::Vector3d> points;                  ///< refined reference on pose 0
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< its triangles (indices into `points`)
  std::vector<std::uint32_t> parent;                    ///< input face of every refined triangle
  std::vector<Eigen::Vector3d> cross;                   ///< per vertex: one g-unit member of the (combed) cross
  std::vector<Eigen::Vector3d> lattice_point;           ///< per vertex: lattice point, re-solved with the integer offsets
  std::vector<char> cross_singular;                     ///< per triangle
  std::vector<char> position_singular;                  ///< per triangle, before the integer correction
};

/// \ingroup PkgDAQMRef
/// What `quadrangulate_poses()` returns besides the quad mesh.
template <typename TriangleMesh>
struct Quadrangulation {
  Quad_embedding<TriangleMesh> embedding;  ///< where the quad mesh lies on the reference: what transfers it to every pose
  Quadrangulation_report report;           ///< what every stage did
  Quadrangulation_fields fields;  ///< empty unless `store_fields(true)`
};

namespace internal {

/// Frees a vector's storage now (clear() keeps the capacity).
template <typename T>
void release(std::vector<T>& v) { std::vector<T>().swap(v); }

/// The embedding of the extracted quad mesh: each vertex located from the
/// face it was last projected onto (`copied` pairs the work mesh's vertices
/// with the output's; a vertex without a face is located on every face;
/// `faces` names the reference's faces by index).
template <typename TriangleMesh, typename Copied, typename PolygonMesh>
Quad_embedding<TriangleMesh> embed_on_sheets(
    const Work_mesh& work, const Copied& copied, const PolygonMesh& quad_mesh, const Sheet_projector& sheets,
    const std::vector<typename boost::graph_traits<TriangleMesh>::face_descriptor>& faces) {
  const auto surface_face = work.property_map<Work_mesh::Vertex_index, std::uint32_t>("v:face");
  auto qim = CGAL::get_initialized_vertex_index_map(quad_mesh);
  Quad_embedding<TriangleMesh> e;
  e.locations.resize(num_vertices(quad_mesh));
  for (const auto& [w, v] : copied) {
    const Eigen::Vector3d p = to_vector(work.point(w));
    // A face nearer by rounding alone is not taken: where two sheets coincide
    // (the lips of a mouth shut in pose 0), a vertex that the clean-up put on
    // one lip would often pass to the other, and its boundary edge would then
    // cross the mouth in the poses that open it.
    const Sheet_location l = sheets.closest(p, surface_face.second ? surface_face.first[w] : std::uint32_t(-1),
                                            1e-12 * sheets.mesh_scale());
    e.locations[get(qim, v)] = {faces[l.face], {l.barycentric[0], l.barycentric[1], l.barycentric[2]}};
    if (l.distance > e.max_distance) {
      e.max_distance = l.distance;
      e.farthest_vertex = std::size_t(get(qim, v));
    }
  }
  return e;
}

} // namespace internal

/// \ingroup PkgDAQMRef
/// The whole pipeline of the paper: the pose metrics of `poses` (a PoseRange
/// such as `Pose_set`, on `reference_mesh`) combined into one metric on pose 0
/// (sections 4-5), the metric-aware cross and position fields (section 6.1),
/// the integer offsets of the position field made consistent around every
/// non-singular face (QuadriFlow's flow step), and the extraction of a pure
/// quad mesh, one quad per lattice cell (section 6). Writes the quad mesh on pose 0 into `quad_mesh` and
/// returns its embedding (use `deform_to_pose()` for the other poses).
///
/// \tparam TriangleMesh a model of `FaceListGraph` whose faces are triangles
/// \tparam PoseRange a model of `PoseRange` on `TriangleMesh`
/// \tparam PolygonMesh a model of `MutableFaceGraph`
/// \tparam NamedParameters a sequence of named parameters
///
/// \param reference_mesh the reference mesh (pose 0)
/// \param poses the poses, pose 0 first
/// \param quad_mesh receives the quad mesh on pose 0
/// \param np optional named parameters among those below
///
/// \return the quad mesh's embedding on `reference_mesh`, the report of every stage and, with `store_fields(true)`,
///   the fields
///
/// \pre `poses.number_of_poses() >= 1`, every pose has the reference's vertices; `quad_mesh` is empty and
///   `number_of_output_faces >= 1` (else `std::invalid_argument`); the reference has a positive area in the metric (else `Input_error`)
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{pose_metric} the `PoseMetric`, default `Euclidean_metric()` \cgalParamNEnd
///   \cgalParamNBegin{extremal_combiner} the `ExtremalCombiner`, default `Approximate_maximum_combiner()` \cgalParamNEnd
///   \cgalParamNBegin{orientation_guidance} the `OrientationGuidance`, default `Curvature_guidance()` \cgalParamNEnd
///   \cgalParamNBegin{number_of_output_faces} quads wanted, default 1000 \cgalParamNEnd
///   \cgalParamNBegin{face_count_tolerance} relative error of the face count at which the lattice scale is kept,
///     default 0.02 (else the nearest of 16 attempts) \cgalParamNEnd
///   \cgalParamNBegin{steered_face_count} steer the integer step's flow toward the face count (within half the
///     tolerance), so that the first attempt nearly always fits: on the shared sets 46 attempts instead of 101 over 42
///     runs, the quality sums as before; default `false` (on by default, the meshes of six tests, most of them of
///     500-600 quads on generated shapes, moved beyond their bounds; doc/extraction.md, "Where the face count is
///     decided") \cgalParamNEnd
///   \cgalParamNBegin{quad_dominant} keep the triangles the extraction leaves, default `false` (mended into quads) \cgalParamNEnd
///   \cgalParamNBegin{quad_cleanup} valence-lowering clean-up of the quads, default `true` \cgalParamNEnd
///   \cgalParamNBegin{maximum_stretch} cap s of the combined metric relative to pose 0's (its eigenvalues
///     there clamped to [1/s^2, s^2], `Stretch_capped_combiner`), default 4 (0: off; doc/metric_stage.md) \cgalParamNEnd
///   \cgalParamNBegin{quads_around_thin_parts} quads wanted around a part whose local radius (half its
///     thickness on pose 0, but at least half its curvature radius) is small against the cell: the metric is raised
///     there, within the face budget (at most half of it), default 0: off (6 is the value measured in
///     doc/extraction.md, "Thin parts") \cgalParamNEnd
///   \cgalParamNBegin{relaxation_iterations} tangential relaxation steps after the clean-up, default 10 \cgalParamNEnd
///   \cgalParamNBegin{crease_angle} dihedral angle in degrees above which an edge is a crease the quads keep,
///     default 0 (none) \cgalParamNEnd
///   \cgalParamNBegin{guidance_salient_threshold} as for `compute_deformation_metric()`, default 0.5 \cgalParamNEnd
///   \cgalParamNBegin{guidance_poses} as for `compute_deformation_metric()`, default 64 \cgalParamNEnd
///   \cgalParamNBegin{jet_fitting_rings} as for `compute_deformation_metric()`, default 2 \cgalParamNEnd
///   \cgalParamNBegin{pullback_cache_bytes} as for `compute_deformation_metric()`, default 256 MiB \cgalParamNEnd
///   \cgalParamNBegin{number_of_iterations} as for `compute_cross_field()`, default 20 \cgalParamNEnd
///   \cgalParamNBegin{guidance_weight} as for `compute_cross_field()`, default 1 \cgalParamNEnd
///   \cgalParamNBegin{boundary_alignment} as for `compute_cross_field()`, default `true` \cgalParamNEnd
///   \cgalParamNBegin{random_seed} as for `compute_cross_field()`, default 0 \cgalParamNEnd
///   \cgalParamNBegin{number_of_threads} worker threads, 0 = all cores (the result does not depend on it) \cgalParamNEnd
///   \cgalParamNBegin{progress_callback} called with a stage name and its fraction done \cgalParamNEnd
///   \cgalParamNBegin{vertex_point_map} pose 0's points; default the reference mesh's points \cgalParamNEnd
///   \cgalParamNBegin{store_fields} keep the refined reference and its fields in the result, default `false` \cgalParamNEnd
/// \cgalNamedParamsEnd
template <typename TriangleMesh, typename PoseRange, typename PolygonMesh,
          typename NamedParameters = CGAL::parameters::Default_named_parameters>
Quadrangulation<TriangleMesh> quadrangulate_poses(const TriangleMesh& reference_mesh, const PoseRange& poses,
                                                  PolygonMesh& quad_mesh,
                                                  const NamedParameters& np = CGAL::parameters::default_values()) {
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  const auto metric = internal::choose(np, internal_np::pose_metric_t{}, Euclidean_metric());
  const auto guidance = internal::choose(np, internal_np::orientation_guidance_t{}, Curvature_guidance());
  const double target = internal::choose(np, internal_np::number_of_output_faces_t{}, 1000.);
  const bool quad_dominant = internal::choose(np, internal_np::quad_dominant_t{}, false);
  const double tolerance = internal::choose(np, internal_np::face_count_tolerance_t{}, 0.02);
  const bool steered_count = internal::choose(np, internal_np::steered_face_count_t{}, false);
  const Progress_callback progress = internal::choose(np, internal_np::progress_callback_t{}, Progress_callback());
  const bool store_fields = internal::choose(np, internal_np::store_fields_t{}, false);
  const bool cleanup = internal::choose(np, internal_np::quad_cleanup_t{}, true);
  const int relaxation = internal::choose(np, internal_np::relaxation_iterations_t{}, 10);
  if (!(target >= 1.)) throw std::invalid_argument("quadrangulate_poses: number_of_output_faces must be at least 1");
  // Its vertex indices name the embedding's entries: another mesh's vertices would get none.
  if (!CGAL::is_empty(quad_mesh)) throw std::invalid_argument("quadrangulate_poses: quad_mesh must be empty");
  internal::Cross_field_options field_options(np);
  field_options.lattice_cells = target;
  auto note = [&](const char* stage) { if (progress) progress(stage, 1.); };

  Quadrangulation<TriangleMesh> result;
  Quadrangulation_report& report = result.report;
  report.target_faces = std::size_t(target);

  // Metric and guidance on pose 0.
  auto t0 = Clock::now();
  const auto vpm = internal::reference_point_map(reference_mesh, np);
  internal::Triangle_domain<TriangleMesh> domain(reference_mesh, vpm);
  auto fim = CGAL::get_initialized_face_index_map(reference_mesh);
  std::vector<Eigen::Matrix3d> metric_of;
  std::vector<Guidance_direction> guidance_of;
  // The boundary in the poses combined, for the boundary chords below.
  std::vector<std::uint32_t> boundary_vertices = internal::Boundary_chords::boundary_vertices(domain);
  std::vector<std::vector<Eigen::Vector3d>> boundary_poses;
  // The poses the combiner takes, up to 64 evenly spaced, for the untangling
  // of the quads in every pose at the end (a static mesh: pose 0 only).
  const std::vector<char> untangled = internal::guidance_pose_sample(poses.number_of_poses(), 64);
  std::vector<std::vector<Eigen::Vector3d>> untangled_poses;
  const internal::Pose_observer observe = [&](std::size_t i, const std::vector<Eigen::Vector3d>& points) {
    if (!boundary_vertices.empty())
      boundary_poses.push_back(internal::Boundary_chords::positions_of(boundary_vertices, points));
    if (i > 0 && i < untangled.size() && untangled[i]) untangled_poses.push_back(points);
  };
  report.metric = [&] {
    // The combiner's state is needed in this stage only (34 MB at 844k triangles for the maximum).
    auto combiner = internal::choose(np, internal_np::extremal_combiner_t{}, Approximate_maximum_combiner());
    Stretch_capped_combiner<decltype(combiner)> capped(std::move(combiner),
                                                       internal::choose(np, internal_np::maximum_stretch_t{}, 4.));
    return internal::compute_deformation_metric_on(domain, poses, metric, capped, guidance, metric_of, guidance_of,
                                                   np, observe);
  }();
  report.seconds_metric = seconds(t0);

  // Fields on the (refined) reference.
  t0 = Clock::now();
  const double quads_around = internal::choose(np, internal_np::quads_around_thin_parts_t{}, 0.);
  internal::Thin_part_floor thin;
  internal::with_threads(field_options.threads, [&] {
    thin = internal::raise_metric_on_thin_parts(domain, metric_of, target, quads_around, field_options.threads);
  });
  report.thin_part_faces = thin.raised_faces;
  report.thin_part_share = thin.added_share;
  const double g_area = internal::g_area(domain, boost::make_iterator_property_map(metric_of.begin(), fim));
  if (!(g_area > 0.)) throw Input_error("quadrangulate_poses: the reference mesh has no area in the metric");
  // One quad per lattice cell.
  double h = std::sqrt(g_area / target);
  // Every edge at most one lattice cell long in the metric: the position field
  // then resolves every cell (no offset beyond one step), while a cell holds
  // only a few vertices, so that rounding noise at cell borders cannot cut a
  // cell into islands. Measured at 4000 quads (irregular vertices): uniform
  // 1-to-4 refinement to a third of a cell, cheburashka 592; edges to half a
  // cell, cheburashka 465, cat 770; to one cell, cheburashka 264, cat 443,
  // samba 281, in a third of the time.
  internal::Coarse_reference coarse = internal::Reference_coarsening().run(domain, metric_of, guidance_of, target);
  const bool coarsened = !coarse.empty();
  if (coarsened) {
    metric_of = std::move(coarse.metric);
    guidance_of = std::move(coarse.guidance);
    report.coarse_reference_vertices = coarse.triangles.points.size();
  }
  internal::Refined_triangles fine = internal::refine_long_edges(
      coarsened ? coarse.triangles.points : domain.reference_points,
      coarsened ? coarse.triangles.triangles : domain.triangles, metric_of, h, std::size_t(1) << 24);
  report.refinement_levels = fine.passes;
  // The metric and guidance per refined face are read through the parent,
  // not copied, and the refined mesh is never built as a Surface_mesh: at 844k
  // triangles they were 260 MB of the peak. Unrefined, the fields' domain
  // takes the reference's arrays, which the projections below then use.
  // Coarsened, the fields' domain is the coarse mesh (refined or not) and the
  // reference stays whole for the projections.
  const bool refined = fine.passes > 0 || coarsened;
  internal::Field_problem<internal::Work_mesh> problem = [&] {
    using Fine_face = internal::Work_mesh::Face_index;
    const auto fine_metric = boost::make_function_property_map<Fine_face>(
        [&](Fine_face f) { return metric_of[fine.parent[std::size_t(f)]]; });
    const auto fine_guidance = boost::make_function_property_map<Fine_face>(
        [&](Fine_face f) { return guidance_of[fine.parent[std::size_t(f)]]; });
    // Refined triangles start where a Surface_mesh built from them starts its
    // faces (halfedge(f) ends at t[0]), as when the fields ran on one: the
    // meshes stay as measured. The fields do not depend on the rotation, but
    // at 4000 quads its rounding alone moves single meshes (samba's Hausdorff
    // distance 0.86 % this way, 1.36 % with the triangles as refined).
    if (refined)
      for (auto& t : fine.triangles) t = {t[2], t[0], t[1]};
    internal::Triangle_geometry g = refined ? internal::Triangle_geometry(std::move(fine.points), std::move(fine.triangles))
                                            : std::move(static_cast<internal::Triangle_geometry&>(domain));
    internal::release(g.edge_inverse);  // the Jacobians are done
    internal::Triangle_domain<internal::Work_mesh> fine_domain(std::move(g));
    fine_domain.crease_cosine = internal::crease_cosine(np);
    std::vector<internal::Boundary_tangents> tangents;
    internal::Hierarchy_level finest = internal::finest_level(fine_domain, fine_metric, fine_guidance, tangents);
    // The face metrics are in the finest level now (at 844k triangles they
    // were 88 MB of the peak while the coarser levels were built).
    internal::release(metric_of);
    internal::release(guidance_of);
    internal::release(fine_domain.vertex_normals);  // copied into the finest level too
    return internal::Field_problem<internal::Work_mesh>(std::move(fine_domain), std::move(finest), std::move(tangents));
  }();
  // From here on the refined triangles name the reference faces they lie on.
  if (coarsened) {
    for (std::uint32_t& p : fine.parent) p = coarse.triangles.parent[p];
    internal::release(coarse.triangles.parent);
  }
  const internal::Triangle_geometry& surface =
      refined ? static_cast<const internal::Triangle_geometry&>(domain) : problem.domain;
  internal::release(domain.edge_inverse);  // the Jacobians are done
  internal::release(domain.vertex_normals);
  internal::release(fine.points);
  internal::release(fine.triangles);
  report.field_vertices = problem.domain.number_of_vertices();
  std::vector<Eigen::Vector3d> cross;
  report.cross_field = internal::solve_cross_field(problem, field_options, cross);
  for (internal::Hierarchy_level& l : problem.levels) internal::release(l.guidance);  // only the cross field reads it
  note("cross field");

  // Every quad vertex knows the reference face it lies on, from the
  // extraction on: new points and moved ones are projected from there onto
  // the same sheet (never by global closeness, which would glue the lips of
  // a mouth shut in pose 0), and the embedding is where they end.
  // Projected points near a sharp edge or corner of the reference go onto it
  // (Sheet_projector::onto_feature, within 0.6 of the mean quad edge, moving
  // at most 0.3 of it): the lattice meets sharp edges (the position field
  // compares across them where the tangent planes meet), this puts the
  // vertices exactly there and keeps the relaxation from rounding them off.
  // Measured on the cube at 4000 quads (pose 0 Hausdorff / diagonal), radius
  // 0 -> 0.25 -> 0.6 of the edge: 1.08 -> 0.81 -> 0.52 % (QuadriFlow 0.79 %).
  const internal::Sheet_projector sheets(surface);
  double feature_radius = 0.;
  auto feature_radius_of = [](const internal::Work_mesh& m) {
    double length = 0.;
    for (auto e : m.edges()) length += std::sqrt(CGAL::squared_distance(m.point(m.source(m.halfedge(e))), m.point(m.target(m.halfedge(e)))));
    return m.number_of_edges() == 0 ? 0. : 0.6 * length / double(m.number_of_edges());
  };
  const internal::Quad_cleanup::Projection project = [&](const Eigen::Vector3d& p, std::uint32_t& face, Eigen::Vector3d& on,
                                                         Eigen::Vector3d& n) {
    const internal::Sheet_location l = sheets.onto_feature(sheets.closest(p, face), feature_radius);
    face = l.face;
    on = l.point;
    n = surface.frame_normal(l.face);
  };
  // A boundary vertex slides half way to where the chords to its two
  // neighbours stray equally from the reference's boundary, in the worst of
  // the poses combined (Boundary_chords): to the middle where no pose bends
  // the boundary, toward the bend where one does. Measured on the mouth at
  // 1000 / 2000 / 3000 / 4000 quads (boundary edge midpoints off the input's
  // boundary in the open pose / diagonal): to the middle in pose 0, 0.20 /
  // 0.10 / 0.12 / 0.11 %; balanced, 0.17 / 0.071 / 0.0999 / 0.091 %.
  const internal::Boundary_chords chords(surface, std::move(boundary_vertices), std::move(boundary_poses));
  const internal::Quad_cleanup::Boundary_slide slide = [&](const internal::Quad_cleanup::Surface_point& previous,
                                                           const internal::Quad_cleanup::Surface_point& at,
                                                           const internal::Quad_cleanup::Surface_point& next,
                                                           internal::Quad_cleanup::Surface_point& to) {
    internal::Boundary_point v, balanced, half;
    if (!chords.locate(at.point, at.face, v) ||
        !chords.balance(chords.locate_along(previous.point, v), chords.locate_along(next.point, v), balanced) ||
        !chords.between(v, balanced, 0.5, half))
      return false;
    to = {chords.point(half), half.face};
    return true;
  };
  const internal::Quad_cleanup::Boundary_sheet lip = [&](const internal::Quad_cleanup::Surface_point& previous,
                                                         const internal::Quad_cleanup::Surface_point& at,
                                                         const internal::Quad_cleanup::Surface_point& next, std::uint32_t& face) {
    internal::Boundary_point a, v, b, on;
    if (!chords.locate(previous.point, previous.face, a) || !chords.locate(at.point, at.face, v) ||
        !chords.locate(next.point, next.face, b) || !chords.on_neighbours_stretch(a, v, b, on))
      return false;
    face = on.face;
    return true;
  };

  // Position field and extraction, rescaling h until the face count fits.
  internal::Work_mesh best;
  double best_error = std::numeric_limits<double>::infinity(), best_feature_radius = 0.;
  double fields_s = seconds(t0), extraction_s = 0.;
  // Face count against h is a noisy power law (about h^-2): power-law steps
  // until the target is bracketed, then bisection in log h.
  double h_fine = 0., h_coarse = 0.;  // tried scales giving too many / too few faces
  for (int attempt = 0; attempt < 16; ++attempt) {
    t0 = Clock::now();
    std::vector<Eigen::Vector3d> q;
    Position_field_report position = internal::solve_position_field(problem, cross, h, field_options, q);
    fields_s += seconds(t0);
    note("position field");
    t0 = Clock::now();
    Integer_parametrization_report integer;
    internal::Integer_lattice lattice;
    internal::with_threads(field_options.threads, [&] {
      lattice = internal::build_integer_lattice(problem.domain, problem.levels[0], cross, q, h, integer, field_options.threads);
    });
    if (!store_fields) internal::release(lattice.cross);  // nothing else reads the combed cross
    position.singular_faces = internal::position_singular_faces(problem.domain, lattice);
    // Steered, the flow is aimed at the target (within half the tolerance):
    // the extraction and clean-up change the lattice's count by 0.3 to 2 %
    // (measured on the shared sets), so the first attempt fits where the
    // unsteered flow missed by up to 16 %.
    internal::cancel_residuals(problem.domain, lattice, integer, 30., 200000,
                               steered_count ? internal::Lattice_cell_target{target, 0.5 * tolerance} : internal::Lattice_cell_target{});
    internal::remove_flips(problem.domain, lattice, integer);
    internal::count_lattice_defects(problem.domain, lattice, integer);
    note("integer offsets");
    lattice.release_flow_data();
    std::vector<Eigen::Vector3d> q_even;
    internal::with_threads(field_options.threads,
                           [&] { q_even = internal::solve_positions_with_offsets(problem.domain, lattice, q); });
    internal::release(lattice.basis);
    internal::release(q);
    Extraction_report extraction;
    internal::Work_mesh m = internal::Quad_extractor<decltype(problem.domain)>(problem.domain, lattice, q_even)
                                .run(!quad_dominant, extraction);
    // The extraction's faces are of the refined mesh: name their parents.
    // Points inserted by the mending are midpoints of chords: bring them onto pose 0.
    const auto inserted = m.property_map<internal::Work_mesh::Vertex_index, char>("v:inserted");
    const auto surface_face = m.property_map<internal::Work_mesh::Vertex_index, std::uint32_t>("v:face").first;
    feature_radius = feature_radius_of(m);
    for (auto v : m.vertices()) {
      surface_face[v] = fine.parent[surface_face[v]];
      if (!inserted.second || !inserted.first[v]) continue;
      Eigen::Vector3d on, n;
      project(internal::to_vector(m.point(v)), surface_face[v], on, n);
      m.point(v) = internal::to_point(on);
    }
    note("quad extraction");
    Quad_cleanup_report cleaned;
    if (cleanup && !quad_dominant) m = internal::Quad_cleanup(m, project).run(0, cleaned);
    extraction_s += seconds(t0);
    report.attempt_faces.push_back(m.number_of_faces());
    report.attempt_scales.push_back(h);
    const double count = double(m.number_of_faces());
    const double error = std::abs(count - target) / target;
    if (error < best_error) {
      best_error = error;
      best = std::move(m);
      best_feature_radius = feature_radius;
      report.position_field = std::move(position);
      report.integer_parametrization = integer;
      report.extraction = extraction;
      report.cleanup = cleaned;
      if (store_fields) {
        Quadrangulation_fields& s = result.fields;
        s.points = problem.domain.reference_points;
        s.triangles = problem.domain.triangles;
        s.parent = fine.parent;
        s.cross = lattice.cross;
        s.lattice_point = q_even;
        s.cross_singular = lattice.cross_singular;
        s.position_singular.assign(problem.domain.number_of_faces(), 0);
        for (std::size_t f : report.position_field.singular_faces) s.position_singular[f] = 1;
      }
    }
    if (error <= tolerance || count == 0.) break;
    if (count > target) h_fine = std::max(h_fine, h);
    else h_coarse = h_coarse == 0. ? h : std::min(h_coarse, h);
    h = h_fine > 0. && h_coarse > h_fine ? std::sqrt(h_fine * h_coarse) : h * std::sqrt(count / target);
  }
  note("position field and extraction");

  t0 = Clock::now();
  if (cleanup && !quad_dominant) {
    // The relaxation once, on the mesh kept (the clean-up's changes of
    // connectivity ran in every attempt: they change the face count), then
    // vertices onto the reference vertices the quads miss by over half an
    // edge (protrusions of a cell or two: Quad_cleanup::capture).
    Quad_cleanup_report relaxed;
    feature_radius = best_feature_radius;
    const internal::Quad_cleanup::Pose_positions pose_positions = [&](const Eigen::Vector3d& p, std::uint32_t face,
                                                                      std::vector<Eigen::Vector3d>& in_poses) {
      const std::array<std::uint32_t, 3>& t = surface.triangles[face];
      const Eigen::Vector3d w = internal::closest_on_triangle(p, surface.reference_points[t[0]], surface.reference_points[t[1]],
                                                              surface.reference_points[t[2]]).barycentric;
      in_poses.resize(untangled_poses.size());
      for (std::size_t k = 0; k < untangled_poses.size(); ++k) {
        const std::vector<Eigen::Vector3d>& pose = untangled_poses[k];
        in_poses[k] = w[0] * pose[t[0]] + w[1] * pose[t[1]] + w[2] * pose[t[2]];
      }
    };
    std::vector<internal::Quad_cleanup::Surface_point> reference_vertices;
    for (std::size_t v = 0; v < surface.number_of_vertices(); ++v)
      if (surface.vertex_face_offsets[v] < surface.vertex_face_offsets[v + 1])
        reference_vertices.push_back({surface.reference_points[v], surface.vertex_faces[surface.vertex_face_offsets[v]]});
    best = internal::Quad_cleanup(best, project)
               .capturing(std::move(reference_vertices), 0.5, field_options.threads,
                          [&](const Eigen::Vector3d& p, std::uint32_t face) {
                            return sheets.closest(p, face).distance <= 1e-9 * surface.mesh_scale;
                          })
               .sliding_on_boundary(slide, lip)
               .untangling(0.2, untangled_poses.size() + 1, pose_positions)
               .run(relaxation, relaxed, false);
    report.cleanup.captured_points = relaxed.captured_points;
    report.cleanup.relaxed_vertices = relaxed.relaxed_vertices;
    report.cleanup.untangled_vertices = relaxed.untangled_vertices;
    report.cleanup.mended_folds = relaxed.mended_folds;
    report.cleanup.slid_boundary_vertices = relaxed.slid_boundary_vertices;
    report.cleanup.boundary_vertices_put_on_their_lip = relaxed.boundary_vertices_put_on_their_lip;
    report.cleanup.reverted = report.cleanup.reverted || relaxed.reverted;
  }
  report.faces = best.number_of_faces();
  std::vector<std::pair<internal::Work_mesh::Vertex_index, typename boost::graph_traits<PolygonMesh>::vertex_descriptor>> copied;
  CGAL::copy_face_graph(best, quad_mesh, CGAL::parameters::vertex_to_vertex_output_iterator(std::back_inserter(copied)));
  result.embedding = internal::embed_on_sheets<TriangleMesh>(best, copied, quad_mesh, sheets, domain.faces);
  extraction_s += seconds(t0);
  report.seconds_fields = fields_s;
  report.seconds_extraction = extraction_s;
  note("quad mesh");
  return result;
}

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
