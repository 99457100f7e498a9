// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_GROUPED_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INTERNAL_GROUPED_H

#include <cstddef>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Deformation_aware_quad_meshing {
namespace internal {

/// Values grouped by a key in [0, keys), in two flat arrays (compressed rows).
/// A vector per key, for keys that are a mesh's vertices, was mostly empty
/// vectors: 10 MB per table at 844k triangles, at the pipeline's peak.
/// `emit(put)` calls put(key, value) for every value; it runs twice (count,
/// then fill) and must emit the same values both times. A key's values keep
/// the order they were emitted in.
template <typename T>
class Grouped {
public:
  struct Range {
    const T *first, *last;
    const T* begin() const { return first; }
    const T* end() const { return last; }
    std::size_t size() const { return std::size_t(last - first); }
    bool empty() const { return first == last; }
    const T& front() const { return *first; }
    const T& operator[](std::size_t i) const { return first[i]; }
  };

  template <typename Emit>
  Grouped(std::size_t keys, const Emit& emit) : m_offsets(keys + 1, 0) {
    emit([&](std::size_t key, const T&) { ++m_offsets[key + 1]; });
    for (std::size_t k = 0; k < keys; ++k) m_offsets[k + 1] += m_offsets[k];
    m_values.resize(m_offsets.back());
    std::vector<std::uint32_t> fill(m_offsets.begin(), m_offsets.end() - 1);
    emit([&](std::size_t key, const T& value) { m_values[fill[key]++] = value; });
  }

  std::size_t number_of_keys() const { return m_offsets.size() - 1; }
  Range operator[](std::size_t key) const {
    return {m_values.data() + m_offsets[key], m_values.data() + m_offsets[key + 1]};
  }

private:
  std::vector<std::uint32_t> m_offsets;
  std::vector<T> m_values;
};

} // namespace internal
} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
