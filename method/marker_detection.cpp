// SPDX-License-Identifier: Apache-2.0
#include "method/marker_detection.h"

#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "method/working_photo.h"
#include "nodes/capture/marker_score.h"
#include "nodes/error.h"

namespace crease {

std::string set_aside_text(const BlobDetection& found) {
  std::vector<std::string> parts;
  if (found.too_small) parts.push_back(fmt::format("{} too small", found.too_small));
  if (found.too_large) parts.push_back(fmt::format("{} too large", found.too_large));
  if (found.not_round) parts.push_back(fmt::format("{} not round", found.not_round));
  if (found.unmeasurable)
    parts.push_back(fmt::format("{} at the edge or without background", found.unmeasurable));
  return parts.empty() ? "" : fmt::format("; blobs set aside: {}", fmt::join(parts, ", "));
}

MarkerTracker::MarkerTracker(Markers layout, std::string layout_name,
                             const MarkerDetectionOptions& options)
    : layout_(std::move(layout)), layout_name_(std::move(layout_name)), options_(options) {}

DetectedMarkers MarkerTracker::detect(const std::string& image) {
  const ImageFile photo = read_working_photo(image, options_.colorspace, "", std::nullopt);
  if (photo.pixels.channels() < 3)
    throw_bad_input(fmt::format("{}: has {} channel{}; coloured markers need R, G, B", image,
                                photo.pixels.channels(), photo.pixels.channels() == 1 ? "" : "s"));
  const Rect bounds = photo.pixels.bounds();
  Image score(bounds, 1);
  marker_score(score, photo.pixels, bounds,
               {working_colour(photo.header, image, options_.colorspace, options_.colour)});
  DetectedMarkers result;
  result.found = detect_blobs(score, bounds, options_.blobs);
  std::vector<Eigen::Vector2d> centres;
  for (const Blob& b : result.found.blobs) centres.push_back(b.centre);
  result.named = name_markers(layout_, centres, options_.naming, layout_name_);
  if (result.named.named.size() == 0)
    throw_bad_input(fmt::format(
        "{}: no marker of {} was found among {} blob{}{} (check --color, --threshold and the "
        "area limits)",
        image, layout_name_, result.found.blobs.size(), result.found.blobs.size() == 1 ? "" : "s",
        set_aside_text(result.found)));
  // Tracking: this photo's positions (predicted for the markers it lacks) name the next's.
  layout_ = result.named.tracked;
  layout_name_ = fmt::format("the markers of {}", image);
  options_.naming.track = true;
  return result;
}

}  // namespace crease
