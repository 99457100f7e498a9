/*!
\ingroup PkgDAQMConcepts
\cgalConcept

Combines the pulled-back metrics g_0i = J_0i^T g_i J_0i of every face over the poses into
one metric G on the reference pose (the paper's section 4: the average, eq. 1, and the
approximate maximum, eq. 4). The poses are streamed in passes; a model keeps O(faces)
state, independent of the number of poses, and says after each pass whether it needs
another one.

\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Reference_combiner` (G = g_0, pose 0 only)
\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Average_combiner` (eq. 1)
\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Approximate_maximum_combiner` (eq. 4, two passes; three when conservative)
\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Exact_maximum_combiner` (min det G subject to G >= g_0i for every i)
\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Minimum_combiner` (max det G subject to G <= g_0i for every i)
\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Blend_combiner` (the exact maximum and minimum blended)
\cgalHasModel `CGAL::Deformation_aware_quad_meshing::Any_combiner` (one of the above chosen at run time by name)

\sa `CGAL::Deformation_aware_quad_meshing::compute_deformation_metric()`
*/
class ExtremalCombiner {
public:
  /// \name Operations
  /// @{

  /// Starts a combination over `faces` faces.
  void begin(std::size_t faces);

  /// Whether pose `i` is needed in pass `pass` (the reference combiner needs pose 0 only).
  bool uses_pose(std::size_t i, unsigned pass) const;

  /// Starts pass `pass` (0 first).
  void begin_pass(unsigned pass);

  /// Adds g_0i of face `f` in pose `i`. Called concurrently for distinct faces; for one
  /// face the poses come in increasing order.
  void add(std::size_t f, std::size_t i, const CGAL::Deformation_aware_quad_meshing::Tangent_tensor& g);

  /// Ends the pass; `true` asks for one more pass over the poses.
  bool end_pass();

  /// The combined metric G of face `f` in the reference face frame (zero if `f` got nothing).
  CGAL::Deformation_aware_quad_meshing::Tangent_tensor result(std::size_t f) const;

  /// @}
};
