// Pose set input: every bad input gets a clear error or the documented handling.
#include "test_meshes.h"

#include "../fuzz/harnesses.h"

#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/Deformation_aware_quad_meshing/gltf_io.h>

#include <cstring>
#include <fstream>
#include <map>
#include <random>

using namespace daqm_test;

namespace {

namespace fs = std::filesystem;

struct Temp_dir {
  fs::path path;
  explicit Temp_dir(const std::string& name) : path(fs::temp_directory_path() / ("daqm_test_" + name)) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Temp_dir() { fs::remove_all(path); }
  std::string file(const std::string& name, const std::string& content) const {
    const std::string f = (path / name).string();
    std::ofstream(f) << content;
    return f;
  }
};

// Two triangles sharing an edge, a unit square.
const char* square = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";

std::string error_of(const std::vector<std::string>& files) {
  try {
    DAQM::read_pose_set(files);
  } catch (const DAQM::Input_error& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(PoseInput, ReadsFilesFoldersAndLists) {
  Temp_dir dir("read");
  fs::create_directories(dir.path / "set");
  const std::string b = dir.file("set/0001.obj", "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n");
  const std::string a = dir.file("set/0000.obj", square);
  const Poses from_folder = DAQM::read_pose_set({(dir.path / "set").string()});
  ASSERT_EQ(from_folder.number_of_poses(), 2u);
  EXPECT_EQ(from_folder.pose_name(0), a);  // sorted by name
  EXPECT_EQ(from_folder.positions(1)[1].x(), 2.);
  dir.file("list.txt", "# poses\nset/0001.obj\n\nset/0000.obj\n");
  const Poses from_list = DAQM::read_pose_set({(dir.path / "list.txt").string()});
  EXPECT_EQ(from_list.pose_name(0), (dir.path / "set/0001.obj").string());
  EXPECT_EQ(from_list.reference_mesh().number_of_faces(), 2u);
  // PLY and OFF through DAQM's own readers (mesh_file_reader.h).
  const std::string off = dir.file("p.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n");
  EXPECT_EQ(DAQM::read_pose_set({off, a}).number_of_poses(), 2u);
}

TEST(PoseInput, ErrorsNameTheFilePoseFaceOrVertex) {
  Temp_dir dir("errors");
  const std::string ref = dir.file("ref.obj", square);
  std::string e = error_of({ref, (dir.path / "missing.obj").string()});
  EXPECT_NE(e.find("pose 1"), std::string::npos) << e;
  EXPECT_NE(e.find("missing.obj"), std::string::npos) << e;
  EXPECT_NE(e.find("not found"), std::string::npos) << e;

  e = error_of({dir.file("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n")});
  EXPECT_NE(e.find("face 0 has 4 vertices"), std::string::npos) << e;
  EXPECT_NE(e.find("triangulate"), std::string::npos) << e;

  e = error_of({ref, dir.file("nan.obj", "v 0 0 0\nv 1 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n")});
  EXPECT_NE(e.find("pose 1"), std::string::npos) << e;
  EXPECT_NE(e.find("line 3"), std::string::npos) << e;
  EXPECT_NE(e.find("non-finite"), std::string::npos) << e;
  {  // Binary PLY carries NaN through the reader: caught by the vertex check.
    Mesh m = make_plane(1);
    m.point(Vertex(2)) = Point(1., std::nan(""), 0.);
    const std::string ply = (dir.path / "nan.ply").string();
    std::ofstream out(ply, std::ios::binary);
    CGAL::IO::set_binary_mode(out);
    CGAL::IO::write_PLY(out, m);
    out.close();
    e = error_of({ply});
    EXPECT_NE(e.find("reference pose 0"), std::string::npos) << e;
    EXPECT_NE(e.find("property y of vertex 2 is not finite"), std::string::npos) << e;
  }
  {
    Poses p(make_plane(1));
    std::vector<Point> bad = p.positions(0);
    bad[3] = Point(std::numeric_limits<double>::infinity(), 0., 0.);
    try {
      p.add_pose(bad, "programmatic pose");
      ADD_FAILURE() << "accepted an infinite coordinate";
    } catch (const DAQM::Input_error& x) {
      EXPECT_NE(std::string(x.what()).find("programmatic pose: vertex 3"), std::string::npos) << x.what();
    }
  }

  e = error_of({ref, dir.file("count.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 5 5 5\nf 1 2 3\nf 1 3 4\n")});
  EXPECT_NE(e.find("5 vertices"), std::string::npos) << e;
  EXPECT_NE(e.find("ref.obj"), std::string::npos) << e;

  e = error_of({ref, dir.file("faces.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 4 3\n")});
  EXPECT_NE(e.find("face 1 is (0 3 2)"), std::string::npos) << e;

  e = error_of({dir.file("nonmanifold.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n")});
  EXPECT_NE(e.find("face 2"), std::string::npos) << e;
  EXPECT_NE(e.find("non-manifold"), std::string::npos) << e;

  e = error_of({dir.file("garbage.obj", "this is not a mesh\n")});
  EXPECT_NE(e.find("garbage.obj"), std::string::npos) << e;

  e = error_of({dir.file("bad.xyz", "1 2 3\n")});
  EXPECT_NE(e.find("bad.xyz"), std::string::npos) << e;

  e = error_of({dir.file("range.obj", "v 0 0 0\nv 1 0 0\nf 1 2 7\n")});
  EXPECT_FALSE(e.empty());

  fs::create_directories(dir.path / "empty");
  e = error_of({(dir.path / "empty").string()});
  EXPECT_NE(e.find("contains no"), std::string::npos) << e;
}

TEST(PoseInput, ObjPosesAfterPoseZeroReadAsCgalReadsThem) {
  // Later OBJ poses go through Obj_pose_reader: the same positions, to the
  // bit, as CGAL's reader on every file of the shared sets (skipped without them).
  std::size_t files = 0;
  const std::string data = shared_data_dir();
  for (const std::string& set : data.empty() ? std::vector<std::string>() : shared_sets_present(data)) {
    const std::vector<std::string> names = DAQM::expand_pose_arguments({data + "/" + set});
    const auto ref = DAQM::internal::read_soup<Point>(names[0], "reference");
    for (std::size_t i = 1; i < names.size(); ++i) {
      if (fs::path(names[i]).extension() != ".obj") continue;
      const std::vector<Point> fast = DAQM::internal::read_pose_positions(names[i], ref, names[0], "pose");
      const auto slow = DAQM::internal::read_soup<Point>(names[i], "pose");
      ASSERT_EQ(fast.size(), slow.points.size()) << names[i];
      for (std::size_t v = 0; v < fast.size(); ++v) ASSERT_EQ(fast[v], slow.points[v]) << names[i] << " vertex " << v;
      ++files;
    }
  }
  if (files == 0) GTEST_SKIP() << "no shared OBJ poses found";
  // Forms the reader takes: CRLF, a '+', slashed corners, negative indices,
  // comments and other records.
  Temp_dir dir("obj_forms");
  const std::string ref = dir.file("ref.obj", square);
  const Poses p = DAQM::read_pose_set(
      {ref, dir.file("forms.obj", "# pose\r\no arm\r\nv 0 0 0\r\nv +2 0 0\r\nvt 0 0\r\nvn 0 0 1\r\nv 2 1 0\r\nv 0 1e0 0\r\n"
                                  "f 1/1/1 2/1/1 3/1/1\r\nf -4//1 -2//1 -1//1\r\n")});
  EXPECT_EQ(p.positions(1)[1], Point(2, 0, 0));
  EXPECT_EQ(p.positions(1)[3], Point(0, 1, 0));
}

TEST(PoseInput, ObjPoseErrorsNameTheLineAndTheFirstBadPose) {
  Temp_dir dir("obj_errors");
  const std::string ref = dir.file("ref.obj", square);
  std::string e = error_of({ref, dir.file("short.obj", "v 0 0 0\nv 1 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n")});
  EXPECT_NE(e.find("pose 1 (" + (dir.path / "short.obj").string() + "): line 2: cannot read three vertex coordinates"), std::string::npos) << e;
  e = error_of({ref, dir.file("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n")});
  EXPECT_NE(e.find("line 5: face 0 is (0 1 2 ...) but in the reference it is (0 1 2)"), std::string::npos) << e;
  e = error_of({ref, dir.file("more.obj", std::string(square) + "f 1 2 4\n")});
  EXPECT_NE(e.find("line 7: more faces than the reference (" + ref + ") has, 2"), std::string::npos) << e;
  e = error_of({ref, dir.file("fewer.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\n")});
  EXPECT_NE(e.find("1 faces, but the reference (" + ref + ") has 2"), std::string::npos) << e;
  e = error_of({ref, dir.file("zero.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 0 2 3\nf 1 3 4\n")});
  EXPECT_NE(e.find("line 5: face 0 has the vertex index 0"), std::string::npos) << e;
  // Poses are read in parallel; of two bad ones, the first is reported, with any thread count.
  const std::string good = dir.file("good.obj", square), bad2 = dir.file("bad2.obj", "v 0 0 0\n"),
                    bad3 = dir.file("bad3.obj", "nonsense\n");
  for (int threads : {1, 2}) {
    try {
      DAQM::read_pose_set({ref, good, bad2, bad3}, threads);
      ADD_FAILURE() << "accepted bad poses";
    } catch (const DAQM::Input_error& x) {
      EXPECT_NE(std::string(x.what()).find("pose 2 (" + bad2 + ")"), std::string::npos) << x.what();
    }
  }
  // A reference that is no oriented mesh is reported before a bad later pose.
  const char* twisted = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n";
  const std::string bad_ref = dir.file("twisted.obj", twisted), same = dir.file("same.obj", twisted);
  for (int threads : {1, 2}) {
    try {
      DAQM::read_pose_set({bad_ref, same, bad3}, threads);
      ADD_FAILURE() << "accepted a bad reference";
    } catch (const DAQM::Input_error& x) {
      EXPECT_NE(std::string(x.what()).find("pose 0 (" + bad_ref + ")"), std::string::npos) << x.what();
    }
  }
}

TEST(PoseInput, DegenerateReferenceFaceTakesItsNeighboursMetric) {
  Mesh mesh = make_plane(4);
  Poses poses(mesh);
  poses.add_pose(deformed(mesh, [](const Eigen::Vector3d& x) { return Eigen::Vector3d(2. * x.x(), x.y(), 0.); }), "s");
  // Vertex 1 = (0.25, 0) moved onto the diagonal from vertex 0 (0, 0) to vertex 6 (0.25, 0.25):
  // face (0, 1, 6) has zero area in pose 0, its neighbours stay valid.
  Mesh degenerate = mesh;
  degenerate.point(Vertex(1)) = Point(0.125, 0.125, 0.);
  Poses dposes(degenerate);
  dposes.add_pose(poses.positions(1), "s");
  Face_maps maps(degenerate);
  DAQM::Exact_maximum_combiner c;
  const auto r = DAQM::compute_deformation_metric(degenerate, dposes, DAQM::Euclidean_metric(), c, DAQM::No_guidance(),
                                                  maps.metric, maps.guidance);
  EXPECT_EQ(r.pose_faces[0].degenerate_reference, 1u);
  EXPECT_EQ(r.filled_faces, 1u);
  for (Face f : degenerate.faces()) {
    ASSERT_TRUE(maps.metric[f].allFinite());
    EXPECT_GT(maps.metric[f].trace(), 0.);
  }
}

TEST(PoseInput, FlippedAndDegeneratePoseFacesAreSkippedAndCounted) {
  Mesh mesh = make_plane(4);
  Poses poses(mesh);
  std::vector<Point> fold = poses.positions(0);
  // Interior vertex 6 = (0.25, 0.25) pushed across its neighbours: the faces around it fold over.
  fold[6] = Point(-0.3, -0.3, 0.);
  std::vector<Point> collapse = poses.positions(0);
  collapse[24] = collapse[18];  // corner (1,1) onto (0.75, 0.75): its two faces become degenerate lines/points
  poses.add_pose(fold, "fold");
  poses.add_pose(collapse, "collapse");
  Face_maps maps(mesh);
  DAQM::Average_combiner avg;
  const auto r = DAQM::compute_deformation_metric(mesh, poses, DAQM::Euclidean_metric(), avg, DAQM::No_guidance(),
                                                  maps.metric, maps.guidance);
  EXPECT_GT(r.pose_faces[1].flipped, 0u);
  EXPECT_EQ(r.pose_faces[1].degenerate, 0u);
  EXPECT_GT(r.pose_faces[2].degenerate, 0u);
  EXPECT_EQ(r.skipped_contributions, r.pose_faces[1].flipped + r.pose_faces[2].degenerate);
  // A face skipped in both extra poses averages pose 0 alone: the identity.
  auto status = mesh.add_property_map<Face, DAQM::Face_pose_status>("f:st").first;
  auto J = mesh.add_property_map<Face, Eigen::Matrix2d>("f:J").first;
  DAQM::face_jacobians(mesh, poses.pose_point_map(1), J, status);
  std::size_t checked = 0;
  for (Face f : mesh.faces()) {
    ASSERT_TRUE(maps.metric[f].allFinite());
    if (status[f] != DAQM::Face_pose_status::flipped) continue;
    EXPECT_EQ(J[f], Eigen::Matrix2d::Zero());
    ++checked;
  }
  EXPECT_EQ(checked, r.pose_faces[1].flipped);
}

TEST(PoseInput, FileSequenceStreamsTheSameMetricAsTheInMemorySet) {
  Temp_dir dir("stream");
  const Poses arm = DAQM::make_arm_poses(4);
  DAQM::write_pose_set(arm, dir.path.string());
  Poses loaded = DAQM::read_pose_set({dir.path.string()});
  DAQM::Pose_file_sequence<> sequence({dir.path.string()});
  ASSERT_EQ(sequence.number_of_poses(), 4u);
  Mesh& m1 = loaded.reference_mesh();
  Mesh& m2 = sequence.reference_mesh();
  Face_maps a(m1), b(m2);
  DAQM::Exact_maximum_combiner c1, c2;
  DAQM::compute_deformation_metric(m1, loaded, DAQM::Euclidean_metric(), c1, DAQM::Stretch_guidance(), a.metric, a.guidance);
  DAQM::compute_deformation_metric(m2, sequence, DAQM::Euclidean_metric(), c2, DAQM::Stretch_guidance(), b.metric, b.guidance,
                                   DAQM::parameters::pullback_cache_bytes(0.));  // force re-reading in every pass
  for (Face f : m1.faces()) ASSERT_EQ(a.metric[f], b.metric[f]);
  // A pose file that changed connectivity is reported when it is streamed.
  dir.file("0002.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  DAQM::Pose_file_sequence<> broken({dir.path.string()});
  DAQM::Average_combiner avg;
  Face_maps c(broken.reference_mesh());
  try {
    DAQM::compute_deformation_metric(broken.reference_mesh(), broken, DAQM::Euclidean_metric(), avg, DAQM::No_guidance(),
                                     c.metric, c.guidance);
    ADD_FAILURE() << "accepted a pose with another vertex count";
  } catch (const DAQM::Input_error& e) {
    EXPECT_NE(std::string(e.what()).find("pose 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("0002.obj"), std::string::npos) << e.what();
  }
}

namespace {

// Faces as vertex triples turned to start at their smallest vertex, sorted.
std::vector<std::array<std::size_t, 3>> canonical(std::vector<std::array<std::size_t, 3>> faces) {
  for (auto& f : faces) std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
  std::sort(faces.begin(), faces.end());
  return faces;
}

} // namespace

TEST(PoseRepair, EveryKindOfDirtIsUndoneAlikeInEveryPose) {
  Temp_dir dir("repair");
  const Poses arm = DAQM::make_arm_poses(3);
  const Dirty_pose_files files = write_dirty_pose_files(arm, dir.path.string());
  const std::size_t n = arm.reference_mesh().number_of_vertices(), touch = files.touch, far = files.far;
  const std::vector<std::string>& clean_files = files.clean, &dirty_files = files.dirty;
  // Without the repair: refused, and the message says what would help.
  EXPECT_NE(error_of(dirty_files).find("--repair"), std::string::npos) << error_of(dirty_files);

  DAQM::Pose_repair_report report;
  const Poses repaired = DAQM::read_pose_set(dirty_files, 2, &report);
  EXPECT_EQ(report.merged_vertices, 2u);  // the duplicate, and the copy's `far` onto `touch`
  EXPECT_EQ(report.degenerate_faces, 1u);
  EXPECT_EQ(report.duplicate_faces, 1u);
  EXPECT_EQ(report.reoriented_faces, 1u);
  EXPECT_EQ(report.split_vertices, 1u);  // the pinch
  EXPECT_EQ(report.unreferenced_vertices, 1u);
  EXPECT_TRUE(report.changed());
  EXPECT_NE(report.summary().find("1 face reoriented"), std::string::npos) << report.summary();

  // The repaired set is the clean one, renumbered: the same vertices in every
  // pose (matched by their positions in all poses) and the same oriented faces.
  const Poses clean = DAQM::read_pose_set(clean_files);
  ASSERT_EQ(repaired.reference_mesh().number_of_vertices(), clean.reference_mesh().number_of_vertices());
  ASSERT_EQ(repaired.reference_mesh().number_of_faces(), clean.reference_mesh().number_of_faces());
  auto key = [](const Poses& s, std::size_t v) {
    std::vector<double> k;
    for (std::size_t i = 0; i < s.number_of_poses(); ++i)
      for (int c = 0; c < 3; ++c) k.push_back(s.positions(i)[v][c]);
    return k;
  };
  std::map<std::vector<double>, std::size_t> clean_vertex;
  for (std::size_t v = 0; v < clean.reference_mesh().number_of_vertices(); ++v) clean_vertex.emplace(key(clean, v), v);
  // Two clean vertices share their positions in every pose (where the copy touches): either may match.
  std::vector<std::size_t> to_clean(repaired.reference_mesh().number_of_vertices());
  std::vector<char> taken(to_clean.size(), 0);
  for (std::size_t v = 0; v < to_clean.size(); ++v) {
    const auto it = clean_vertex.find(key(repaired, v));
    ASSERT_NE(it, clean_vertex.end()) << "repaired vertex " << v << " is no clean vertex";
    to_clean[v] = it->second == touch && taken[touch] ? far + n : it->second;
    taken[to_clean[v]] = 1;
  }
  std::vector<std::array<std::size_t, 3>> mapped;
  for (auto f : face_list(repaired.reference_mesh())) mapped.push_back({to_clean[f[0]], to_clean[f[1]], to_clean[f[2]]});
  std::vector<std::array<std::size_t, 3>> clean_mapped = face_list(clean.reference_mesh());
  // Where the two pieces touch, which piece got the copy is the repair's choice: compare with it either way.
  auto swapped = clean_mapped;
  for (auto& f : swapped)
    for (std::size_t& v : f) v = v == touch ? far + n : v == far + n ? touch : v;
  EXPECT_TRUE(canonical(mapped) == canonical(clean_mapped) || canonical(mapped) == canonical(swapped));

  // Streamed, the same repair.
  DAQM::Pose_repair_report streamed_report;
  DAQM::Pose_file_sequence<> sequence(dirty_files, &streamed_report);
  EXPECT_EQ(streamed_report.summary(), report.summary());
  EXPECT_EQ(face_list(sequence.reference_mesh()), face_list(repaired.reference_mesh()));
  for (std::size_t i = 0; i < repaired.number_of_poses(); ++i)
    sequence.visit_pose(i, [&](const auto& map) {
      for (Vertex v : repaired.reference_mesh().vertices()) ASSERT_EQ(get(map, v), repaired.positions(i)[std::size_t(v)]);
    });
}

TEST(PoseRepair, VerticesCoincidentOnlyInPoseZeroStayApart) {
  // The mouth's lips are separate vertices at one point in pose 0 that part
  // later: merging them (as a one-pose repair would) would sew the mouth shut.
  Temp_dir dir("repair_mouth");
  const Poses mouth = DAQM::make_mouth_poses(3);
  DAQM::write_pose_set(mouth, dir.path.string());
  DAQM::Pose_repair_report report;
  const Poses repaired = DAQM::read_pose_set({dir.path.string()}, 0, &report);
  EXPECT_GT(report.coincident_kept_apart, 0u);
  EXPECT_FALSE(report.changed()) << report.summary();
  EXPECT_EQ(repaired.reference_mesh().number_of_vertices(), mouth.reference_mesh().number_of_vertices());
  EXPECT_EQ(face_list(repaired.reference_mesh()), face_list(mouth.reference_mesh()));
  // Pose 0 alone has nothing to tell them apart: they are merged.
  DAQM::Pose_repair_report one;
  DAQM::read_pose_set({(dir.path / DAQM::pose_file_name(0, 3, ".obj")).string()}, 0, &one);
  EXPECT_GT(one.merged_vertices, 0u);
  EXPECT_LE(one.merged_vertices, report.coincident_kept_apart);
}

namespace {

// A mesh with coordinates that need all 17 digits and vertices out of order.
Mesh irregular_mesh() {
  Mesh m = make_sphere(1., 2);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-1e-3, 1e-3);
  for (Vertex v : m.vertices()) m.point(v) = Point(m.point(v).x() + jitter(rng), m.point(v).y() / 3., m.point(v).z() + 1e5);
  return m;
}

void expect_soup_is_mesh(const DAQM::internal::Polygon_soup<Point>& soup, const Mesh& m, const std::string& what) {
  ASSERT_EQ(soup.points.size(), m.number_of_vertices()) << what;
  for (Vertex v : m.vertices()) ASSERT_EQ(soup.points[std::size_t(v)], m.point(v)) << what << " vertex " << v;
  ASSERT_EQ(soup.faces.size(), m.number_of_faces()) << what;
  for (Face f : m.faces()) {
    std::vector<std::size_t> corners;
    for (Vertex v : vertices_around_face(m.halfedge(f), m)) corners.push_back(std::size_t(v));
    ASSERT_EQ(soup.faces[std::size_t(f)], corners) << what << " face " << f;
  }
}

} // namespace

TEST(PoseInput, OffAndPlyFilesReadBackWhatCgalWritesBitForBit) {
  Temp_dir dir("mesh_files");
  const Mesh m = irregular_mesh();
  const std::string off = (dir.path / "m.off").string(), ascii = (dir.path / "a.ply").string(),
                    binary = (dir.path / "b.ply").string();
  ASSERT_TRUE(CGAL::IO::write_OFF(off, m, CGAL::parameters::stream_precision(17)));
  ASSERT_TRUE(CGAL::IO::write_PLY(ascii, m, CGAL::parameters::stream_precision(17).use_binary_mode(false)));
  ASSERT_TRUE(CGAL::IO::write_PLY(binary, m, CGAL::parameters::use_binary_mode(true)));
  for (const std::string& file : {off, ascii, binary}) expect_soup_is_mesh(DAQM::internal::read_soup<Point>(file, "pose"), m, file);

  // Big-endian binary, float coordinates and a uchar/uint index list, with an
  // element the reader skips (a list of its own) between vertices and faces.
  std::string big = "ply\nformat binary_big_endian 1.0\ncomment made by hand\nelement vertex 3\nproperty float x\n"
                    "property float y\nproperty float z\nelement edge 1\nproperty list uchar int ends\n"
                    "element face 1\nproperty list uchar uint vertex_indices\nproperty double quality\nend_header\n";
  auto put = [&big](const void* value, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(value);
    for (std::size_t k = n; k-- > 0;) big.push_back(char(b[k]));  // this machine is little-endian
  };
  for (float x : {0.f, 0.f, 0.f, 1.5f, 0.f, 0.f, 0.f, 2.25f, -1.f}) put(&x, 4);
  const unsigned char two = 2, three = 3;
  put(&two, 1);
  for (std::int32_t i : {0, 1}) put(&i, 4);
  put(&three, 1);
  for (std::uint32_t i : {0u, 1u, 2u}) put(&i, 4);
  const double quality = 0.75;
  put(&quality, 8);
  const std::string big_file = dir.file("big.ply", big);
  const auto soup = DAQM::internal::read_soup<Point>(big_file, "pose");
  ASSERT_EQ(soup.points.size(), 3u);
  EXPECT_EQ(soup.points[1], Point(1.5, 0., 0.));
  EXPECT_EQ(soup.points[2], Point(0., 2.25, -1.));
  EXPECT_EQ(soup.faces, (std::vector<std::vector<std::size_t>>{{0, 1, 2}}));
  const auto file = DAQM::internal::Ply_reader::read(DAQM::internal::read_whole_file(big_file, "big"), "big");
  EXPECT_EQ(file.face_scalars.at("quality"), std::vector<double>{0.75});

  // OFF forms: counts on the header line, comments, colours after the values.
  const auto colours = DAQM::internal::read_soup<Point>(
      dir.file("c.off", "COFF 3 1 0 # a triangle\n0 0 0 255 0 0 255\n\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2 9 9 9\n"),
      "pose");
  EXPECT_EQ(colours.points[1], Point(1, 0, 0));
  EXPECT_EQ(colours.faces, (std::vector<std::vector<std::size_t>>{{0, 1, 2}}));
}

TEST(PoseInput, MalformedOffAndPlyFilesAreRefusedWithTheLine) {
  Temp_dir dir("bad_mesh_files");
  const std::string ply_head = "ply\nformat ascii 1.0\n";
  const std::pair<std::string, std::string> cases[] = {
      // CGAL 5.5's PLY reader reads past an empty vector here.
      {dir.file("property_first.ply", ply_head + "property float x\nend_header\n"), "line 3: a property before any element"},
      // ... and casts this face size to an unsigned count.
      {dir.file("negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-1 0 1 2\n"), "line 6: cannot read the vertex count of face 0"},
      {dir.file("huge.off", "OFF\n999999999 1 0\n0 0 0\n"), "line 2: the vertex count is 999999999 (at most"},
      {dir.file("short.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n"), "the file ends after 2 of 3 vertices"},
      {dir.file("index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"), "line 6: a vertex index of face 0 is 3 (at most 2 here)"},
      {dir.file("nan.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"), "line 4: a coordinate of vertex 1 is not finite"},
      {dir.file("binary.off", "OFF BINARY\n"), "binary OFF is not read"},
      {dir.file("huge.ply", ply_head + "element vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n"),
       "line 3: the count of element vertex is 4000000000"},
      {dir.file("no_end.ply", ply_head + "element vertex 1\n"), "no end_header"},
      {dir.file("type.ply", ply_head + "element vertex 1\nproperty quad x\nend_header\n"), "line 4: unknown property type 'quad'"},
      {dir.file("no_z.ply", ply_head + "element vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n"), "lacks an x, y or z"},
      {dir.file("cut.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty double x\nproperty double y\n"
                           "property double z\nend_header\n\1\2\3"),
       "the file ends before property x of vertex 0 (binary data cut short)"},
      {dir.file("list.ply", ply_head + "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -2\n"),
       "line 13: a vertex index of face 0 is -2"},
      // Read over the first, a second vertex element let face indices pass
      // the first's count (the fuzzer found it, fuzz/regressions).
      {dir.file("two_vertex.ply", ply_head + "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                             "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                                             "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                             "0 0 0\n1 0 0\n0 1 0\n0 0 0\n3 0 1 2\n"),
       "line 7: a second vertex element"},
      {dir.file("two_face.ply", ply_head + "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                           "element face 1\nproperty list uchar int vertex_indices\nproperty float q\n"
                                           "element face 2\nproperty list uchar int vertex_indices\nend_header\n"),
       "line 10: a second face element"},
  };
  for (const auto& [file, expected] : cases) {
    const std::string e = error_of({file});
    EXPECT_NE(e.find(expected), std::string::npos) << file << ": " << e;
    EXPECT_NE(e.find(file), std::string::npos) << e;
  }
}

TEST(Fuzz, EveryInputAFuzzerKeptOrCrashedOnIsAcceptedOrRefusedCleanly) {
  // The seeds and the inputs that once crashed (fuzz/regressions), through
  // the same harnesses as the fuzzer: each returns, or the test aborts.
  std::size_t inputs = 0, crashes = 0;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path root = fs::path(DAQM_SOURCE_DIR) / "fuzz" / kind;
    for (const auto& [name, harness] : daqm_fuzz::harnesses()) {
      if (!fs::is_directory(root / name)) continue;
      for (const auto& entry : fs::directory_iterator(root / name)) {
        const std::string bytes = DAQM::internal::read_whole_file(entry.path().string(), entry.path().string());
        harness(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
        ++inputs;
        crashes += std::string(kind) == "regressions";
      }
    }
  }
  EXPECT_GE(inputs, 10u);
  EXPECT_GE(crashes, 3u);
}

namespace {

// The GLB's JSON and binary chunks, parsed as a viewer would take them.
struct Glb {
  nlohmann::json doc;
  std::string bin;
  std::uint32_t header_length = 0, file_length = 0, json_length = 0, bin_length = 0;
};

std::uint32_t le32(const std::string& s, std::size_t at) {
  std::uint32_t x = 0;
  for (int b = 3; b >= 0; --b) x = (x << 8) | std::uint32_t((unsigned char)s[at + std::size_t(b)]);
  return x;
}

Glb read_glb(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Glb g;
  g.file_length = std::uint32_t(bytes.size());
  g.header_length = le32(bytes, 8);
  g.json_length = le32(bytes, 12);
  g.doc = nlohmann::json::parse(bytes.substr(20, g.json_length));
  g.bin_length = le32(bytes, 20 + g.json_length);
  g.bin = bytes.substr(28 + g.json_length, g.bin_length);
  return g;
}

} // namespace

TEST(Gltf, RoundTripKeepsCountsAndPositions) {
  Temp_dir dir("gltf");
  const Poses arm = DAQM::make_arm_poses(4);
  const std::string file = (dir.path / "arm.glb").string();
  DAQM::Gltf_options options;
  options.target_names = {"bent a little", "bent more", "bent"};
  DAQM::write_gltf(file, arm.reference_mesh(), arm, options);
  const Poses back = DAQM::read_gltf_pose_set(file);
  ASSERT_EQ(back.number_of_poses(), arm.number_of_poses());
  ASSERT_EQ(back.reference_mesh().number_of_vertices(), arm.reference_mesh().number_of_vertices());
  ASSERT_EQ(back.reference_mesh().number_of_faces(), arm.reference_mesh().number_of_faces());
  EXPECT_EQ(canonical(face_list(back.reference_mesh())), canonical(face_list(arm.reference_mesh())));  // triangles as they were
  EXPECT_EQ(back.pose_name(2), file + "#bent more");
  double worst = 0.;
  for (std::size_t i = 0; i < arm.number_of_poses(); ++i)
    for (std::size_t v = 0; v < arm.positions(i).size(); ++v)
      worst = std::max(worst, (eig(back.positions(i)[v]) - eig(arm.positions(i)[v])).norm());
  EXPECT_LT(worst, 1e-6 * 5.) << "single precision on an arm about 5 long";

  // A quad mesh: every quad is two triangles, split along its shorter diagonal.
  Mesh quads;
  const Vertex a = quads.add_vertex(Point(0, 0, 0)), b = quads.add_vertex(Point(2, 0, 0)), c = quads.add_vertex(Point(2, 1, 0)),
               d = quads.add_vertex(Point(0.2, 0.9, 0));
  quads.add_face(a, b, c, d);
  const Poses one(quads);
  DAQM::write_gltf((dir.path / "quad.glb").string(), quads, one);
  const Poses split = DAQM::read_gltf_pose_set((dir.path / "quad.glb").string());
  EXPECT_EQ(split.number_of_poses(), 1u);
  ASSERT_EQ(split.reference_mesh().number_of_faces(), 2u);
  for (const auto& t : face_list(split.reference_mesh()))
    EXPECT_TRUE(std::count(t.begin(), t.end(), std::size_t(b)) == 1 && std::count(t.begin(), t.end(), std::size_t(d)) == 1)
        << "the diagonal b-d (length 2.06) is shorter than a-c (2.24)";
}

TEST(Gltf, FileFollowsTheRulesViewersRelyOn) {
  // What glTF validators check and viewers rely on: chunk sizes and 4-byte
  // alignment, every buffer view inside the buffer, every accessor inside its
  // view and aligned to its component, POSITION min/max equal to the data's,
  // indices inside the vertex count, the animation's times increasing and
  // its output one weight per target and key.
  Temp_dir dir("gltf_rules");
  const Poses arm = DAQM::make_arm_poses(3);
  const std::string file = (dir.path / "arm.glb").string();
  DAQM::write_gltf(file, arm.reference_mesh(), arm);
  const Glb g = read_glb(file);
  EXPECT_EQ(g.header_length, g.file_length);
  EXPECT_EQ(g.json_length % 4, 0u);
  EXPECT_EQ(g.bin_length % 4, 0u);
  const nlohmann::json& doc = g.doc;
  EXPECT_EQ(doc["asset"]["version"], "2.0");
  ASSERT_EQ(doc["buffers"].size(), 1u);
  EXPECT_EQ(doc["buffers"][0]["byteLength"].get<std::size_t>(), g.bin.size());
  for (const auto& v : doc["bufferViews"]) {
    EXPECT_EQ(v["byteOffset"].get<std::size_t>() % 4, 0u);
    EXPECT_LE(v["byteOffset"].get<std::size_t>() + v["byteLength"].get<std::size_t>(), g.bin.size());
  }
  auto floats = [&](const nlohmann::json& acc) {
    const auto& v = doc["bufferViews"][acc["bufferView"].get<std::size_t>()];
    const std::size_t k = acc["type"] == "VEC3" ? 3 : 1, count = acc["count"].get<std::size_t>() * k;
    EXPECT_LE(acc.value("byteOffset", std::size_t(0)) + 4 * count, v["byteLength"].get<std::size_t>());
    std::vector<float> out(count);
    std::memcpy(out.data(), g.bin.data() + v["byteOffset"].get<std::size_t>() + acc.value("byteOffset", std::size_t(0)), 4 * count);
    return out;
  };
  const auto& prim = doc["meshes"][0]["primitives"][0];
  EXPECT_EQ(prim["mode"], 4);
  std::vector<const nlohmann::json*> positions = {&doc["accessors"][prim["attributes"]["POSITION"].get<std::size_t>()]};
  ASSERT_EQ(prim["targets"].size(), 2u);
  for (const auto& t : prim["targets"]) positions.push_back(&doc["accessors"][t["POSITION"].get<std::size_t>()]);
  for (const nlohmann::json* acc : positions) {
    EXPECT_EQ((*acc)["componentType"], 5126);
    EXPECT_EQ((*acc)["count"].get<std::size_t>(), arm.reference_mesh().number_of_vertices());
    const std::vector<float> x = floats(*acc);
    for (int c = 0; c < 3; ++c) {
      float lo = x[std::size_t(c)], hi = lo;
      for (std::size_t k = std::size_t(c); k < x.size(); k += 3) { lo = std::min(lo, x[k]); hi = std::max(hi, x[k]); }
      EXPECT_EQ((*acc)["min"][c].get<float>(), lo);
      EXPECT_EQ((*acc)["max"][c].get<float>(), hi);
    }
  }
  const auto& indices = doc["accessors"][prim["indices"].get<std::size_t>()];
  EXPECT_EQ(indices["componentType"], 5125);
  EXPECT_EQ(doc["bufferViews"][indices["bufferView"].get<std::size_t>()]["target"], 34963);
  EXPECT_EQ(indices["count"].get<std::size_t>(), 3 * arm.reference_mesh().number_of_faces());
  {
    const auto& v = doc["bufferViews"][indices["bufferView"].get<std::size_t>()];
    std::vector<std::uint32_t> idx(indices["count"].get<std::size_t>());
    std::memcpy(idx.data(), g.bin.data() + v["byteOffset"].get<std::size_t>(), 4 * idx.size());
    EXPECT_LT(*std::max_element(idx.begin(), idx.end()), arm.reference_mesh().number_of_vertices());
  }
  EXPECT_EQ(doc["meshes"][0]["weights"].size(), 2u);
  const auto& sampler = doc["animations"][0]["samplers"][0];
  const std::vector<float> times = floats(doc["accessors"][sampler["input"].get<std::size_t>()]);
  ASSERT_EQ(times.size(), 3u);
  EXPECT_TRUE(std::is_sorted(times.begin(), times.end()) && times[0] < times[1]);
  EXPECT_EQ(doc["accessors"][sampler["input"].get<std::size_t>()]["max"][0].get<float>(), times.back());
  const std::vector<float> weights = floats(doc["accessors"][sampler["output"].get<std::size_t>()]);
  EXPECT_EQ(weights, (std::vector<float>{0, 0, 1, 0, 0, 1}));
  EXPECT_EQ(doc["animations"][0]["channels"][0]["target"]["path"], "weights");
}

TEST(Gltf, MalformedFilesAreRefusedWithWhatIsWrong) {
  Temp_dir dir("gltf_bad");
  auto error = [&](const std::string& name, const std::string& content) {
    const std::string f = dir.file(name, content);
    try {
      DAQM::read_gltf_pose_set(f);
    } catch (const DAQM::Input_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("a.gltf", "{ not json").find("not valid JSON"), std::string::npos);
  EXPECT_NE(error("b.gltf", R"({"asset":{"version":"1.0"}})").find("not a glTF 2.0 document"), std::string::npos);
  EXPECT_NE(error("c.gltf", R"({"asset":{"version":"2.0"}})").find("meshes 0 does not exist"), std::string::npos);
  EXPECT_NE(error("t.gltf", R"({"asset":{"version":"2.0"},"meshes":[{"primitives":[{"mode":"four"}]}]})").find("wrong JSON type"),
            std::string::npos);
  // One triangle in a data URI: 36 bytes of positions, then a view that claims more than the buffer.
  const std::string tri = "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA";  // (0,0,0) (1,0,0) (0,1,0)
  const std::string head = R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,)" + tri + R"("}],)";
  const std::string ok = head + R"("bufferViews":[{"buffer":0,"byteLength":36}],"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}]})";
  const std::string good = dir.file("ok.gltf", ok);
  EXPECT_EQ(DAQM::read_gltf_pose_set(good).reference_mesh().number_of_faces(), 1u);
  std::string past = ok;
  past.replace(past.find("\"count\":3"), 9, "\"count\":4");
  EXPECT_NE(error("d.gltf", past).find("accessor 0: 4 elements run past the end of its buffer view"), std::string::npos) << error("d.gltf", past);
  std::string quads = ok;
  quads.replace(quads.find("\"attributes\""), 0, "\"mode\":6,");
  EXPECT_NE(error("e.gltf", quads).find("not triangles (mode 6)"), std::string::npos);
  std::string sparse = ok;
  sparse.replace(sparse.find("\"type\":\"VEC3\""), 0, "\"sparse\":{},");
  EXPECT_NE(error("f.gltf", sparse).find("sparse"), std::string::npos);
  std::string target = ok;
  target.replace(target.find("}]}]}"), 0, ",\"targets\":[{\"NORMAL\":0}]");
  EXPECT_NE(error("g.gltf", target).find("morph target 0 has no POSITION"), std::string::npos) << error("g.gltf", target);
}
