// Subcommands of the daqm program; each registers itself on the CLI11 app.
#ifndef DAQM_TOOLS_COMMANDS_H
#define DAQM_TOOLS_COMMANDS_H

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <string>

namespace daqm_tool {

void add_example_poses_command(CLI::App& app);
void add_metric_command(CLI::App& app);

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
