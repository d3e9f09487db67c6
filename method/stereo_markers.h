// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "nodes/capture/markers.h"
#include "nodes/capture/triangulation.h"

namespace crease {

/// The checks `crease triangulate` makes around triangulate_markers
/// (nodes/capture/triangulation.h), shared with the Python package's crease.triangulate. `name` and
/// the other names are how messages name the marker sets (their files).

/// `markers` as the 2D pixel positions triangulation needs (name,x,y: pixels, x right, y down,
/// pixel centres at +0.5); throws BadInput naming `name` for 3D markers.
const Markers& require_2d_markers(const Markers& markers, const std::string& name);

/// Throws BadInput naming both sets when `result` placed no marker.
void require_triangulated(const StereoTriangulation& result, const std::string& left_name,
                          const std::string& right_name);

}  // namespace crease
