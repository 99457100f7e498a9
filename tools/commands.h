// Subcommands of the daqm program; each registers itself on the CLI11 app.
#ifndef DAQM_TOOLS_COMMANDS_H
#define DAQM_TOOLS_COMMANDS_H

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace daqm_tool {

void add_example_poses_command(CLI::App& app);
void add_metric_command(CLI::App& app);
void add_remesh_command(CLI::App& app);
void add_fields_command(CLI::App& app);
void add_evaluate_command(CLI::App& app);

/// Options shared by the commands that run the metric stage and the fields.
struct Pipeline_options {
  std::vector<std::string> poses;
  std::string metric = "euclidean", combine = "max", guidance = "curvature";
  double faces = 1000., crease = 0., salient = 0.5, guidance_weight = 1.;
  int threads = 0, iterations = 20, relax = 10;
  unsigned seed = 0;
  bool quiet = false, no_cleanup = false;
};

inline void add_pipeline_options(CLI::App* cmd, Pipeline_options& o) {
  cmd->add_option("poses", o.poses, "Pose files (pose 0 first), a folder of them, or a .txt list")->required();
  cmd->add_option("--faces", o.faces, "Faces of the final quad mesh")->capture_default_str()->check(CLI::Range(1., 1e9));
  cmd->add_option("--metric", o.metric, "Pose metric")->capture_default_str()->check(CLI::IsMember({"euclidean", "uniform", "shape", "shape-squared"}));
  cmd->add_option("--combine", o.combine, "Combiner of the pose metrics")->capture_default_str()->check(CLI::IsMember({"reference", "average", "max", "exact-max"}));
  cmd->add_option("--guidance", o.guidance, "Orientation guidance")->capture_default_str()->check(CLI::IsMember({"curvature", "stretch", "none"}));
  cmd->add_option("--salient-threshold", o.salient, "Saliency (curvature or stretch anisotropy, 0..1) above which guidance counts")
      ->capture_default_str()->check(CLI::Range(0., 1.));
  cmd->add_option("--guidance-weight", o.guidance_weight, "Weight of the guidance in the cross field, relative to smoothness")
      ->capture_default_str()->check(CLI::Range(0., 1e6));
  cmd->add_option("--crease", o.crease, "Dihedral angle (degrees) above which an edge is a crease the quads follow (0 = none)")
      ->capture_default_str()->check(CLI::Range(0., 180.));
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
  explicit Progress_line(bool enabled) : m_enabled(enabled), m_start(std::chrono::steady_clock::now()) {}
  void operator()(const std::string& stage, double fraction) {
    if (!m_enabled) return;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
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
  bool m_enabled, m_dirty = false;
  std::chrono::steady_clock::time_point m_start;
};

} // namespace daqm_tool

#endif
