// daqm: deformation-aware quad meshing from the command line.
#include "malloc_tuning.h"
#include "commands.h"
#include "output_paths.h"

#include <CGAL/Deformation_aware_quad_meshing/example_poses.h>
#include <CGAL/Deformation_aware_quad_meshing/field_io.h>

#include <iostream>

namespace DAQM = CGAL::Deformation_aware_quad_meshing;

namespace daqm_tool {

void add_example_poses_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("example-poses", "Write a bundled example pose set: a capsule arm bent at the "
                                                  "elbow and stretched by linear blend skinning (arm), or a head "
                                                  "whose mouth, shut in pose 0, opens (mouth)");
  auto out = std::make_shared<std::string>();
  auto poses = std::make_shared<std::size_t>(4);
  auto bend = std::make_shared<double>(DAQM::Arm_example().max_bend_degrees);
  auto shape = std::make_shared<std::string>("arm");
  cmd->add_option("--shape", *shape, "Which example")->capture_default_str()->check(CLI::IsMember({"arm", "mouth"}));
  cmd->add_option("--out", *out, "Output folder (files 0000.obj, 0001.obj, ...)")->required()->check(writable_folder());
  cmd->add_option("--poses", *poses, "Number of poses, including the straight reference")->capture_default_str()->check(CLI::Range(1, 10000));
  cmd->add_option("--bend", *bend, "Elbow angle of the last pose, degrees (arm)")->capture_default_str()->check(CLI::Range(0., 170.));
  auto opening = std::make_shared<double>(DAQM::Mouth_example().max_opening);
  auto corner = std::make_shared<double>(DAQM::Mouth_example().corner_exponent);
  cmd->add_option("--opening", *opening, "How far each lip moves in the last pose, in radii (mouth)")
      ->capture_default_str()->check(CLI::Range(0., 1.));
  cmd->add_option("--corner-exponent", *corner,
                  "Exponent of the opening's profile across the mouth: 2 opens the corners gently, "
                  "1 or less wide (mouth)")->capture_default_str()->check(CLI::Range(0.25, 8.));
  auto falloff = std::make_shared<double>(DAQM::Mouth_example().lip_falloff);
  cmd->add_option("--lip-falloff", *falloff, "Latitude, radians, over which the opening fades away from the lips (mouth)")
      ->capture_default_str()->check(CLI::Range(0.1, 1.5));
  cmd->callback([=] {
    DAQM::Arm_example a;
    a.max_bend_degrees = *bend;
    DAQM::Mouth_example m;
    m.max_opening = *opening;
    m.corner_exponent = *corner;
    m.lip_falloff = *falloff;
    const auto files = DAQM::write_pose_set(*shape == "mouth" ? DAQM::make_mouth_poses(*poses, m) : DAQM::make_arm_poses(*poses, a), *out);
    std::cout << "wrote " << files.size() << " poses to " << *out << '\n';
  });
}

} // namespace daqm_tool

int main(int argc, char** argv) {
  daqm_tool::return_freed_blocks_promptly();
  CLI::App app{"daqm: one quad mesh with static connectivity that stays good in every pose "
               "(Zhou, Campen, Zorin, Tu, Silva 2018)"};
  app.require_subcommand(1);
  daqm_tool::add_example_poses_command(app);
  daqm_tool::add_metric_command(app);
  daqm_tool::add_remesh_command(app);
  daqm_tool::add_fields_command(app);
  daqm_tool::add_evaluate_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "daqm: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
