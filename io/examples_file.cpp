// SPDX-License-Identifier: Apache-2.0
#include "io/examples_file.h"

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "io/data_image_file.h"
#include "io/json_file.h"
#include "io/marker_file.h"
#include "nodes/error.h"

namespace crease {
namespace fs = std::filesystem;

namespace {

fs::path resolve(const JsonValue& value, const fs::path& folder) {
  fs::path p = value.string("a file name (a string)");
  return p.is_absolute() ? p : folder / p;
}

std::vector<std::string> absent_from(const std::vector<std::string>& names,
                                     const std::vector<std::string>& in) {
  std::vector<std::string> absent;
  for (const std::string& n : names)
    if (std::find(in.begin(), in.end(), n) == in.end()) absent.push_back(n);
  return absent;
}

/// The example's markers in the neutral's order, after checking they are the same markers.
Markers match_neutral(const JsonValue& at, const fs::path& file, Markers markers,
                      const ExampleSet& set) {
  std::vector<std::string> missing = absent_from(set.neutral.names, markers.names);
  std::vector<std::string> extra = absent_from(markers.names, set.neutral.names);
  if (!missing.empty() || !extra.empty()) {
    std::vector<std::string> parts;
    if (!missing.empty())
      parts.push_back(fmt::format("lacks {} (the neutral has {})", fmt::join(missing, ", "),
                                  missing.size() == 1 ? "it" : "them"));
    if (!extra.empty())
      parts.push_back(fmt::format("has {}, which the neutral lacks", fmt::join(extra, ", ")));
    at.fail(fmt::format("{}: its markers do not match the neutral's ({}): it {}", file.string(),
                        set.neutral_markers_file.string(), fmt::join(parts, "; it ")));
  }
  if (markers.dimensions() != set.neutral.dimensions())
    at.fail(fmt::format("{}: holds {}D markers but the neutral ({}) holds {}D", file.string(),
                        markers.dimensions(), set.neutral_markers_file.string(),
                        set.neutral.dimensions()));
  markers.positions = positions_by_name(markers, set.neutral.names, file.string());
  markers.names = set.neutral.names;
  return markers;
}

void require_neutral_markers(const JsonValue& at, const std::vector<std::string>& names,
                             const ExampleSet& set) {
  std::vector<std::string> unknown = absent_from(names, set.neutral.names);
  if (!unknown.empty())
    at.fail(fmt::format("the neutral ({}) has no marker{} {}", set.neutral_markers_file.string(),
                        unknown.size() == 1 ? "" : "s", fmt::join(unknown, ", ")));
}

}  // namespace

std::vector<std::string> ExampleSet::weight_names() const {
  std::vector<std::string> names{"neutral"};
  for (const Example& e : examples) names.push_back(e.name);
  return names;
}

ExampleSet read_examples_file(const fs::path& path) {
  const nlohmann::json document = read_json_file(path);
  const JsonValue root(path, document, "");
  root.require_object({"neutral", "examples", "rigid", "regions"});
  const fs::path folder = path.parent_path();
  ExampleSet set;
  set.file = path;

  const JsonValue neutral = root["neutral"];
  neutral.require_object({"markers"});
  set.neutral_markers_file = resolve(neutral["markers"], folder);
  set.neutral =
      neutral["markers"].reading([&] { return read_marker_file(set.neutral_markers_file); });

  const JsonValue examples = root["examples"];
  const std::vector<JsonValue> entries = examples.array();
  if (entries.empty())
    examples.fail("holds no examples; the expression space needs at least one besides the neutral");
  std::map<std::string, std::size_t> index_of;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const JsonValue& entry = entries[i];
    entry.require_object({"name", "markers", "detail"});
    Example e;
    e.name = entry["name"].string("a name (a string)");
    if (e.name == "neutral")
      entry["name"].fail("\"neutral\" names the neutral in weights files; choose another name");
    if (auto [it, inserted] = index_of.emplace(e.name, i); !inserted)
      entry["name"].fail(
          fmt::format("\"{}\" is also the name of examples[{}]", e.name, it->second));

    e.markers_file = resolve(entry["markers"], folder);
    Markers markers = entry["markers"].reading([&] { return read_marker_file(e.markers_file); });
    e.markers = match_neutral(entry["markers"], e.markers_file, std::move(markers), set);

    e.detail_file = resolve(entry["detail"], folder);
    e.detail_header = entry["detail"].reading([&] {
      ImageHeader h = read_headers(e.detail_file).front();
      vector_channels(h, "", e.detail_file);
      return h;
    });
    if (i == 0) {
      set.data_window = e.detail_header.data_window;
    } else if (e.detail_header.data_window != set.data_window) {
      entry["detail"].fail(fmt::format(
          "{} covers {} but {} (examples[0]) covers {}; every difference map must have the same "
          "data window",
          e.detail_file.string(), window_text(e.detail_header.data_window),
          set.examples[0].detail_file.string(), window_text(set.data_window)));
    }
    set.examples.push_back(std::move(e));
  }

  if (root.has("rigid")) {
    set.rigid = root["rigid"].string_list();
    require_neutral_markers(root["rigid"], set.rigid, set);
  }
  if (root.has("regions"))
    for (const JsonValue& entry : root["regions"].array(1)) {
      entry.require_object({"mask", "markers"});
      ExampleRegion region;
      region.mask = entry["mask"].string("a file name (a string)");
      region.mask_file = resolve(entry["mask"], folder);
      const JsonValue markers = entry["markers"];
      region.markers = markers.string_list();
      if (region.markers.empty())
        markers.fail("names no markers; a region needs markers to drive it");
      require_neutral_markers(markers, region.markers, set);
      entry["mask"].reading([&] {
        const ImageHeader h = read_headers(region.mask_file).front();
        if (!h.data_window.contains(set.data_window))
          throw_bad_input(fmt::format("{}: the mask covers {} but the difference maps cover {}",
                                      region.mask_file.string(), window_text(h.data_window),
                                      window_text(set.data_window)));
      });
      set.regions.push_back(std::move(region));
    }
  return set;
}

ImageFile read_detail(const ExampleSet& set, std::size_t index) {
  const Example& e = set.examples.at(index);
  ImageFile file = read_vector_image(e.detail_file);
  if (file.pixels.bounds() != set.data_window)
    throw_bad_input(fmt::format("{}: changed since {} was read: it now covers {}, not {}",
                                e.detail_file.string(), set.file.string(),
                                window_text(file.pixels.bounds()), window_text(set.data_window)));
  return file;
}

Image read_region_mask(const ExampleSet& set, std::size_t index) {
  const ExampleRegion& r = set.regions.at(index);
  return read_mask_image(r.mask_file, set.data_window, set.examples.front().detail_file);
}

}  // namespace crease
