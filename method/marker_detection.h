// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <string>

#include "nodes/capture/blob_detection.h"
#include "nodes/capture/marker_naming.h"
#include "nodes/capture/markers.h"

namespace crease {

/// How coloured dot markers are found in a photo, as `crease markers detect` takes it.
struct MarkerDetectionOptions {
  std::string colorspace;  ///< the photo's, when it declares none (read_working_photo's)
  /// The markers' colour as the photo stores it (0..1 for 8- and 16-bit files); its chroma is
  /// what a pixel is scored against (nodes/capture/marker_score.h).
  std::array<float, 3> colour{0.0f, 1.0f, 0.0f};
  BlobOptions blobs;
  MarkerNamingOptions naming;
};

/// One photo's markers: named after the layout (pixels, x right, y down, pixel centres at +0.5),
/// with the blobs they came from.
struct DetectedMarkers {
  NamedMarkers named;
  BlobDetection found;
};

/// Markers found in one photo after another, as `crease markers detect` finds them in a photo or
/// along --frames: the first photo's are named after `layout` (2D markers of a reference photo
/// of the same view), and each photo's (predicted where it lacks one) name the next's.
class MarkerTracker {
 public:
  /// `layout_name` names the layout in messages (its file).
  MarkerTracker(Markers layout, std::string layout_name, const MarkerDetectionOptions& options);

  /// The markers of the photo at `image` (any format, read as the working photo). Throws BadInput
  /// naming the file for a photo without R, G, B or in which no marker of the layout is found,
  /// and what the reader and name_markers throw.
  DetectedMarkers detect(const std::string& image);

  const Markers& layout() const { return layout_; }

 private:
  Markers layout_;
  std::string layout_name_;
  MarkerDetectionOptions options_;
};

/// "; blobs set aside: 2 too small, 1 not round", or "" when none was: for reports.
std::string set_aside_text(const BlobDetection& found);

}  // namespace crease
