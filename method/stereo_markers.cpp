// SPDX-License-Identifier: Apache-2.0
#include "method/stereo_markers.h"

#include <fmt/format.h>

#include "nodes/error.h"

namespace crease {

const Markers& require_2d_markers(const Markers& markers, const std::string& name) {
  if (markers.dimensions() != 2)
    throw_bad_input(fmt::format(
        "{}: holds 3D markers (name,x,y,z); triangulation needs 2D pixel positions (name,x,y)",
        name));
  return markers;
}

void require_triangulated(const StereoTriangulation& result, const std::string& left_name,
                          const std::string& right_name) {
  if (result.markers.empty())
    throw_bad_input(
        fmt::format("{} and {}: no marker could be triangulated (none is named in "
                    "both and in front of both cameras)",
                    left_name, right_name));
}

}  // namespace crease
