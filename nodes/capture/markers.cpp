// SPDX-License-Identifier: Apache-2.0
#include "nodes/capture/markers.h"

#include <unordered_map>

#include <fmt/format.h>

#include "nodes/error.h"

namespace crease {

Eigen::MatrixXd positions_by_name(const Markers& markers, const std::vector<std::string>& names,
                                  const std::string& what) {
  // The usual case, markers listed in the order asked for (files of one layout, an array in a
  // space's marker order): no lookup, whose map of names cost more than the QP it feeds.
  if (markers.names == names) return markers.positions;
  std::unordered_map<std::string, int> row;
  for (int i = 0; i < markers.size(); ++i) row.emplace(markers.names[i], i);
  Eigen::MatrixXd out(Eigen::Index(names.size()), markers.positions.cols());
  std::vector<std::string> missing;
  for (std::size_t i = 0; i < names.size(); ++i) {
    auto it = row.find(names[i]);
    if (it == row.end())
      missing.push_back(names[i]);
    else
      out.row(Eigen::Index(i)) = markers.positions.row(it->second);
  }
  if (!missing.empty())
    throw_bad_input(fmt::format("{}: missing marker{} {}", what, missing.size() == 1 ? "" : "s",
                                fmt::join(missing, ", ")));
  return out;
}

}  // namespace crease
