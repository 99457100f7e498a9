// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_RUNTIME_SELECTION_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_RUNTIME_SELECTION_H

#include <CGAL/Deformation_aware_quad_meshing/extremal_combiners.h>
#include <CGAL/Deformation_aware_quad_meshing/metric_policies.h>
#include <CGAL/Deformation_aware_quad_meshing/orientation_guidance.h>

#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// Policies chosen at run time by name (command line, configuration files):
/// one instantiation of the pipeline serves every combination, at the cost of
/// a switch per face and pose. Templates on the concrete types stay faster.

namespace internal {
template <typename Variant>
struct Variant_holder {
  Variant v;
  template <typename F>
  decltype(auto) visit(F&& f) const { return std::visit(std::forward<F>(f), v); }
  template <typename F>
  decltype(auto) visit(F&& f) { return std::visit(std::forward<F>(f), v); }
};
/// The names joined by '|', as in a usage line.
inline std::string joined_names(const std::vector<std::string>& names) {
  std::string all;
  for (const std::string& n : names) all += (all.empty() ? "" : "|") + n;
  return all;
}
[[noreturn]] inline void unknown_choice(const std::string& what, const std::string& name, const std::vector<std::string>& names) {
  throw std::invalid_argument("unknown " + what + " '" + name + "' (choose " + joined_names(names) + ")");
}
} // namespace internal

/// `PoseMetric` selected by name: euclidean, uniform, shape, shape-squared.
struct Any_pose_metric
    : internal::Variant_holder<std::variant<Euclidean_metric, Uniform_metric, Shape_operator_metric, Shape_operator_squared_metric>> {
  /// Every name the constructor takes (the command line's choice list).
  static const std::vector<std::string>& names() {
    static const std::vector<std::string> n = {"euclidean", "uniform", "shape", "shape-squared"};
    return n;
  }
  /// Whether the chosen metric reads the shape operator.
  bool requires_curvature = false;
  /// The metric called `name`; `uniform_scale` is the s of "uniform", `regularization` the eps of "shape" and
  /// "shape-squared". Throws `std::invalid_argument` naming the choices for any other name.
  Any_pose_metric(const std::string& name, double uniform_scale = 1., double regularization = 1.) {
    if (name == "euclidean") v = Euclidean_metric();
    else if (name == "uniform") v = Uniform_metric(uniform_scale);
    else if (name == "shape") v = Shape_operator_metric(regularization);
    else if (name == "shape-squared") v = Shape_operator_squared_metric(regularization);
    else internal::unknown_choice("metric", name, names());
    requires_curvature = visit([](const auto& m) { return m.requires_curvature; });
  }
  /// The chosen metric's g_i.
  Tangent_tensor operator()(const Face_pose_data& d) const { return visit([&](const auto& m) { return m(d); }); }
};

/// `OrientationGuidance` selected by name: curvature, stretch, none.
struct Any_guidance : internal::Variant_holder<std::variant<No_guidance, Curvature_guidance, Stretch_guidance>> {
  /// Every name the constructor takes.
  static const std::vector<std::string>& names() {
    static const std::vector<std::string> n = {"curvature", "stretch", "none"};
    return n;
  }
  /// Whether the chosen guidance reads the shape operator.
  bool requires_curvature = false;
  /// Whether `none` was chosen: the driver then guides by no pose.
  bool selects_none() const { return std::holds_alternative<No_guidance>(v); }
  /// The guidance called `name`; throws `std::invalid_argument` naming the choices for any other name.
  explicit Any_guidance(const std::string& name) {
    if (name == "none") v = No_guidance();
    else if (name == "curvature") v = Curvature_guidance();
    else if (name == "stretch") v = Stretch_guidance();
    else internal::unknown_choice("guidance", name, names());
    requires_curvature = visit([](const auto& g) { return g.requires_curvature; });
  }
  /// The chosen guidance's d_i.
  Eigen::Vector2d operator()(const Face_pose_data& d) const { return visit([&](const auto& g) { return g(d); }); }
};

/// `ExtremalCombiner` selected by name: reference, average, max, exact-max, min, blend.
struct Any_combiner
    : internal::Variant_holder<std::variant<Reference_combiner, Average_combiner, Approximate_maximum_combiner,
                                            Exact_maximum_combiner, Minimum_combiner, Blend_combiner>> {
  /// Every name the constructor takes.
  static const std::vector<std::string>& names() {
    static const std::vector<std::string> n = {"reference", "average", "max", "exact-max", "min", "blend"};
    return n;
  }
  /// The combiner called `name`: `conservative` for "max", `blend` the weight of the maximum for "blend",
  /// `max_passes` for the exact extrema. Throws `std::invalid_argument` naming the choices for any other name.
  explicit Any_combiner(const std::string& name, bool conservative = false, double blend = 0.5, unsigned max_passes = 8) {
    if (name == "reference") v = Reference_combiner();
    else if (name == "average") v = Average_combiner();
    else if (name == "max") v = Approximate_maximum_combiner(conservative);
    else if (name == "exact-max") v = Exact_maximum_combiner(max_passes);
    else if (name == "min") v = Minimum_combiner(max_passes);
    else if (name == "blend") v = Blend_combiner(blend, max_passes);
    else internal::unknown_choice("combiner", name, names());
  }
  /// `ExtremalCombiner::begin()` of the chosen combiner.
  void begin(std::size_t faces) { visit([&](auto& c) { c.begin(faces); }); }
  /// `ExtremalCombiner::uses_pose()` of the chosen combiner.
  bool uses_pose(std::size_t pose, unsigned pass) const { return visit([&](const auto& c) { return c.uses_pose(pose, pass); }); }
  /// `ExtremalCombiner::begin_pass()` of the chosen combiner.
  void begin_pass(unsigned pass) { visit([&](auto& c) { c.begin_pass(pass); }); }
  /// `ExtremalCombiner::add()` of the chosen combiner.
  void add(std::size_t f, std::size_t pose, const Tangent_tensor& g) { visit([&](auto& c) { c.add(f, pose, g); }); }
  /// `ExtremalCombiner::end_pass()` of the chosen combiner.
  bool end_pass() { return visit([](auto& c) { return c.end_pass(); }); }
  /// `ExtremalCombiner::result()` of the chosen combiner.
  Tangent_tensor result(std::size_t f) const { return visit([&](const auto& c) { return c.result(f); }); }
};

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
