// The one call of the whole pipeline from the command-line options, shared by
// `daqm remesh` and `daqm fields` so that both show the same fields.
#ifndef DAQM_TOOLS_PIPELINE_H
#define DAQM_TOOLS_PIPELINE_H

#include "commands.h"

#include <CGAL/Deformation_aware_quad_meshing/quadrangulate_poses.h>

#include <functional>

namespace daqm_tool {

template <typename Mesh, typename PoseRange>
auto run_pipeline(const Pipeline_options& o, const Mesh& reference, const PoseRange& poses, Mesh& quad,
                  bool quad_dominant, bool store_fields, Progress_line& progress) {
  namespace DAQM = CGAL::Deformation_aware_quad_meshing;
  return DAQM::quadrangulate_poses(
      reference, poses, quad,
      DAQM::parameters::pose_metric(o.pose_metric())
          .extremal_combiner(o.combiner())
          .orientation_guidance(o.orientation_guidance())
          .number_of_output_faces(o.faces)
          .face_count_tolerance(o.face_tolerance)
          .steered_face_count(o.steer_count)
          .quad_dominant(quad_dominant)
          .store_fields(store_fields)
          .crease_angle(o.crease)
          .guidance_salient_threshold(o.salient)
          .guidance_poses(o.guidance_poses)
          .guidance_weight(o.guidance_weight)
          .quad_cleanup(!o.no_cleanup)
          .relaxation_iterations(o.relax)
          .quads_around_thin_parts(o.quads_around)
          .maximum_stretch(o.max_stretch)
          .number_of_threads(o.threads)
          .progress_callback(DAQM::Progress_callback(std::ref(progress)))
          .random_seed(o.seed)
          .number_of_iterations(o.iterations));
}

} // namespace daqm_tool

#endif
