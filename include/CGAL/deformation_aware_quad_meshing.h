// Copyright (c) 2026 DAQM contributors. Header-only, C++17.
// Convenience header: every public component of Deformation_aware_quad_meshing.
#ifndef CGAL_DEFORMATION_AWARE_QUAD_MESHING_H
#define CGAL_DEFORMATION_AWARE_QUAD_MESHING_H

#include <CGAL/Deformation_aware_quad_meshing/parameters.h>
#include <CGAL/Deformation_aware_quad_meshing/tangent_tensor.h>
#include <CGAL/Deformation_aware_quad_meshing/pose_repair.h>
#include <CGAL/Deformation_aware_quad_meshing/pose_set.h>
#include <CGAL/Deformation_aware_quad_meshing/jacobian_field.h>
#include <CGAL/Deformation_aware_quad_meshing/curvature.h>
#include <CGAL/Deformation_aware_quad_meshing/metric_policies.h>
#include <CGAL/Deformation_aware_quad_meshing/extremal_combiners.h>
#include <CGAL/Deformation_aware_quad_meshing/orientation_guidance.h>
#include <CGAL/Deformation_aware_quad_meshing/deformation_metric.h>
#include <CGAL/Deformation_aware_quad_meshing/field_io.h>
#include <CGAL/Deformation_aware_quad_meshing/runtime_selection.h>
#include <CGAL/Deformation_aware_quad_meshing/rosy_field.h>
#include <CGAL/Deformation_aware_quad_meshing/position_field.h>
#include <CGAL/Deformation_aware_quad_meshing/integer_parametrization.h>
#include <CGAL/Deformation_aware_quad_meshing/quad_extraction.h>
#include <CGAL/Deformation_aware_quad_meshing/pose_transfer.h>
#include <CGAL/Deformation_aware_quad_meshing/quadrangulate_poses.h>
#include <CGAL/Deformation_aware_quad_meshing/mesh_quality.h>
#include <CGAL/Deformation_aware_quad_meshing/surface_distance.h>
#include <CGAL/Deformation_aware_quad_meshing/evaluation.h>
#include <CGAL/Deformation_aware_quad_meshing/example_poses.h>

#endif
