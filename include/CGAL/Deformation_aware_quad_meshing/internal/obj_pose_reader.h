// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_OBJ_POSE_READER_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_OBJ_POSE_READER_H

#include <CGAL/Deformation_aware_quad_meshing/input_error.h>
#include <CGAL/Deformation_aware_quad_meshing/internal/mesh_file_reader.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {
namespace internal {

/// The vertex positions of a pose after pose 0 from an OBJ file, with its
/// faces checked against the reference's as they are read. A pose only
/// adds positions: parsing its text into a polygon soup through streams (as
/// for pose 0) ran at about 11 MB/s, and the face lists were then compared
/// as a whole. Here the file is read in one block and numbers go through
/// std::from_chars, which rounds as the stream readers do.
///
/// `vertices` is the reference's vertex count and `faces` its faces; `where`
/// names the pose and file in errors, which also give the line, and
/// `reference` the reference's file. Reads `v` and `f` lines (the first index of
/// each `f` corner, negative indices counted back); other lines are skipped.
class Obj_pose_reader {
public:
  template <typename Point>
  static void read(const std::string& file, std::size_t vertices, const std::vector<std::vector<std::size_t>>& faces,
                   const std::string& where, const std::string& reference, std::vector<Point>& points) {
    const std::string text = read_whole_file(file, where);
    points.clear();
    points.reserve(vertices);
    std::size_t f = 0, line = 1;
    std::size_t corner[3];
    const char* p = text.data();
    const char* const end = p + text.size();
    auto fail = [&](const std::string& why) { throw Input_error(where + ": line " + std::to_string(line) + ": " + why); };
    while (p < end) {
      const char* eol = static_cast<const char*>(std::memchr(p, '\n', std::size_t(end - p)));
      if (!eol) eol = end;
      const char* s = skip_blank(p, eol);
      if (s + 1 < eol && s[0] == 'v' && is_blank(s[1])) {
        double c[3];
        s += 1;
        for (double& x : c) {
          s = skip_blank(s, eol);
          if (s < eol && *s == '+') ++s;
          const std::from_chars_result r = std::from_chars(s, eol, x);
          if (r.ec != std::errc() || s == eol) fail("cannot read three vertex coordinates");
          s = r.ptr;
        }
        if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]))
          fail("vertex " + std::to_string(points.size()) + " has a non-finite coordinate");
        points.emplace_back(c[0], c[1], c[2]);
      } else if (s + 1 < eol && s[0] == 'f' && is_blank(s[1])) {
        s += 1;
        std::size_t n = 0;
        for (;;) {
          s = skip_blank(s, eol);
          if (s == eol) break;
          long long index = 0;
          const std::from_chars_result r = std::from_chars(s, eol, index);
          if (r.ec != std::errc()) fail("cannot read the vertex indices of face " + std::to_string(f));
          s = r.ptr;
          while (s < eol && !is_blank(*s)) ++s;  // texture and normal indices
          const long long v = index > 0 ? index - 1 : index < 0 ? (long long)points.size() + index : -1;
          if (v < 0) fail("face " + std::to_string(f) + " has the vertex index " + std::to_string(index));
          if (n < 3) corner[n] = std::size_t(v);
          ++n;
        }
        if (f >= faces.size()) fail("more faces than the reference (" + reference + ") has, " + std::to_string(faces.size()));
        const std::vector<std::size_t>& t = faces[f];
        if (n != 3 || corner[0] != t[0] || corner[1] != t[1] || corner[2] != t[2]) {
          std::ostringstream m;
          m << "face " << f << " is (";
          for (std::size_t k = 0; k < std::min<std::size_t>(n, 3); ++k) m << (k ? " " : "") << corner[k];
          if (n > 3) m << " ...";
          m << ") but in the reference it is (" << t[0] << ' ' << t[1] << ' ' << t[2]
            << "): poses must share the reference's face list";
          fail(m.str());
        }
        ++f;
      }
      p = eol + 1;
      ++line;
    }
    if (points.size() != vertices)
      throw Input_error(where + ": " + std::to_string(points.size()) + " vertices, but the reference (" + reference +
                        ") has " + std::to_string(vertices));
    if (f != faces.size())
      throw Input_error(where + ": " + std::to_string(f) + " faces, but the reference (" + reference + ") has " +
                        std::to_string(faces.size()));
  }

private:
  static bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }
  static const char* skip_blank(const char* s, const char* end) {
    while (s < end && is_blank(*s)) ++s;
    return s;
  }
};

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
