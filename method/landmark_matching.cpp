// SPDX-License-Identifier: Apache-2.0
#include "method/landmark_matching.h"

#include <map>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "nodes/error.h"

namespace crease {

MatchedLandmarks match_landmarks(const std::vector<Landmark>& landmarks, const Markers& markers,
                                 const std::string& markers_name,
                                 const std::string& landmarks_name) {
  if (markers.dimensions() != 3)
    throw_bad_input(fmt::format(
        "{}: holds 2D markers (name,x,y); the fit needs 3D markers (name,x,y,z), e.g. from "
        "crease triangulate",
        markers_name));
  std::map<std::string, int> row;
  for (int i = 0; i < markers.size(); ++i) row.emplace(markers.names[std::size_t(i)], i);
  MatchedLandmarks result;
  for (const Landmark& l : landmarks) {
    auto it = row.find(l.name);
    if (it == row.end())
      result.unmatched.push_back(l.name);
    else
      result.matched.push_back({l.name, l.vertex, markers.positions.row(it->second).transpose()});
  }
  const std::string without =
      result.unmatched.empty()
          ? std::string()
          : fmt::format(" (landmarks without a marker: {})", fmt::join(result.unmatched, ", "));
  if (result.matched.size() < 4)
    throw_bad_input(fmt::format(
        "{}: only {} of the {} landmarks in {} have a marker here{}; the fit needs at least 4",
        markers_name, result.matched.size(), landmarks.size(), landmarks_name, without));
  return result;
}

}  // namespace crease
