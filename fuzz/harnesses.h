// The fuzzed entry points, shared by the libFuzzer programs (fuzz_*.cpp,
// built with -DDAQM_FUZZ=ON and clang) and by the regression test that
// replays every input the fuzzers once crashed on (test_fuzz_regressions.cpp,
// in the ordinary test suite). Each takes raw bytes, gives them to the library
// through a file (the readers' interface), and returns normally when the
// library either accepts the input or refuses it with Input_error. Anything
// else (another exception, a broken invariant, a sanitizer report) is a
// finding.
#pragma once

#include <CGAL/deformation_aware_quad_meshing.h>
#include <CGAL/Deformation_aware_quad_meshing/gltf_io.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <fstream>
#include <string>
#include <unistd.h>

namespace daqm_fuzz {

namespace DAQM = CGAL::Deformation_aware_quad_meshing;
using Pose_set = DAQM::Pose_set<>;

// A library result that breaks its documented contract: stop here, so that
// libFuzzer keeps the input (and the regression test fails).
inline void require(bool holds, const char* what) {
  if (holds) return;
  std::fprintf(stderr, "daqm_fuzz: broken invariant: %s\n", what);
  std::abort();
}

// A file of this process (fuzzers may run several processes at once).
class Scratch_file {
public:
  Scratch_file(const std::string& stem, const std::string& extension, const std::uint8_t* data, std::size_t size)
      : m_path((std::filesystem::temp_directory_path() /
                ("daqm_fuzz_" + std::to_string(::getpid()) + "_" + stem + extension)).string()) {
    std::ofstream out(m_path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  ~Scratch_file() { std::error_code ignored; std::filesystem::remove(m_path, ignored); }
  const std::string& path() const { return m_path; }

private:
  std::string m_path;
};

// What every accepted pose set guarantees.
inline void check_pose_set(const Pose_set& set) {
  const auto& mesh = set.reference_mesh();
  require(set.number_of_poses() >= 1, "a pose set without poses");
  for (std::size_t i = 0; i < set.number_of_poses(); ++i) {
    require(set.positions(i).size() == mesh.number_of_vertices(), "a pose with another vertex count");
    for (const auto& p : set.positions(i))
      require(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()), "a non-finite coordinate accepted");
  }
  for (auto f : mesh.faces()) require(mesh.degree(f) == 3, "a non-triangle accepted");
}

// A reference of one pose from a mesh file of the given extension.
inline void pose_file(const std::uint8_t* data, std::size_t size, const std::string& extension) {
  const Scratch_file file("pose", extension, data, size);
  try {
    check_pose_set(DAQM::read_pose_set({file.path()}, 1));
  } catch (const DAQM::Input_error&) {
  }
}

// A later frame (the fast OBJ reader) against a fixed octahedron reference.
inline void obj_frame(const std::uint8_t* data, std::size_t size) {
  static const std::string reference_text =
      "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n"
      "f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n";
  const Scratch_file reference("reference", ".obj", reinterpret_cast<const std::uint8_t*>(reference_text.data()),
                               reference_text.size());
  const Scratch_file frame("frame", ".obj", data, size);
  try {
    const Pose_set set = DAQM::read_pose_set({reference.path(), frame.path()}, 1);
    check_pose_set(set);
    require(set.number_of_poses() == 2, "a frame dropped");
  } catch (const DAQM::Input_error&) {
  }
}

// Two OBJ poses, split at the first NUL byte (or in the middle), and, when
// they are accepted and small, the deformation metric of the pair.
inline void two_poses(const std::uint8_t* data, std::size_t size) {
  std::size_t split = 0;
  while (split < size && data[split] != 0) ++split;
  const std::size_t second = split < size ? split + 1 : (split = size / 2);
  const Scratch_file pose0("pose0", ".obj", data, split);
  const Scratch_file pose1("pose1", ".obj", data + second, size - second);
  try {
    Pose_set set = DAQM::read_pose_set({pose0.path(), pose1.path()}, 1);
    check_pose_set(set);
    auto& mesh = set.reference_mesh();
    if (mesh.number_of_faces() > 64) return;  // keep every execution short
    auto metric = mesh.add_property_map<Pose_set::Mesh::Face_index, Eigen::Matrix3d>("f:metric").first;
    auto guidance = mesh.add_property_map<Pose_set::Mesh::Face_index, DAQM::Guidance_direction>("f:guidance").first;
    DAQM::Exact_maximum_combiner exact;
    DAQM::compute_deformation_metric(mesh, set, DAQM::Euclidean_metric(), exact, DAQM::Stretch_guidance(), metric,
                                     guidance, DAQM::parameters::number_of_threads(1));
    for (auto f : mesh.faces()) require(metric[f].allFinite(), "a non-finite metric");
  } catch (const DAQM::Input_error&) {
  }
}

// A field file of `daqm metric --out`.
inline void field_ply(const std::uint8_t* data, std::size_t size) {
  const Scratch_file file("fields", ".ply", data, size);
  try {
    CGAL::Surface_mesh<CGAL::Epick::Point_3> mesh;
    DAQM::read_field_ply(file.path(), mesh);
  } catch (const DAQM::Input_error&) {
  }
}

// A reference read with repair: whatever it keeps is a valid pose set.
inline void obj_repair(const std::uint8_t* data, std::size_t size) {
  const Scratch_file file("repair", ".obj", data, size);
  try {
    DAQM::Pose_repair_report report;
    check_pose_set(DAQM::read_pose_set({file.path()}, 1, &report));
  } catch (const DAQM::Input_error&) {
  }
}

// A glTF file (binary or JSON) as a pose set, with repair.
inline void gltf(const std::uint8_t* data, std::size_t size) {
  const bool binary = size >= 4 && std::equal(data, data + 4, "glTF");
  const Scratch_file file("scene", binary ? ".glb" : ".gltf", data, size);
  try {
    DAQM::Pose_repair_report report;
    check_pose_set(DAQM::read_gltf_pose_set(file.path(), &report));
  } catch (const DAQM::Input_error&) {
  }
}

using Harness = std::function<void(const std::uint8_t*, std::size_t)>;

// Every harness by the name of its fuzzer (fuzz_NAME) and regression folder
// (fuzz/regressions/NAME).
inline const std::map<std::string, Harness>& harnesses() {
  static const std::map<std::string, Harness> all = {
      {"obj", [](const std::uint8_t* d, std::size_t n) { pose_file(d, n, ".obj"); }},
      {"off", [](const std::uint8_t* d, std::size_t n) { pose_file(d, n, ".off"); }},
      {"ply", [](const std::uint8_t* d, std::size_t n) { pose_file(d, n, ".ply"); }},
      {"obj_frame", obj_frame},
      {"two_poses", two_poses},
      {"field_ply", field_ply},
      {"obj_repair", obj_repair},
      {"gltf", gltf},
  };
  return all;
}

} // namespace daqm_fuzz
