// SPDX-License-Identifier: Apache-2.0
#include "io/triangulation_report.h"

#include <algorithm>
#include <cmath>

#include "io/json_file.h"

namespace crease {

nlohmann::ordered_json triangulation_report(const StereoTriangulation& result) {
  nlohmann::ordered_json markers = nlohmann::ordered_json::array();
  double sum = 0, worst = 0;
  for (const TriangulatedMarker& m : result.markers) {
    nlohmann::ordered_json entry;
    entry["name"] = m.name;
    entry["position"] = {m.position.x(), m.position.y(), m.position.z()};
    entry["error_px"] = {{"left", m.error_left}, {"right", m.error_right}, {"rms", m.rms()}};
    entry["dlt_rms_px"] = m.dlt_rms;
    markers.push_back(std::move(entry));
    sum += m.error_left * m.error_left + m.error_right * m.error_right;
    worst = std::max({worst, m.error_left, m.error_right});
  }
  nlohmann::ordered_json rejected = nlohmann::ordered_json::array();
  for (const RejectedMarker& r : result.rejected)
    rejected.push_back({{"name", r.name}, {"reason", r.reason}});

  nlohmann::ordered_json document;
  document["rms_px"] =
      result.markers.empty() ? 0.0 : std::sqrt(sum / (2.0 * double(result.markers.size())));
  document["max_px"] = worst;
  document["markers"] = std::move(markers);
  document["left_only"] = result.left_only;
  document["right_only"] = result.right_only;
  document["rejected"] = std::move(rejected);
  return document;
}

void write_triangulation_report(AtomicOutput& out, const StereoTriangulation& result) {
  write_json_text(out.temporary(), out.target().filename().string(), triangulation_report(result));
  out.commit();
}

}  // namespace crease
