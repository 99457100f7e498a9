// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_MESH_FILE_READER_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_MESH_FILE_READER_H

#include <CGAL/Deformation_aware_quad_meshing/input_error.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {
namespace internal {

/// The whole of `file` in one block; `where` names it in errors.
inline std::string read_whole_file(const std::string& file, const std::string& where) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Input_error(where + ": cannot be opened");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw Input_error(where + ": cannot be read");
  std::string text(std::size_t(size), '\0');
  in.seekg(0, std::ios::beg);
  in.read(text.data(), std::streamsize(text.size()));
  if (!in) throw Input_error(where + ": cannot be read");
  return text;
}

/// What an OFF or PLY file holds: positions, faces as vertex index lists and
/// (PLY) every scalar face property by name.
///
/// DAQM reads OFF and PLY itself instead of through CGAL::IO because fuzzing
/// (doc/fuzzing.md) found memory errors and undefined behaviour in CGAL 5.5's
/// readers on malformed files: a PLY `property` line before any `element`
/// reads past an empty vector, an OFF face of negative size is cast to an
/// unsigned count, and the Surface_mesh PLY reader reads an uninitialised
/// flag. Here every count is checked against the bytes the file has before
/// anything is allocated, and every error names the file and line.
struct Mesh_file {
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<std::size_t>> faces;
  std::map<std::string, std::vector<double>> face_scalars;
};

/// Whitespace-separated numbers over a text block, counting lines.
class Text_scanner {
public:
  Text_scanner(const char* begin, const char* end, std::string where, std::size_t line = 1)
      : m_p(begin), m_end(end), m_where(std::move(where)), m_line(line), m_next_line(line) {}

  [[noreturn]] void fail(const std::string& why) const {
    throw Input_error(m_where + ": line " + std::to_string(m_line) + ": " + why);
  }
  const char* position() const { return m_p; }

  /// The next line with content (up to `comment`, if not 0); false at the end.
  bool next_line(std::string_view& content, char comment) {
    while (m_p < m_end) {
      const char* eol = static_cast<const char*>(std::memchr(m_p, '\n', std::size_t(m_end - m_p)));
      if (!eol) eol = m_end;
      const char* cut = comment ? static_cast<const char*>(std::memchr(m_p, comment, std::size_t(eol - m_p))) : nullptr;
      content = std::string_view(m_p, std::size_t((cut ? cut : eol) - m_p));
      m_p = eol < m_end ? eol + 1 : m_end;
      m_line = m_next_line++;
      if (content.find_first_not_of(" \t\r\f\v") != std::string_view::npos) return true;
    }
    return false;
  }
  std::size_t next_line_number() const { return m_next_line; }

  /// The next whitespace-separated token of `s` (advanced past it); empty at its end.
  static std::string_view token(std::string_view& s) {
    std::size_t b = 0;
    while (b < s.size() && is_space(s[b])) ++b;
    std::size_t e = b;
    while (e < s.size() && !is_space(s[e])) ++e;
    const std::string_view t = s.substr(b, e - b);
    s.remove_prefix(e);
    return t;
  }
  /// The token as a finite double, or fail naming `what`.
  double real(std::string_view t, const std::string& what) const {
    if (t.empty()) fail("missing " + what);
    if (t[0] == '+') t.remove_prefix(1);
    double x = 0.;
    const std::from_chars_result r = std::from_chars(t.data(), t.data() + t.size(), x);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size()) fail("cannot read " + what + " from '" + std::string(t) + "'");
    if (!std::isfinite(x)) fail(what + " is not finite");
    return x;
  }
  /// `real()` without the message: false where `real()` would fail.
  static bool try_real(std::string_view t, double& x) {
    if (!t.empty() && t[0] == '+') t.remove_prefix(1);
    if (t.empty()) return false;
    const std::from_chars_result r = std::from_chars(t.data(), t.data() + t.size(), x);
    return r.ec == std::errc() && r.ptr == t.data() + t.size() && std::isfinite(x);
  }
  /// `count()` without the message: false where `count()` would fail.
  static bool try_count(std::string_view t, std::uint64_t limit, std::uint64_t& n) {
    if (t.empty()) return false;
    const std::from_chars_result r = std::from_chars(t.data(), t.data() + t.size(), n);
    return r.ec == std::errc() && r.ptr == t.data() + t.size() && n <= limit;
  }
  /// The token as an integer in [0, limit], or fail naming `what`.
  std::uint64_t count(std::string_view t, std::uint64_t limit, const std::string& what) const {
    if (t.empty()) fail("missing " + what);
    std::uint64_t n = 0;
    const std::from_chars_result r = std::from_chars(t.data(), t.data() + t.size(), n);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size())
      fail("cannot read " + what + " from '" + std::string(t) + "' (a non-negative integer)");
    if (n > limit) fail(what + " is " + std::to_string(n) + " (at most " + std::to_string(limit) + " here)");
    return n;
  }

  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

private:
  const char* m_p;
  const char* m_end;
  std::string m_where;
  std::size_t m_line, m_next_line;
};

/// An OFF file (ASCII; OFF, COFF, NOFF, CNOFF, STOFF... headers: extra
/// per-vertex and per-face values are ignored).
inline Mesh_file read_off(const std::string& text, const std::string& where) {
  Text_scanner s(text.data(), text.data() + text.size(), where);
  Mesh_file m;
  std::string_view line;
  if (!s.next_line(line, '#')) throw Input_error(where + ": empty file");
  std::string_view rest = line;
  std::string_view first = Text_scanner::token(rest);
  if (first.size() >= 3 && first.substr(first.size() - 3) == "OFF") {
    if (first.find_first_of("4n") != std::string_view::npos)
      s.fail("'" + std::string(first) + "': only three-dimensional OFF files are read");
    first = Text_scanner::token(rest);  // the counts may follow on the same line
    if (first == "BINARY") s.fail("binary OFF is not read; write it as ASCII OFF, OBJ or PLY");
    if (first.empty()) {
      if (!s.next_line(line, '#')) s.fail("missing the vertex and face counts");
      rest = line;
      first = Text_scanner::token(rest);
    }
  }
  // A vertex takes at least 6 bytes ("0 0 0\n"), a face 8 ("3 0 1 2\n").
  const std::uint64_t vertices = s.count(first, text.size() / 6, "the vertex count");
  const std::uint64_t faces = s.count(Text_scanner::token(rest), text.size() / 8, "the face count");
  m.points.resize(vertices);
  for (auto& p : m.points) {
    if (!s.next_line(line, '#')) s.fail("the file ends after " + std::to_string(&p - m.points.data()) + " of " +
                                        std::to_string(vertices) + " vertices");
    rest = line;
    for (double& x : p) {
      const std::string_view t = Text_scanner::token(rest);
      if (!Text_scanner::try_real(t, x)) x = s.real(t, "a coordinate of vertex " + std::to_string(&p - m.points.data()));
    }
  }
  m.faces.resize(faces);
  for (std::size_t f = 0; f < faces; ++f) {
    if (!s.next_line(line, '#'))
      s.fail("the file ends after " + std::to_string(f) + " of " + std::to_string(faces) + " faces");
    rest = line;
    std::uint64_t n = 0;
    std::string_view t = Text_scanner::token(rest);
    if (!Text_scanner::try_count(t, line.size() / 2, n)) n = s.count(t, line.size() / 2, "the vertex count of face " + std::to_string(f));
    m.faces[f].resize(n);
    for (std::size_t& v : m.faces[f]) {
      std::uint64_t i = 0;
      t = Text_scanner::token(rest);
      if (!Text_scanner::try_count(t, vertices ? vertices - 1 : 0, i))
        i = s.count(t, vertices ? vertices - 1 : 0, "a vertex index of face " + std::to_string(f));
      v = std::size_t(i);
    }
  }
  return m;
}

/// A PLY file, ASCII or binary (either byte order): the `vertex` element's
/// x, y, z, the `face` element's `vertex_indices` (or `vertex_index`) list
/// and its scalar properties; other elements and properties are skipped.
class Ply_reader {
public:
  static Mesh_file read(const std::string& text, const std::string& where) { return Ply_reader(text, where).run(); }

private:
  enum class Type { none, int8, uint8, int16, uint16, int32, uint32, float32, float64 };
  struct Property {
    std::string name;
    Type type = Type::none, count_type = Type::none;  // count_type set: a list
  };
  struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> properties;
  };

  Ply_reader(const std::string& text, const std::string& where)
      : m_text(text), m_where(where), m_header(text.data(), text.data() + text.size(), where) {}

  static Type type_named(std::string_view t) {
    static const std::pair<const char*, Type> names[] = {
        {"char", Type::int8},     {"int8", Type::int8},       {"uchar", Type::uint8},   {"uint8", Type::uint8},
        {"short", Type::int16},   {"int16", Type::int16},     {"ushort", Type::uint16}, {"uint16", Type::uint16},
        {"int", Type::int32},     {"int32", Type::int32},     {"uint", Type::uint32},   {"uint32", Type::uint32},
        {"float", Type::float32}, {"float32", Type::float32}, {"double", Type::float64}, {"float64", Type::float64}};
    for (const auto& [n, type] : names)
      if (t == n) return type;
    return Type::none;
  }
  static std::size_t size_of(Type t) {
    switch (t) {
      case Type::int8: case Type::uint8: return 1;
      case Type::int16: case Type::uint16: return 2;
      case Type::int32: case Type::uint32: case Type::float32: return 4;
      case Type::float64: return 8;
      default: return 0;
    }
  }

  void read_header() {
    std::string_view line, rest;
    if (!m_header.next_line(line, 0) || (rest = line, Text_scanner::token(rest) != "ply")) {
      throw Input_error(m_where + ": not a PLY file (no 'ply' line first)");
    }
    for (;;) {
      if (!m_header.next_line(line, 0)) m_header.fail("the header has no end_header line");
      rest = line;
      const std::string_view key = Text_scanner::token(rest);
      if (key == "end_header") break;
      if (key == "comment" || key == "obj_info") continue;
      if (key == "format") {
        const std::string_view f = Text_scanner::token(rest);
        if (f == "ascii") m_format = Format::ascii;
        else if (f == "binary_little_endian") m_format = Format::little;
        else if (f == "binary_big_endian") m_format = Format::big;
        else m_header.fail("unknown format '" + std::string(f) + "'");
      } else if (key == "element") {
        Element e;
        e.name = std::string(Text_scanner::token(rest));
        if (e.name.empty()) m_header.fail("an element without a name");
        // A second vertex or face element would be read over the first, with
        // counts the index check and the face properties no longer match.
        if ((e.name == "vertex" || e.name == "face") &&
            std::any_of(m_elements.begin(), m_elements.end(), [&](const Element& o) { return o.name == e.name; }))
          m_header.fail("a second " + e.name + " element");
        e.count = m_header.count(Text_scanner::token(rest), m_text.size(), "the count of element " + e.name);
        m_elements.push_back(std::move(e));
      } else if (key == "property") {
        if (m_elements.empty()) m_header.fail("a property before any element");
        Property p;
        std::string_view t = Text_scanner::token(rest);
        if (t == "list") {
          p.count_type = type_named(Text_scanner::token(rest));
          if (p.count_type == Type::none || p.count_type == Type::float32 || p.count_type == Type::float64)
            m_header.fail("a list property needs an integer count type");
          t = Text_scanner::token(rest);
        }
        p.type = type_named(t);
        if (p.type == Type::none) m_header.fail("unknown property type '" + std::string(t) + "'");
        p.name = std::string(Text_scanner::token(rest));
        if (p.name.empty()) m_header.fail("a property without a name");
        m_elements.back().properties.push_back(std::move(p));
      } else {
        m_header.fail("unknown header line '" + std::string(key) + "'");
      }
    }
    if (m_format == Format::none) m_header.fail("the header has no format line");
    m_data = m_header.position();
  }

  // What is being read, spelt out only for an error message (building the
  // words for every value took most of the time of a binary pose file).
  struct Item {
    const Element* element = nullptr;
    const Property* property = nullptr;
    std::uint64_t index = 0;
    const char* part = "";  // "", "the length of ", "a vertex index of "
    std::string str() const {
      if (std::string(part) == "a vertex index of ") return "a vertex index of face " + std::to_string(index);
      return std::string(part) + "property " + property->name + " of " + element->name + " " + std::to_string(index);
    }
  };

  // The value at the cursor (binary) or the next token (ASCII), as a double.
  double value(Type t, Text_scanner& ascii, std::string_view& line, const Item& item) {
    if (m_format == Format::ascii) {
      std::string_view token = Text_scanner::token(line);
      while (token.empty()) {
        if (!ascii.next_line(line, 0)) ascii.fail("the file ends before " + item.str());
        token = Text_scanner::token(line);
      }
      double x;
      if (ascii.try_real(token, x)) return x;
      return ascii.real(token, item.str());
    }
    const std::size_t n = size_of(t);
    const char* end = m_text.data() + m_text.size();
    if (std::size_t(end - m_data) < n)
      throw Input_error(m_where + ": the file ends before " + item.str() + " (binary data cut short)");
    unsigned char b[8];
    std::memcpy(b, m_data, n);
    m_data += n;
    const bool swap = (m_format == Format::big) != big_endian_machine();
    if (swap) std::reverse(b, b + n);
    switch (t) {
      case Type::int8: { std::int8_t v; std::memcpy(&v, b, 1); return v; }
      case Type::uint8: return b[0];
      case Type::int16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
      case Type::uint16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
      case Type::int32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
      case Type::uint32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
      case Type::float32: {
        float v; std::memcpy(&v, b, 4);
        if (!std::isfinite(v)) throw Input_error(m_where + ": " + item.str() + " is not finite");
        return v;
      }
      default: {
        double v; std::memcpy(&v, b, 8);
        if (!std::isfinite(v)) throw Input_error(m_where + ": " + item.str() + " is not finite");
        return v;
      }
    }
  }
  static bool big_endian_machine() {
    const std::uint16_t one = 1;
    unsigned char first;
    std::memcpy(&first, &one, 1);
    return first == 0;
  }
  // In ASCII the line is known; in binary data only the item (in `why`).
  [[noreturn]] void fail_data(const Text_scanner& ascii, const std::string& why) const {
    if (m_format == Format::ascii) ascii.fail(why);
    throw Input_error(m_where + ": " + why);
  }
  std::uint64_t whole(double x, std::uint64_t limit, const Text_scanner& ascii, const Item& item) const {
    if (!(x >= 0. && x <= double(limit) && x == std::floor(x)))
      fail_data(ascii, item.str() + " is " + std::to_string(x) + " (an integer from 0 to " + std::to_string(limit) + " is needed)");
    return std::uint64_t(x);
  }

  Mesh_file run() {
    read_header();
    Mesh_file m;
    const char* end = m_text.data() + m_text.size();
    Text_scanner data(m_data, end, m_where, m_header.next_line_number());
    std::string_view line;
    const std::uint64_t bytes_left = std::uint64_t(end - m_data);
    const std::size_t vertex_count = [&] {
      for (const Element& e : m_elements) if (e.name == "vertex") return std::size_t(e.count);
      return std::size_t(0);
    }();
    for (const Element& e : m_elements) {
      // An instance takes at least one byte per property (two in ASCII): the
      // counts cannot ask for more memory than the file could describe.
      const std::uint64_t least = std::max<std::uint64_t>(1, e.properties.size()) * (m_format == Format::ascii ? 2 : 1);
      if (e.count > bytes_left / least)
        fail_data(data, "element " + e.name + " announces " + std::to_string(e.count) + " items, more than the " +
                  std::to_string(bytes_left) + " bytes of data can hold");
      const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
      int xyz[3] = {-1, -1, -1};
      if (is_vertex) {
        for (std::size_t k = 0; k < e.properties.size(); ++k)
          for (int c = 0; c < 3; ++c)
            if (e.properties[k].name == std::string(1, char('x' + c)) && e.properties[k].count_type == Type::none)
              xyz[c] = int(k);
        if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) fail_data(data, "the vertex element lacks an x, y or z property");
        m.points.assign(e.count, {0., 0., 0.});
      }
      std::size_t index_list = e.properties.size();  // the face's vertex index list
      if (is_face) {
        m.faces.resize(e.count);
        for (std::size_t k = e.properties.size(); k-- > 0;) {
          const Property& p = e.properties[k];
          if (p.count_type == Type::none) m.face_scalars[p.name].resize(e.count);
          else if (p.name == "vertex_indices" || p.name == "vertex_index") index_list = k;
        }
        if (index_list == e.properties.size()) fail_data(data, "the face element lacks a vertex_indices list");
      }
      // Where each scalar goes, found once per element rather than per item.
      std::vector<std::vector<double>*> scalar_of(e.properties.size(), nullptr);
      if (is_face)
        for (std::size_t k = 0; k < e.properties.size(); ++k)
          if (e.properties[k].count_type == Type::none) scalar_of[k] = &m.face_scalars[e.properties[k].name];
      for (std::uint64_t i = 0; i < e.count; ++i) {
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
          const Property& p = e.properties[k];
          Item item{&e, &p, i, ""};
          if (p.count_type == Type::none) {
            const double x = value(p.type, data, line, item);
            if (is_vertex)
              for (int c = 0; c < 3; ++c) if (xyz[c] == int(k)) m.points[i][c] = x;
            if (is_face) (*scalar_of[k])[i] = x;
            continue;
          }
          const Item length{&e, &p, i, "the length of "};
          const std::uint64_t n = whole(value(p.count_type, data, line, item), bytes_left, data, length);
          const bool indices = is_face && k == index_list;
          if (indices) m.faces[i].resize(n);
          const Item index{&e, &p, i, "a vertex index of "};
          for (std::uint64_t j = 0; j < n; ++j) {
            const double x = value(p.type, data, line, item);
            if (indices) m.faces[i][j] = std::size_t(whole(x, vertex_count ? vertex_count - 1 : 0, data, index));
          }
        }
      }
    }
    return m;
  }

  enum class Format { none, ascii, little, big };
  const std::string& m_text;
  std::string m_where;
  Text_scanner m_header;
  std::vector<Element> m_elements;
  Format m_format = Format::none;
  const char* m_data = nullptr;
};

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
