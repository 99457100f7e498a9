// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_INPUT_ERROR_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_INPUT_ERROR_H

#include <stdexcept>

namespace CGAL {
namespace Deformation_aware_quad_meshing {

/// \ingroup PkgDAQMRef
/// Thrown for every input problem; the message names the file, pose, face or vertex.
struct Input_error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

} // namespace Deformation_aware_quad_meshing
} // namespace CGAL

#endif
