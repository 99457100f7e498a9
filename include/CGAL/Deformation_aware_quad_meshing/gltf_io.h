// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_GLTF_IO_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_GLTF_IO_H

// glTF 2.0 with morph targets: the format artists' tools (Blender, three.js,
// game engines) take an animated mesh in. This header needs nlohmann/json
// (Debian's nlohmann-json3-dev), which the rest of the package does not; it
// is written on it rather than on tinygltf because the package reads and
// writes only what a pose set is (one triangle primitive, its positions and
// their morph targets), which a JSON document and one binary buffer hold.

#include <CGAL/Deformation_aware_quad_meshing/input_error.h>
#include <CGAL/Deformation_aware_quad_meshing/pose_set.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// \ingroup PkgDAQMRef
/// Options of `write_gltf()`.
struct Gltf_options {
  /// Key poses per second of the animation that plays the poses in order
  /// (pose i at time i / frames_per_second, linear between them).
  double frames_per_second = 24.;
  bool animation = true;  ///< write that animation (the morph targets are written either way)
  /// Names of the morph targets (poses 1, 2, ...), as Blender's shape keys; empty: "pose 1", ...
  std::vector<std::string> target_names;
};

namespace internal {

constexpr std::uint32_t gltf_float = 5126, gltf_unsigned_byte = 5121, gltf_unsigned_short = 5123, gltf_unsigned_int = 5125;

/// A little-endian binary buffer grown in 4-byte aligned views.
struct Gltf_buffer {
  std::vector<unsigned char> bytes;
  nlohmann::json views = nlohmann::json::array();

  std::size_t add_view(const void* data, std::size_t size, int target) {
    while (bytes.size() % 4) bytes.push_back(0);
    nlohmann::json v = {{"buffer", 0}, {"byteOffset", bytes.size()}, {"byteLength", size}};
    if (target) v["target"] = target;
    const auto* p = static_cast<const unsigned char*>(data);
    bytes.insert(bytes.end(), p, p + size);
    views.push_back(v);
    return views.size() - 1;
  }
};

inline nlohmann::json vec3_accessor(std::size_t view, const std::vector<float>& xyz) {
  std::array<float, 3> lo{}, hi{};
  lo.fill(std::numeric_limits<float>::infinity());
  hi.fill(-std::numeric_limits<float>::infinity());
  for (std::size_t k = 0; k < xyz.size(); ++k) {
    lo[k % 3] = std::min(lo[k % 3], xyz[k]);
    hi[k % 3] = std::max(hi[k % 3], xyz[k]);
  }
  return {{"bufferView", view}, {"componentType", gltf_float}, {"count", xyz.size() / 3}, {"type", "VEC3"},
          {"min", lo}, {"max", hi}};
}

/// The faces as triangles in vertex-index order: a quad split along its
/// shorter diagonal in `points` (pose 0, the same split for every pose), a
/// larger polygon as a fan.
template <typename PolygonMesh, typename VertexIndexMap, typename Points>
std::vector<std::uint32_t> gltf_triangles(const PolygonMesh& mesh, VertexIndexMap vim, const Points& points) {
  std::vector<std::uint32_t> out;
  for (auto f : faces(mesh)) {
    std::vector<std::uint32_t> c;
    for (auto v : CGAL::vertices_around_face(halfedge(f, mesh), mesh)) c.push_back(std::uint32_t(get(vim, v)));
    std::size_t start = 0;
    if (c.size() == 4) {
      auto d2 = [&](std::uint32_t a, std::uint32_t b) {
        double s = 0.;
        for (int k = 0; k < 3; ++k) s += (points[3 * a + k] - points[3 * b + k]) * (points[3 * a + k] - points[3 * b + k]);
        return s;
      };
      if (d2(c[1], c[3]) < d2(c[0], c[2])) start = 1;
    }
    for (std::size_t k = 1; k + 1 < c.size(); ++k)
      out.insert(out.end(), {c[start], c[(start + k) % c.size()], c[(start + k + 1) % c.size()]});
  }
  return out;
}

} // namespace internal

/// \ingroup PkgDAQMRef
/// Writes `mesh` in every pose of `poses` (a `PoseRange` whose vertex point
/// maps are on `mesh`, e.g. `Transferred_poses` of a quad mesh) as one binary
/// glTF 2.0 file (`.glb`): pose 0 is the mesh, every later pose a morph target
/// (POSITION displacements), and, unless `options.animation` is false, an
/// animation that plays the poses in order. glTF has no quads: each quad is
/// split along its shorter diagonal in pose 0 (larger polygons as fans), the
/// same triangles in every pose. Positions are single precision, as glTF
/// requires. Throws `Input_error` when the file cannot be written.
///
/// \tparam PolygonMesh a model of `FaceListGraph`
/// \tparam PoseRange a model of `PoseRange` on `mesh`
/// \param file the `.glb` file to write
/// \param mesh the mesh
/// \param poses its poses, pose 0 first
/// \param options the animation's frame rate and whether there is one
/// \pre `poses.number_of_poses() >= 1` (else `std::invalid_argument`)
template <typename PolygonMesh, typename PoseRange>
void write_gltf(const std::string& file, const PolygonMesh& mesh, const PoseRange& poses,
                const Gltf_options& options = Gltf_options()) {
  using nlohmann::json;
  if (poses.number_of_poses() == 0) throw std::invalid_argument("write_gltf: no pose");
  const auto vim = CGAL::get_initialized_vertex_index_map(mesh);
  const std::size_t n = num_vertices(mesh);
  auto positions_of = [&](std::size_t i) {
    std::vector<float> xyz(3 * n);
    poses.visit_pose(i, [&](const auto& map) {
      for (auto v : vertices(mesh)) {
        const auto& p = get(map, v);
        const std::size_t k = 3 * std::size_t(get(vim, v));
        xyz[k] = float(CGAL::to_double(p.x()));
        xyz[k + 1] = float(CGAL::to_double(p.y()));
        xyz[k + 2] = float(CGAL::to_double(p.z()));
      }
    });
    return xyz;
  };
  internal::Gltf_buffer buffer;
  json accessors = json::array();
  const std::vector<float> base = positions_of(0);
  for (float x : base)
    if (!std::isfinite(x)) throw Input_error("glTF " + file + ": pose 0 has a coordinate out of single-precision range");
  const std::vector<std::uint32_t> triangles = internal::gltf_triangles(mesh, vim, base);
  accessors.push_back(internal::vec3_accessor(buffer.add_view(base.data(), base.size() * 4, 34962), base));
  accessors.push_back({{"bufferView", buffer.add_view(triangles.data(), triangles.size() * 4, 34963)},
                       {"componentType", internal::gltf_unsigned_int}, {"count", triangles.size()}, {"type", "SCALAR"}});
  json targets = json::array(), names = json::array();
  for (std::size_t i = 1; i < poses.number_of_poses(); ++i) {
    std::vector<float> d = positions_of(i);
    for (std::size_t k = 0; k < d.size(); ++k) d[k] -= base[k];
    targets.push_back({{"POSITION", accessors.size()}});
    accessors.push_back(internal::vec3_accessor(buffer.add_view(d.data(), d.size() * 4, 34962), d));
    names.push_back(i - 1 < options.target_names.size() ? options.target_names[i - 1] : "pose " + std::to_string(i));
  }
  json primitive = {{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"mode", 4}};
  json gltf_mesh = {{"name", "DAQM quad mesh"}};
  if (!targets.empty()) {
    primitive["targets"] = targets;
    gltf_mesh["weights"] = std::vector<float>(targets.size(), 0.f);
    gltf_mesh["extras"] = {{"targetNames", names}};
  }
  gltf_mesh["primitives"] = json::array({primitive});
  json doc = {{"asset", {{"version", "2.0"}, {"generator", "DAQM (Deformation-aware quad meshing)"}}},
              {"scene", 0},
              {"scenes", json::array({{{"nodes", json::array({0})}}})},
              {"nodes", json::array({{{"mesh", 0}, {"name", "DAQM quad mesh"}}})},
              {"meshes", json::array({gltf_mesh})}};
  if (options.animation && !targets.empty()) {
    // Key k shows pose k: all weights 0 for pose 0, weight 1 on target k - 1 otherwise.
    const std::size_t keys = poses.number_of_poses(), m = targets.size();
    std::vector<float> times(keys), weights(keys * m, 0.f);
    for (std::size_t k = 0; k < keys; ++k) {
      times[k] = float(double(k) / options.frames_per_second);
      if (k > 0) weights[k * m + (k - 1)] = 1.f;
    }
    const std::size_t input = accessors.size();
    accessors.push_back({{"bufferView", buffer.add_view(times.data(), times.size() * 4, 0)},
                         {"componentType", internal::gltf_float}, {"count", keys}, {"type", "SCALAR"},
                         {"min", {times.front()}}, {"max", {times.back()}}});
    accessors.push_back({{"bufferView", buffer.add_view(weights.data(), weights.size() * 4, 0)},
                         {"componentType", internal::gltf_float}, {"count", weights.size()}, {"type", "SCALAR"}});
    doc["animations"] = json::array({{{"name", "poses"},
                                      {"samplers", json::array({{{"input", input}, {"output", input + 1}, {"interpolation", "LINEAR"}}})},
                                      {"channels", json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}})}}});
  }
  while (buffer.bytes.size() % 4) buffer.bytes.push_back(0);
  doc["accessors"] = accessors;
  doc["bufferViews"] = buffer.views;
  doc["buffers"] = json::array({{{"byteLength", buffer.bytes.size()}}});
  std::string text = doc.dump();
  while (text.size() % 4) text.push_back(' ');
  std::ofstream out(file, std::ios::binary);
  if (!out) throw Input_error("glTF " + file + ": cannot be written");
  auto u32 = [&](std::uint32_t x) {
    const unsigned char b[4] = {(unsigned char)(x), (unsigned char)(x >> 8), (unsigned char)(x >> 16), (unsigned char)(x >> 24)};
    out.write(reinterpret_cast<const char*>(b), 4);
  };
  u32(0x46546C67u);  // "glTF"
  u32(2);
  u32(std::uint32_t(12 + 8 + text.size() + 8 + buffer.bytes.size()));
  u32(std::uint32_t(text.size()));
  u32(0x4E4F534Au);  // "JSON"
  out.write(text.data(), std::streamsize(text.size()));
  u32(std::uint32_t(buffer.bytes.size()));
  u32(0x004E4942u);  // "BIN\0"
  out.write(reinterpret_cast<const char*>(buffer.bytes.data()), std::streamsize(buffer.bytes.size()));
  if (!out) throw Input_error("glTF " + file + ": failed writing");
}

namespace internal {

/// A parsed glTF document and its buffers, with checked access to accessors.
class Gltf_document {
public:
  explicit Gltf_document(const std::string& file) : m_file(file) {
    require_file(file, "glTF");
    const std::string bytes = read_whole_file(file, "glTF (" + file + ")");
    std::string json_text;
    std::vector<unsigned char> glb_bin;
    if (bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0) {
      if (bytes.size() < 20) fail("truncated GLB header");
      const std::uint32_t version = u32(bytes, 4), length = u32(bytes, 8);
      if (version != 2) fail("GLB version " + std::to_string(version) + " (only glTF 2.0 is read)");
      if (length > bytes.size()) fail("GLB header says " + std::to_string(length) + " bytes, the file has " + std::to_string(bytes.size()));
      std::size_t at = 12;
      while (at + 8 <= length) {
        const std::uint32_t size = u32(bytes, at), type = u32(bytes, at + 4);
        if (size > length - at - 8) fail("GLB chunk at byte " + std::to_string(at) + " runs past the end");
        if (type == 0x4E4F534Au && json_text.empty()) json_text = bytes.substr(at + 8, size);
        else if (type == 0x004E4942u && glb_bin.empty()) glb_bin.assign(bytes.begin() + std::ptrdiff_t(at + 8), bytes.begin() + std::ptrdiff_t(at + 8 + size));
        at += 8 + std::size_t(size);
      }
      if (json_text.empty()) fail("GLB without a JSON chunk");
    } else {
      json_text = bytes;
    }
    try {
      m_doc = nlohmann::json::parse(json_text);
    } catch (const std::exception& e) {
      fail(std::string("not valid JSON: ") + e.what());
    }
    if (!m_doc.is_object() || !m_doc.contains("asset") || m_doc["asset"].value("version", std::string()) .substr(0, 2) != "2.")
      fail("not a glTF 2.0 document (asset.version)");
    for (const auto& b : array("buffers")) {
      std::vector<unsigned char> data;
      if (!b.contains("uri")) {
        if (glb_bin.empty() && m_buffers.empty()) fail("buffer without uri and no GLB binary chunk");
        data = glb_bin;
      } else {
        const std::string uri = b["uri"].get<std::string>();
        const std::string prefix = "data:application/octet-stream;base64,", prefix2 = "data:application/gltf-buffer;base64,";
        if (uri.compare(0, prefix.size(), prefix) == 0) data = base64(uri.substr(prefix.size()));
        else if (uri.compare(0, prefix2.size(), prefix2) == 0) data = base64(uri.substr(prefix2.size()));
        else if (uri.compare(0, 5, "data:") == 0) fail("buffer data URI of an unknown media type");
        else {
          const std::string path = (std::filesystem::path(file).parent_path() / uri).string();
          require_file(path, "glTF buffer of " + file);
          const std::string raw = read_whole_file(path, "glTF buffer (" + path + ")");
          data.assign(raw.begin(), raw.end());
        }
      }
      const std::size_t length = number(b, "byteLength", "buffer");
      if (data.size() < length) fail("buffer " + std::to_string(m_buffers.size()) + " holds " + std::to_string(data.size()) +
                                     " bytes, its byteLength says " + std::to_string(length));
      m_buffers.push_back(std::move(data));
    }
  }

  const nlohmann::json& doc() const { return m_doc; }
  [[noreturn]] void fail(const std::string& what) const { throw Input_error("glTF " + m_file + ": " + what); }

  const nlohmann::json& array(const char* key) const {
    static const nlohmann::json empty = nlohmann::json::array();
    if (!m_doc.contains(key)) return empty;
    if (!m_doc[key].is_array()) fail(std::string("\"") + key + "\" is not an array");
    return m_doc[key];
  }
  const nlohmann::json& element(const char* key, std::size_t i) const {
    const nlohmann::json& a = array(key);
    if (i >= a.size() || !a[i].is_object()) fail(std::string(key) + " " + std::to_string(i) + " does not exist");
    return a[i];
  }
  std::size_t number(const nlohmann::json& o, const char* key, const std::string& what) const {
    if (!o.contains(key) || !o[key].is_number_unsigned()) fail(what + " has no valid \"" + key + "\"");
    return o[key].get<std::size_t>();
  }

  /// Accessor `a` as doubles, `components` per element (3 for VEC3, 1 for SCALAR).
  std::vector<double> read(std::size_t a, std::size_t components, bool integer) const {
    const nlohmann::json& acc = element("accessors", a);
    const std::string what = "accessor " + std::to_string(a);
    if (acc.contains("sparse")) fail(what + " is sparse (not read; export without sparse accessors)");
    const std::size_t count = number(acc, "count", what), type = number(acc, "componentType", what);
    const std::string shape = acc.value("type", std::string());
    if ((components == 3 && shape != "VEC3") || (components == 1 && shape != "SCALAR"))
      fail(what + " is " + shape + ", expected " + (components == 3 ? "VEC3" : "SCALAR"));
    std::size_t size = 0;
    if (!integer && type == gltf_float) size = 4;
    else if (integer && type == gltf_unsigned_byte) size = 1;
    else if (integer && type == gltf_unsigned_short) size = 2;
    else if (integer && type == gltf_unsigned_int) size = 4;
    else fail(what + " has component type " + std::to_string(type) + (integer ? " (indices must be unsigned integers)" : " (positions must be float)"));
    if (!acc.contains("bufferView")) {  // all zeros, as the specification says
      if (count > (std::size_t(1) << 26)) fail(what + " has " + std::to_string(count) + " elements and no data");
      return std::vector<double>(count * components, 0.);
    }
    const nlohmann::json& view = element("bufferViews", number(acc, "bufferView", what));
    const std::size_t buffer = number(view, "buffer", "bufferView"), view_offset = view.value("byteOffset", std::size_t(0)),
                      view_length = number(view, "byteLength", "bufferView"), offset = acc.value("byteOffset", std::size_t(0));
    const std::size_t stride = view.contains("byteStride") ? number(view, "byteStride", "bufferView") : size * components;
    if (buffer >= m_buffers.size()) fail(what + ": its buffer view names buffer " + std::to_string(buffer) + ", which does not exist");
    if (view_offset > m_buffers[buffer].size() || view_length > m_buffers[buffer].size() - view_offset)
      fail(what + ": its buffer view runs past the end of buffer " + std::to_string(buffer));
    if (stride < size * components) fail(what + ": byteStride " + std::to_string(stride) + " is smaller than an element");
    if (count > 0 && (offset > view_length || (count - 1) > (view_length - offset) / stride ||
                      (count - 1) * stride + size * components > view_length - offset))
      fail(what + ": " + std::to_string(count) + " elements run past the end of its buffer view");
    std::vector<double> out(count * components, 0.);
    const unsigned char* base = m_buffers[buffer].data() + view_offset + offset;
    for (std::size_t e = 0; e < count; ++e)
      for (std::size_t c = 0; c < components; ++c) {
        const unsigned char* p = base + e * stride + c * size;
        std::uint32_t bits = 0;
        for (std::size_t b = 0; b < size; ++b) bits |= std::uint32_t(p[b]) << (8 * b);
        if (!integer) {
          float x;
          std::memcpy(&x, &bits, 4);
          if (!std::isfinite(x)) fail(what + ": element " + std::to_string(e) + " is not finite");
          out[e * components + c] = double(x);
        } else {
          out[e * components + c] = double(bits);
        }
      }
    return out;
  }

private:
  static std::uint32_t u32(const std::string& s, std::size_t at) {
    return std::uint32_t((unsigned char)s[at]) | std::uint32_t((unsigned char)s[at + 1]) << 8 |
           std::uint32_t((unsigned char)s[at + 2]) << 16 | std::uint32_t((unsigned char)s[at + 3]) << 24;
  }
  std::vector<unsigned char> base64(const std::string& s) const {
    std::vector<unsigned char> out;
    std::uint32_t acc = 0;
    int bits = 0;
    for (char ch : s) {
      int v;
      if (ch >= 'A' && ch <= 'Z') v = ch - 'A';
      else if (ch >= 'a' && ch <= 'z') v = ch - 'a' + 26;
      else if (ch >= '0' && ch <= '9') v = ch - '0' + 52;
      else if (ch == '+') v = 62;
      else if (ch == '/') v = 63;
      else if (ch == '=') break;
      else fail("buffer data URI is not base64");
      acc = (acc << 6) | std::uint32_t(v);
      bits += 6;
      if (bits >= 8) {
        bits -= 8;
        out.push_back((unsigned char)((acc >> bits) & 0xFF));
      }
    }
    return out;
  }

  std::string m_file;
  nlohmann::json m_doc;
  std::vector<std::vector<unsigned char>> m_buffers;
};

} // namespace internal

namespace internal {
template <typename Point>
Pose_set<Point> read_gltf_pose_set(const std::string& file, Pose_repair_report* repair);
}

/// \ingroup PkgDAQMRef
/// Reads a glTF 2.0 file (`.glb`, or `.gltf` with its buffers in data URIs or
/// files beside it) as a pose set: the first primitive of the first mesh is
/// pose 0 (triangles; POSITION and indices), each of its morph targets one
/// more pose (pose 0 plus the target's POSITION displacements), in target
/// order; poses are named "FILE#NAME" with the target names of the mesh's
/// `extras.targetNames` when present. Validated and, with `repair`, repaired
/// as `read_pose_set()` does (exporters split vertices along UV seams, which
/// the repair merges: they coincide in every pose). Throws `Input_error`
/// naming the file and the accessor, primitive or target otherwise.
///
/// \tparam Point the point type of the pose set
/// \param file the glTF file
/// \param repair if not null, repair the reference and write what changed there
/// \return the pose set
template <typename Point = CGAL::Epick::Point_3>
Pose_set<Point> read_gltf_pose_set(const std::string& file, Pose_repair_report* repair = nullptr) {
  // A member of the wrong JSON type (a string where a count belongs, say)
  // surfaces as nlohmann's exception: say it is the file's fault.
  try {
    return internal::read_gltf_pose_set<Point>(file, repair);
  } catch (const nlohmann::json::exception& e) {
    throw Input_error("glTF " + file + ": a member has the wrong JSON type (" + e.what() + ")");
  }
}

namespace internal {
template <typename Point>
Pose_set<Point> read_gltf_pose_set(const std::string& file, Pose_repair_report* repair) {
  const internal::Gltf_document g(file);
  const nlohmann::json& mesh = g.element("meshes", 0);
  if (!mesh.contains("primitives") || !mesh["primitives"].is_array() || mesh["primitives"].empty())
    g.fail("mesh 0 has no primitive");
  if (mesh["primitives"].size() > 1) g.fail("mesh 0 has " + std::to_string(mesh["primitives"].size()) + " primitives (one is read: join them before export)");
  const nlohmann::json& primitive = mesh["primitives"][0];
  if (primitive.value("mode", 4) != 4) g.fail("primitive 0 is not triangles (mode " + std::to_string(primitive.value("mode", 4)) + ")");
  if (!primitive.contains("attributes") || !primitive["attributes"].contains("POSITION")) g.fail("primitive 0 has no POSITION");
  const std::vector<double> base = g.read(g.number(primitive["attributes"], "POSITION", "primitive 0's attributes"), 3, false);
  const std::size_t n = base.size() / 3;
  internal::Polygon_soup<Point> ref;
  for (std::size_t v = 0; v < n; ++v) ref.points.emplace_back(base[3 * v], base[3 * v + 1], base[3 * v + 2]);
  std::vector<double> index;
  if (primitive.contains("indices")) index = g.read(g.number(primitive, "indices", "primitive 0"), 1, true);
  else for (std::size_t v = 0; v < n; ++v) index.push_back(double(v));
  if (index.size() % 3) g.fail("primitive 0 has " + std::to_string(index.size()) + " indices, not a multiple of 3");
  for (std::size_t k = 0; k < index.size(); k += 3) {
    std::vector<std::size_t> t = {std::size_t(index[k]), std::size_t(index[k + 1]), std::size_t(index[k + 2])};
    for (std::size_t v : t)
      if (v >= n) g.fail("triangle " + std::to_string(k / 3) + " refers to vertex " + std::to_string(v) + " but POSITION has " + std::to_string(n));
    if ((t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) && !repair)
      g.fail("triangle " + std::to_string(k / 3) + " uses a vertex twice" + internal::repair_hint());
    ref.faces.push_back(std::move(t));
  }
  if (ref.faces.empty()) g.fail("primitive 0 has no triangle");
  std::vector<std::string> names = {file};
  std::vector<std::vector<Point>> positions(1);
  if (primitive.contains("targets")) {
    if (!primitive["targets"].is_array()) g.fail("primitive 0's targets is not an array");
    const nlohmann::json* target_names = nullptr;
    if (mesh.contains("extras") && mesh["extras"].is_object() && mesh["extras"].contains("targetNames") &&
        mesh["extras"]["targetNames"].is_array())
      target_names = &mesh["extras"]["targetNames"];
    for (std::size_t t = 0; t < primitive["targets"].size(); ++t) {
      const nlohmann::json& target = primitive["targets"][t];
      if (!target.is_object() || !target.contains("POSITION")) g.fail("morph target " + std::to_string(t) + " has no POSITION");
      const std::vector<double> d = g.read(g.number(target, "POSITION", "morph target " + std::to_string(t)), 3, false);
      if (d.size() != base.size()) g.fail("morph target " + std::to_string(t) + " has " + std::to_string(d.size() / 3) + " positions, POSITION has " + std::to_string(n));
      std::vector<Point> p;
      p.reserve(n);
      for (std::size_t v = 0; v < n; ++v) p.emplace_back(base[3 * v] + d[3 * v], base[3 * v + 1] + d[3 * v + 1], base[3 * v + 2] + d[3 * v + 2]);
      positions.push_back(std::move(p));
      const bool named = target_names && t < target_names->size() && (*target_names)[t].is_string();
      names.push_back(file + "#" + (named ? (*target_names)[t].get<std::string>() : "target " + std::to_string(t)));
    }
  }
  return internal::assemble_pose_set(std::move(ref), std::move(positions), names, repair);
}
} // namespace internal

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
