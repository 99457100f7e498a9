// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_POSE_TRANSFER_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_POSE_TRANSFER_H

#include <CGAL/Deformation_aware_quad_meshing/parameters.h>
#include <CGAL/Deformation_aware_quad_meshing/pose_set.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Polygon_mesh_processing/locate.h>
#include <CGAL/boost/graph/helpers.h>

#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// \ingroup PkgDAQMRef
/// Closest points and face locations on the reference pose, through one AABB
/// tree (`PMP::locate_with_AABB_tree`).
template <typename TriangleMesh, typename VertexPointMap = typename boost::property_map<TriangleMesh, CGAL::vertex_point_t>::const_type>
class Reference_locator {
public:
  /// The reference's point type.
  using Point_3 = typename boost::property_traits<VertexPointMap>::value_type;
  /// Its kernel.
  using Kernel = typename CGAL::Kernel_traits<Point_3>::Kernel;
  /// The AABB tree's primitive: a face of the reference.
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<TriangleMesh, VertexPointMap>;
  /// The AABB tree over the reference's faces.
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  /// A face and barycentric coordinates in it.
  using Face_location = CGAL::Polygon_mesh_processing::Face_location<TriangleMesh, typename Kernel::FT>;

  /// The tree over `mesh` with its own points; `mesh` must outlive the locator.
  explicit Reference_locator(const TriangleMesh& mesh) : Reference_locator(mesh, get(CGAL::vertex_point, mesh)) {}
  /// The tree over `mesh` with the points of `vpm`; both must outlive the locator.
  Reference_locator(const TriangleMesh& mesh, VertexPointMap vpm) : m_mesh(mesh), m_vpm(vpm) {
    CGAL::Polygon_mesh_processing::build_AABB_tree(mesh, m_tree, CGAL::parameters::vertex_point_map(vpm));
    m_tree.accelerate_distance_queries();
  }
  /// The point of the reference nearest to `p`.
  Point_3 closest_point(const Point_3& p) const { return m_tree.closest_point(p); }
  /// The face and barycentric coordinates of the point of the reference nearest to `p`.
  Face_location locate(const Point_3& p) const {
    return CGAL::Polygon_mesh_processing::locate_with_AABB_tree(p, m_tree, m_mesh, CGAL::parameters::vertex_point_map(m_vpm));
  }
  /// The reference mesh.
  const TriangleMesh& mesh() const { return m_mesh; }
  /// Its vertex point map.
  VertexPointMap point_map() const { return m_vpm; }

private:
  const TriangleMesh& m_mesh;
  VertexPointMap m_vpm;
  Tree m_tree;
};

/// \ingroup PkgDAQMRef
/// Where every vertex of a quad mesh lies on the reference pose: a face of the
/// reference mesh and barycentric coordinates (indexed by the quad mesh's
/// vertex index map). Deforming the quad mesh into a pose evaluates the same
/// barycentric combination of that pose's vertices.
template <typename TriangleMesh>
struct Quad_embedding {
  /// A reference face and barycentric coordinates in it.
  using Face_location = CGAL::Polygon_mesh_processing::Face_location<TriangleMesh, double>;
  /// Per quad vertex (by the quad mesh's vertex index), where it lies on the reference.
  std::vector<Face_location> locations;
  /// Largest distance from a quad vertex to the reference pose before locating
  /// it (0 up to rounding for meshes made by this package).
  double max_distance = 0.;
  std::size_t farthest_vertex = 0;  ///< quad vertex index at `max_distance`
};

/// \ingroup PkgDAQMRef
/// Locates every vertex of `quad_mesh` by closest point with an existing
/// `Reference_locator` (one AABB tree for several queries or meshes).
///
/// \tparam PolygonMesh a model of `FaceListGraph` with a vertex point map
/// \tparam TriangleMesh, VertexPointMap those of the locator
/// \param quad_mesh the mesh to locate
/// \param locator the reference's AABB tree
/// \return the location of every vertex of `quad_mesh`, and the largest distance moved
template <typename PolygonMesh, typename TriangleMesh, typename VertexPointMap>
Quad_embedding<TriangleMesh> embed_with_locator(const PolygonMesh& quad_mesh,
                                                const Reference_locator<TriangleMesh, VertexPointMap>& locator) {
  using Point = typename Reference_locator<TriangleMesh, VertexPointMap>::Point_3;
  auto qim = CGAL::get_initialized_vertex_index_map(quad_mesh);
  auto qpm = get(CGAL::vertex_point, quad_mesh);
  Quad_embedding<TriangleMesh> e;
  e.locations.resize(num_vertices(quad_mesh));
  for (auto v : vertices(quad_mesh)) {
    const auto& p = get(qpm, v);
    const Point p3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    const auto loc = locator.locate(p3);
    e.locations[get(qim, v)] = {loc.first, {CGAL::to_double(loc.second[0]), CGAL::to_double(loc.second[1]), CGAL::to_double(loc.second[2])}};
    const auto on = CGAL::Polygon_mesh_processing::construct_point(loc, locator.mesh(),
                                                                   CGAL::parameters::vertex_point_map(locator.point_map()));
    const double d = std::sqrt(CGAL::to_double(CGAL::squared_distance(on, p3)));
    if (d > e.max_distance) {
      e.max_distance = d;
      e.farthest_vertex = std::size_t(get(qim, v));
    }
  }
  return e;
}

/// \ingroup PkgDAQMRef
/// Locates every vertex of `quad_mesh` on `reference_mesh` by closest point.
///
/// \tparam PolygonMesh a model of `FaceListGraph` with a vertex point map
/// \tparam TriangleMesh a model of `FaceListGraph` whose faces are triangles
/// \tparam NamedParameters a sequence of named parameters
/// \param quad_mesh the mesh to locate
/// \param reference_mesh the reference mesh (pose 0)
/// \param np optional: `vertex_point_map`, the reference's points (default its own)
/// \return as `embed_with_locator()`
template <typename PolygonMesh, typename TriangleMesh, typename NamedParameters = CGAL::parameters::Default_named_parameters>
Quad_embedding<TriangleMesh> embed_on_reference(const PolygonMesh& quad_mesh, const TriangleMesh& reference_mesh,
                                                const NamedParameters& np = CGAL::parameters::default_values()) {
  const auto vpm = internal::reference_point_map(reference_mesh, np);
  return embed_with_locator(quad_mesh, Reference_locator<TriangleMesh, std::decay_t<decltype(vpm)>>(reference_mesh, vpm));
}

/// \ingroup PkgDAQMRef
/// Moves the vertices of `quad_mesh` (through `quad_point_map`) to their
/// embedded positions in the pose given by `pose_point_map` on the reference
/// mesh: the same connectivity in every pose.
///
/// \tparam TriangleMesh a model of `FaceGraph` whose faces are triangles
/// \tparam PosePointMap a readable vertex point map on `TriangleMesh`
/// \tparam PolygonMesh a model of `FaceListGraph`
/// \tparam QuadPointMap a writable vertex point map on `PolygonMesh`
/// \param embedding where every vertex of `quad_mesh` lies on the reference
/// \param reference_mesh the reference mesh
/// \param pose_point_map the points of the pose
/// \param quad_mesh the quad mesh
/// \param quad_point_map receives the quad mesh's points in the pose
/// \pre `embedding` was made for `quad_mesh`: one location per vertex (else `std::invalid_argument`)
template <typename TriangleMesh, typename PosePointMap, typename PolygonMesh, typename QuadPointMap>
void deform_to_pose(const Quad_embedding<TriangleMesh>& embedding, const TriangleMesh& reference_mesh,
                    PosePointMap pose_point_map, const PolygonMesh& quad_mesh, QuadPointMap quad_point_map) {
  using Point = typename boost::property_traits<QuadPointMap>::value_type;
  auto qim = CGAL::get_initialized_vertex_index_map(quad_mesh);
  if (embedding.locations.size() != num_vertices(quad_mesh))
    throw std::invalid_argument("deform_to_pose: the embedding was made for a mesh with " +
                                std::to_string(embedding.locations.size()) + " vertices, this one has " +
                                std::to_string(num_vertices(quad_mesh)));
  for (auto v : vertices(quad_mesh)) {
    const auto& loc = embedding.locations[get(qim, v)];
    const auto h = halfedge(loc.first, reference_mesh);
    // Barycentric coordinates follow source(h), target(h), target(next(h)) (PMP::locate).
    const auto& a = get(pose_point_map, source(h, reference_mesh));
    const auto& b = get(pose_point_map, target(h, reference_mesh));
    const auto& c = get(pose_point_map, target(next(h, reference_mesh), reference_mesh));
    const double w0 = loc.second[0], w1 = loc.second[1], w2 = loc.second[2];
    put(quad_point_map, v,
        Point(w0 * CGAL::to_double(a.x()) + w1 * CGAL::to_double(b.x()) + w2 * CGAL::to_double(c.x()),
              w0 * CGAL::to_double(a.y()) + w1 * CGAL::to_double(b.y()) + w2 * CGAL::to_double(c.y()),
              w0 * CGAL::to_double(a.z()) + w1 * CGAL::to_double(b.z()) + w2 * CGAL::to_double(c.z())));
  }
}

/// \ingroup PkgDAQMRef
/// A `PoseRange` on a quad mesh: pose i is the quad mesh deformed into pose i
/// of `poses` through its embedding (`deform_to_pose()`), made at each visit.
/// What `write_gltf()` takes to write the quad mesh in every pose.
/// \tparam PoseRange a model of `PoseRange` on `reference_mesh`
template <typename TriangleMesh, typename PoseRange, typename PolygonMesh>
class Transferred_poses {
public:
  /// The quad mesh's point type.
  using Point = typename boost::property_traits<typename boost::property_map<PolygonMesh, CGAL::vertex_point_t>::const_type>::value_type;

  /// The quad mesh `quad_mesh` embedded on `reference_mesh` by `embedding`, in the poses of `poses`; all must
  /// outlive this object.
  Transferred_poses(const Quad_embedding<TriangleMesh>& embedding, const TriangleMesh& reference_mesh, const PoseRange& poses,
                    const PolygonMesh& quad_mesh)
      : m_embedding(embedding), m_reference(reference_mesh), m_poses(poses), m_quad(quad_mesh),
        m_vim(CGAL::get_initialized_vertex_index_map(quad_mesh)) {}

  /// As many as `poses` has.
  std::size_t number_of_poses() const { return m_poses.number_of_poses(); }

  template <typename F>
  /// PoseRange: deforms the quad mesh into pose `i` and calls `f(vertex_point_map)` on the quad mesh.
  void visit_pose(std::size_t i, F&& f) const {
    m_points.assign(num_vertices(m_quad), Point());
    const auto map = boost::make_iterator_property_map(m_points.begin(), m_vim);
    m_poses.visit_pose(i, [&](const auto& pose) { deform_to_pose(m_embedding, m_reference, pose, m_quad, map); });
    f(map);
  }

private:
  const Quad_embedding<TriangleMesh>& m_embedding;
  const TriangleMesh& m_reference;
  const PoseRange& m_poses;
  const PolygonMesh& m_quad;
  typename CGAL::GetInitializedVertexIndexMap<PolygonMesh>::const_type m_vim;
  mutable std::vector<Point> m_points;
};

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
