// Subcommands of the daqm program; each registers itself on the CLI11 app.
#ifndef DAQM_TOOLS_COMMANDS_H
#define DAQM_TOOLS_COMMANDS_H

#include <CGAL/Deformation_aware_quad_meshing/gltf_io.h>
#include <CGAL/Deformation_aware_quad_meshing/pose_set.h>
#include <CGAL/Deformation_aware_quad_meshing/runtime_selection.h>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <unistd.h>  // isatty

namespace daqm_tool {

void add_example_poses_command(CLI::App& app);
void add_metric_command(CLI::App& app);
void add_remesh_command(CLI::App& app);
void add_fields_command(CLI::App& app);
void add_evaluate_command(CLI::App& app);

/// The pose files a command reads, and whether they are repaired: one
/// definition for every command that reads poses.
struct Pose_input {
  std::vector<std::string> poses;
  bool repair = false;
  /// What the repair changed, once the poses are read with it.
  CGAL::Deformation_aware_quad_meshing::Pose_repair_report repair_report;

  /// A glTF file is a whole pose set (its mesh and morph targets).
  bool is_gltf() const {
    const std::string e = poses.size() == 1 ? CGAL::Deformation_aware_quad_meshing::internal::lowercase_extension(poses[0]) : "";
    return e == ".glb" || e == ".gltf";
  }
  CGAL::Deformation_aware_quad_meshing::Pose_set<> read_poses(int threads) {
    auto set = is_gltf() ? CGAL::Deformation_aware_quad_meshing::read_gltf_pose_set(poses[0], repair ? &repair_report : nullptr)
                         : CGAL::Deformation_aware_quad_meshing::read_pose_set(poses, threads, repair ? &repair_report : nullptr);
    print_repair();
    return set;
  }
  CGAL::Deformation_aware_quad_meshing::Pose_file_sequence<> pose_sequence() {
    if (is_gltf()) throw CGAL::Deformation_aware_quad_meshing::Input_error(poses[0] + ": a glTF file is read whole, without --stream");
    CGAL::Deformation_aware_quad_meshing::Pose_file_sequence<> sequence(poses, repair ? &repair_report : nullptr);
    print_repair();
    return sequence;
  }

private:
  void print_repair() const {
    if (repair) std::printf("%-32s%s\n", "repair of the input", repair_report.summary().c_str());
  }
};

inline void add_pose_input_options(CLI::App* cmd, Pose_input& o) {
  cmd->add_option("poses", o.poses, "Pose files (pose 0 first), a folder of them, a .txt list, or one glTF file (.glb, .gltf) "
                                    "whose morph targets are the poses after pose 0")->required();
  cmd->add_flag("--repair", o.repair,
                "Repair a dirty reference alike in every pose: merge vertices coincident in every pose, drop degenerate, "
                "repeated and unused elements, orient, split non-manifold vertices");
}

/// The metric, combiner and guidance by name, with the policies' own
/// arguments: what every command that runs the metric stage takes.
struct Metric_choices {
  std::string metric = "euclidean", combine = "max", guidance = "curvature";
  double salient = 0.5, uniform_scale = 1., regularization = 1., blend = 0.5;
  std::size_t guidance_poses = 64;
  bool conservative = false;

  CGAL::Deformation_aware_quad_meshing::Any_pose_metric pose_metric() const {
    return CGAL::Deformation_aware_quad_meshing::Any_pose_metric(metric, uniform_scale, regularization);
  }
  CGAL::Deformation_aware_quad_meshing::Any_combiner combiner() const {
    return CGAL::Deformation_aware_quad_meshing::Any_combiner(combine, conservative, blend);
  }
  CGAL::Deformation_aware_quad_meshing::Any_guidance orientation_guidance() const {
    return CGAL::Deformation_aware_quad_meshing::Any_guidance(guidance);
  }
};

inline void add_metric_choice_options(CLI::App* cmd, Metric_choices& o) {
  namespace DAQM = CGAL::Deformation_aware_quad_meshing;
  cmd->add_option("--metric", o.metric, "Pose metric")->capture_default_str()->check(CLI::IsMember(DAQM::Any_pose_metric::names()));
  cmd->add_option("--combine", o.combine, "Combiner of the pose metrics")->capture_default_str()->check(CLI::IsMember(DAQM::Any_combiner::names()));
  cmd->add_option("--guidance", o.guidance, "Orientation guidance")->capture_default_str()->check(CLI::IsMember(DAQM::Any_guidance::names()));
  cmd->add_option("--salient-threshold", o.salient, "Saliency (curvature or stretch anisotropy, 0..1) above which guidance counts")
      ->capture_default_str()->check(CLI::Range(0., 1.));
  cmd->add_option("--guidance-poses", o.guidance_poses,
                  "Most poses the guidance is averaged over, evenly spaced, the first and last included (0 = every pose); "
                  "the metric combines every pose")
      ->capture_default_str();
  cmd->add_flag("--conservative", o.conservative, "Scale the approximate maximum so that it dominates every pose metric");
  cmd->add_option("--regularization", o.regularization, "epsilon of the curvature metrics, relative to the mesh scale")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--uniform-scale", o.uniform_scale, "s of the uniform metric s*I")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--blend", o.blend, "Weight of the maximum in the blend combiner")->capture_default_str()->check(CLI::Range(0., 1.));
}

/// Options shared by the commands that run the whole pipeline.
struct Pipeline_options : Metric_choices, Pose_input {
  double faces = 1000., face_tolerance = 0.02, crease = 0., guidance_weight = 1., quads_around = 0., max_stretch = 4.;
  int threads = 0, iterations = 20, relax = 10;
  unsigned seed = 0;
  bool quiet = false, no_cleanup = false, steer_count = false;
};

inline void add_pipeline_options(CLI::App* cmd, Pipeline_options& o) {
  add_pose_input_options(cmd, o);
  cmd->add_option("--faces", o.faces, "Faces of the final quad mesh")->capture_default_str()->check(CLI::Range(1., 1e9));
  cmd->add_option("--face-tolerance", o.face_tolerance, "Relative distance of the face count from --faces at which the sizing stops")
      ->capture_default_str()->check(CLI::Range(0., 0.5));
  cmd->add_flag("--steer-count", o.steer_count,
                "Steer the integer step toward --faces so that the first sizing attempt fits (fewer attempts, a different mesh)");
  add_metric_choice_options(cmd, o);
  cmd->add_option("--guidance-weight", o.guidance_weight, "Weight of the guidance in the cross field, relative to smoothness")
      ->capture_default_str()->check(CLI::Range(0., 1e6));
  cmd->add_option("--crease", o.crease, "Dihedral angle (degrees) above which an edge is a crease the quads follow (0 = none)")
      ->capture_default_str()->check(CLI::Range(0., 180.));
  cmd->add_option("--quads-around", o.quads_around,
                  "Quads wanted around a thin part (fingers, horns, tails), for example 6: the density is raised there (0 = off)")
      ->capture_default_str()->check(CLI::Range(0., 64.));
  cmd->add_option("--max-stretch", o.max_stretch,
                  "Cap on the stretch the combined metric takes from the poses, relative to pose 0 (0 = off)")
      ->capture_default_str()->check(CLI::Range(0., 1e6));
  cmd->add_option("--iterations", o.iterations, "Smoothing sweeps per hierarchy level")->capture_default_str()->check(CLI::Range(1, 10000));
  cmd->add_flag("--no-cleanup", o.no_cleanup, "Keep the extracted quads as they are (no valence-lowering clean-up)");
  cmd->add_option("--relax", o.relax, "Tangential relaxation steps of the quad vertices after the clean-up (0 = none)")
      ->capture_default_str()->check(CLI::Range(0, 1000));
  cmd->add_option("--seed", o.seed, "Random seed of the cross field")->capture_default_str();
  cmd->add_option("--threads", o.threads, "Worker threads (0 = all cores; the result does not depend on it)")->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet", o.quiet, "No progress line");
}

/// One progress line on stderr, refreshed in place, only for work that has
/// already taken more than a second.
class Progress_line {
public:
  explicit Progress_line(bool enabled)
      : m_enabled(enabled), m_terminal(isatty(fileno(stderr)) != 0), m_start(std::chrono::steady_clock::now()) {}
  /// On a terminal the line is rewritten in place, once the work has taken a
  /// second; in a log (not a terminal, where a carriage return does not go
  /// back) each stage's end is written, on a line of its own.
  void operator()(const std::string& stage, double fraction) {
    if (!m_enabled) return;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    if (!m_terminal) {
      if (fraction >= 1.) std::fprintf(stderr, "%-24s %5.1f%%  %6.1fs\n", stage.c_str(), 100. * fraction, t);
      return;
    }
    if (t < 1.) return;
    std::fprintf(stderr, "\r%-24s %5.1f%%  %6.1fs", stage.c_str(), 100. * fraction, t);
    m_dirty = true;
  }
  /// Ends the line so that later output starts on a fresh one.
  void finish() {
    if (m_dirty) std::fprintf(stderr, "\n");
    m_dirty = false;
  }
  ~Progress_line() { finish(); }

private:
  bool m_enabled, m_terminal, m_dirty = false;
  std::chrono::steady_clock::time_point m_start;
};

} // namespace daqm_tool

#endif
