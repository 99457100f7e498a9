// Static quad remeshers a user would compare with, run as external programs
// named by environment variables: INSTANT_MESHES (Instant Meshes' binary),
// QUADRIFLOW (QuadriFlow's, or benchmark/quadriflow_blender.sh, which runs
// the QuadriFlow bundled in Debian's Blender). Neither is a Debian package.
#ifndef DAQM_BENCHMARK_PEER_REMESHER_H
#define DAQM_BENCHMARK_PEER_REMESHER_H

#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

namespace daqm_bench {

struct Peer_remesher {
  const char* env;         // environment variable naming the program
  const char* name;
  const char* input_flag;  // before the input file ("" = positional)
};

inline const std::array<Peer_remesher, 2> peer_remeshers = {{
    {"INSTANT_MESHES", "Instant Meshes", ""},
    {"QUADRIFLOW", "QuadriFlow", "-i"},
}};

inline bool peer_available(const Peer_remesher& p) { return std::getenv(p.env) != nullptr; }

/// Remeshes `mesh` (as written to `work`/peer_in.obj) with the peer into
/// `out` at `faces` faces within `tolerance`: the peers' face-count targets are
/// approximate (QuadriFlow gives up to 16 % fewer), so the request is rescaled
/// and the program re-run, up to four runs, keeping the closest result.
/// `seconds` is the time of the kept run as the program reports it in
/// OUT.obj.seconds (quadriflow_blender.sh does, without Blender's start-up),
/// else its wall time. False (with a message) when the program is not set or fails.
template <typename Point>
bool run_peer_remesher(const Peer_remesher& p, const CGAL::Surface_mesh<Point>& mesh, double faces, double tolerance,
                       const std::filesystem::path& work, CGAL::Surface_mesh<Point>& out, double& seconds) {
  const char* binary = std::getenv(p.env);
  if (!binary) return false;
  const std::string in = (work / "peer_in.obj").string(), result = (work / (std::string(p.env) + ".obj")).string();
  CGAL::IO::write_polygon_mesh(in, mesh, CGAL::parameters::stream_precision(17));
  double request = faces, best_error = std::numeric_limits<double>::infinity();
  for (int run = 0; run < 4 && best_error > tolerance; ++run) {
    std::filesystem::remove(result + ".seconds");
    const std::string cmd = std::string(binary) + " -o " + result + " -f " + std::to_string(long(request)) + " " +
                            p.input_flag + " " + in + " > /dev/null 2>&1";
    const auto t0 = std::chrono::steady_clock::now();
    const int status = std::system(cmd.c_str());
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CGAL::Surface_mesh<Point> m;
    if (status != 0 || !CGAL::IO::read_polygon_mesh(result, m) || m.is_empty()) {
      std::fprintf(stderr, "%s (%s) failed on %s\n", p.name, binary, in.c_str());
      return false;
    }
    std::ifstream reported(result + ".seconds");
    double own = 0.;
    if (reported >> own && own > 0.) s = own;
    const double count = double(m.number_of_faces()), error = std::abs(count - faces) / faces;
    if (error < best_error) {
      best_error = error;
      out = std::move(m);
      seconds = s;
    }
    request *= faces / count;
  }
  return true;
}

} // namespace daqm_bench

#endif
