// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace crease {

/// Named marker positions: one row per marker, 2 columns (x, y in pixels of one image, y down as
/// stored) or 3 columns (x, y, z in world units). Markers are matched by name, never by order.
struct Markers {
  std::vector<std::string> names;
  Eigen::MatrixXd positions;  ///< names.size() rows

  int size() const { return int(names.size()); }
  int dimensions() const { return int(positions.cols()); }
};

/// The rows of `markers` in the order of `names`. Throws BadInput listing every name that
/// `markers` lacks (prefixed by `what`, e.g. the file it came from).
Eigen::MatrixXd positions_by_name(const Markers& markers, const std::vector<std::string>& names,
                                  const std::string& what);

}  // namespace crease
