// Checks of the output paths while the options are parsed: a path that
// cannot be written fails before any computation, and nothing is written.
#ifndef DAQM_TOOLS_OUTPUT_PATHS_H
#define DAQM_TOOLS_OUTPUT_PATHS_H

#include <CGAL/Deformation_aware_quad_meshing/pose_set.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

namespace daqm_tool {

/// Empty if a file can be created in `folder` (an existing folder), else why
/// not. A probe file is created and removed: permissions alone do not tell
/// (read-only file systems, ACLs).
inline std::string cannot_create_in(const std::filesystem::path& folder) {
  namespace fs = std::filesystem;
  for (int i = 0;; ++i) {
    const fs::path probe = folder / (".daqm-write-test-" + std::to_string(i));
    std::error_code ec;
    if (fs::exists(probe, ec)) continue;
    std::ofstream f(probe);
    if (!f) return "cannot create files in folder " + folder.string();
    f.close();
    fs::remove(probe, ec);
    return {};
  }
}

/// Empty if `file` can be written, else why not: an existing file must open
/// for appending (it is left as it is), a new one needs an existing folder
/// that takes files.
inline std::string cannot_write_file(const std::string& file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p(file);
  if (fs::is_directory(p, ec)) return file + " is a folder";
  if (fs::exists(p, ec)) return std::ofstream(p, std::ios::app) ? std::string() : "cannot write " + file;
  const fs::path folder = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(folder, ec)) return "cannot write " + file + ": folder " + folder.string() + " does not exist";
  return cannot_create_in(folder);
}

/// Empty if `folder` exists and takes files, or can be created (its nearest
/// existing ancestor is a folder that takes files), else why not. Nothing is
/// created here: a run that fails later leaves no empty folder.
inline std::string cannot_write_folder(const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(folder), ec);
  if (ec) return "cannot write folder " + folder;
  while (!fs::exists(p, ec) && p.has_parent_path() && p != p.parent_path()) p = p.parent_path();
  if (!fs::is_directory(p, ec)) return "cannot write folder " + folder + ": " + p.string() + " is not a folder";
  return cannot_create_in(p);
}

/// Option check: the file can be written and, if `extensions` are given
/// (lower case, with the dot), ends in one of them.
inline CLI::Validator writable_file(std::vector<std::string> extensions = {}) {
  return CLI::Validator(
      [extensions](std::string& file) -> std::string {
        if (!extensions.empty()) {
          const std::string e = CGAL::Deformation_aware_quad_meshing::internal::lowercase_extension(file);
          if (std::find(extensions.begin(), extensions.end(), e) == extensions.end()) {
            std::string list;
            for (std::size_t i = 0; i < extensions.size(); ++i)
              list += (i == 0 ? "" : i + 1 == extensions.size() ? " or " : ", ") + extensions[i];
            return file + ": the file name must end in " + list;
          }
        }
        return cannot_write_file(file);
      },
      "FILE (writable)");
}

/// Option check: the folder exists and takes files, or can be created.
inline CLI::Validator writable_folder() {
  return CLI::Validator([](std::string& folder) { return cannot_write_folder(folder); }, "FOLDER (writable)");
}

} // namespace daqm_tool

#endif
