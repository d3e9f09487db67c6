// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include "io/landmarks_file.h"
#include "nodes/capture/markers.h"
#include "nodes/mesh/face_fit.h"

namespace crease {

/// A generic face's landmarks paired with the 3D markers of the same names, as `crease fit`
/// pairs them before fit_face (nodes/mesh/face_fit.h).
struct MatchedLandmarks {
  std::vector<FitLandmark> matched;    ///< in the landmarks' order; targets in world units
  std::vector<std::string> unmatched;  ///< landmarks without a marker, not used
};

/// Pairs `landmarks` with `markers` by name. `markers_name` and `landmarks_name` name them in
/// messages (their files). Throws BadInput for 2D markers (the fit needs name,x,y,z) and for
/// fewer than 4 landmarks with a marker.
MatchedLandmarks match_landmarks(const std::vector<Landmark>& landmarks, const Markers& markers,
                                 const std::string& markers_name,
                                 const std::string& landmarks_name);

}  // namespace crease
