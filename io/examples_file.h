// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/image_file.h"
#include "nodes/capture/markers.h"

namespace crease {

/// One example of the expression space: its markers and its difference map.
struct Example {
  std::string name;
  std::filesystem::path markers_file;  ///< resolved against the EXAMPLES.json folder
  std::filesystem::path detail_file;   ///< resolved likewise
  Markers markers;                     ///< rows in the neutral's order (matched by name)
  ImageHeader detail_header;           ///< the difference map's header; pixels: read_detail()
};

/// A region (optional): a soft mask and the markers that drive its weights.
struct ExampleRegion {
  std::string mask;  ///< as EXAMPLES.json writes it (what WEIGHTS.json records)
  std::filesystem::path mask_file;
  std::vector<std::string> markers;
};

/// An EXAMPLES.json (docs/formats/examples.md), read and checked:
///
///     {"neutral": {"markers": "neutral.csv"},
///      "examples": [{"name": "brow_raise", "markers": "brow_raise.csv",
///                    "detail": "brow_raise_diff.exr"}, ...],
///      "rigid": ["nose_bridge", ...],
///      "regions": [{"mask": "forehead.exr", "markers": ["brow_l", ...]}, ...]}
///
/// "rigid" and "regions" are optional. The neutral's detail is zero, so it has no map; its name
/// in a weights file is "neutral".
struct ExampleSet {
  std::filesystem::path file;
  std::filesystem::path neutral_markers_file;
  Markers neutral;
  std::vector<Example> examples;
  std::vector<std::string> rigid;  ///< markers that move with the head only
  std::vector<ExampleRegion> regions;
  Rect data_window;  ///< every difference map's (they must agree)

  /// "neutral", then the example names: the order of a weight vector.
  std::vector<std::string> weight_names() const;
};

/// Reads an EXAMPLES.json. Paths are relative to its folder (absolute ones are kept). Markers
/// files are read at once (they are small, and the names must be checked), difference maps only
/// as far as their headers: a solve needs no pixels, a blend only the maps it weights, and 30
/// examples of 4096×4096 would be 8 GiB. Throws BadInput naming the file and the place:
/// line:column for invalid JSON; the JSON path ("examples[2].detail") for a missing or
/// mistyped key, an unknown key, no examples, a repeated example name or one named "neutral", a
/// missing or unreadable markers or detail file (naming it too), a markers file whose names
/// differ from the neutral's (listing the missing and the extra names) or whose dimension does,
/// a detail map whose data window differs from the first's (naming both files), rigid or region
/// marker names the neutral lacks (listing them), and a region mask that does not cover the maps.
ExampleSet read_examples_file(const std::filesystem::path& path);

/// The difference map of example `index` (RGBA, as read_vector_image()).
ImageFile read_detail(const ExampleSet& set, std::size_t index);

/// The mask of region `index` (one channel, covering set.data_window).
Image read_region_mask(const ExampleSet& set, std::size_t index);

}  // namespace crease
