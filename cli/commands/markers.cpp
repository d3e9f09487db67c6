// SPDX-License-Identifier: Apache-2.0
// `crease markers detect IMAGE --layout REF.csv -o MARKERS2D.csv`: coloured dot markers found in
// a photo (chroma score, blobs, sub-pixel centroids) and named after a reference layout; with
// --frames, tracked: each frame's markers are the next frame's layout.
#include <array>

#include <fmt/format.h>

#include "cli/runtime/command.h"
#include "cli/runtime/number_checks.h"
#include "cli/runtime/progress.h"
#include "io/frame_set.h"
#include "io/marker_file.h"
#include "method/working_photo.h"
#include "nodes/capture/blob_detection.h"
#include "nodes/capture/marker_naming.h"
#include "nodes/capture/marker_score.h"
#include "nodes/error.h"

namespace crease {
namespace {

struct DetectOptions {
  std::string image, layout, output, frames, colorspace;
  std::vector<float> colour{0.0f, 1.0f, 0.0f};
  BlobOptions blobs;
  MarkerNamingOptions naming;
};

std::string set_aside(const BlobDetection& found) {
  std::vector<std::string> parts;
  if (found.too_small) parts.push_back(fmt::format("{} too small", found.too_small));
  if (found.too_large) parts.push_back(fmt::format("{} too large", found.too_large));
  if (found.not_round) parts.push_back(fmt::format("{} not round", found.not_round));
  if (found.unmeasurable)
    parts.push_back(fmt::format("{} at the edge or without background", found.unmeasurable));
  return parts.empty() ? "" : fmt::format("; blobs set aside: {}", fmt::join(parts, ", "));
}

void run_detect(const DetectOptions& o, const CommandContext& context) {
  const bool sequence = !o.frames.empty();
  if (sequence && (!has_frame_token(o.image) || !has_frame_token(o.output)))
    throw_bad_input(fmt::format(
        "markers detect --frames {}: the image ({}) and output ({}) paths need a frame token "
        "(####, @, %04d or $F4)",
        o.frames, o.image, o.output));
  if (!sequence && (has_frame_token(o.image) || has_frame_token(o.output)))
    throw_bad_input(
        fmt::format("markers detect: {} has a frame token; give the frames with --frames SET",
                    has_frame_token(o.image) ? o.image : o.output));
  const std::vector<int> frames = sequence ? parse_frame_set(o.frames) : std::vector<int>{0};

  Markers layout = read_marker_file(o.layout);
  std::string layout_name = o.layout;
  Progress progress("markers detect", std::int64_t(frames.size()), context.quiet);
  MarkerNamingOptions naming = o.naming;
  for (int frame : frames) {
    const std::string image = sequence ? expand_frame_path(o.image, frame) : o.image;
    const std::string output = sequence ? expand_frame_path(o.output, frame) : o.output;
    AtomicOutput out(output, {image, o.layout});
    const ImageFile photo = read_working_photo(image, o.colorspace, "", std::nullopt);
    if (photo.pixels.channels() < 3)
      throw_bad_input(fmt::format("{}: has {} channel{}; coloured markers need R, G, B", image,
                                  photo.pixels.channels(),
                                  photo.pixels.channels() == 1 ? "" : "s"));
    const Rect bounds = photo.pixels.bounds();
    Image score(bounds, 1);
    marker_score(
        score, photo.pixels, bounds,
        {working_colour(photo.header, o.colorspace, {o.colour[0], o.colour[1], o.colour[2]})});
    const BlobDetection found = detect_blobs(score, bounds, o.blobs);
    std::vector<Eigen::Vector2d> centres;
    for (const Blob& b : found.blobs) centres.push_back(b.centre);
    const NamedMarkers named = name_markers(layout, centres, naming, layout_name);
    if (named.named.size() == 0)
      throw_bad_input(fmt::format(
          "{}: no marker of {} was found among {} blob{}{} (check --color, --threshold and the "
          "area limits)",
          image, layout_name, found.blobs.size(), found.blobs.size() == 1 ? "" : "s",
          set_aside(found)));
    write_marker_file(out, named.named);
    fmt::print(stderr,
               "markers detect: {}: {} of {} named (fit RMS {:.3f} px), {} extra blob{} "
               "ignored{}{}\n",
               image, named.named.size(), layout.size(), named.rms_residual, named.extra,
               named.extra == 1 ? "" : "s",
               named.unmatched.empty()
                   ? ""
                   : fmt::format("; not found: {}", fmt::join(named.unmatched, ", ")),
               set_aside(found));
    progress.step(fmt::format("{}{} markers -> {}", sequence ? fmt::format("frame {} ", frame) : "",
                              named.named.size(), output));
    // Tracking: this frame's positions (predicted for the markers it lacks) name the next.
    layout = named.tracked;
    layout_name = fmt::format("the markers of {}", image);
    naming.track = true;
  }
}

}  // namespace

void add_markers_command(CLI::App& app, CommandContext& context) {
  CLI::App* markers = app.add_subcommand("markers", "Marker detection in photos");
  markers->require_subcommand(1);
  auto o = std::make_shared<DetectOptions>();
  CLI::App* sub = markers->add_subcommand(
      "detect",
      "Finds coloured dot markers in a photo and names them after a reference layout; with "
      "--frames, tracks them from frame to frame");
  sub->add_option("image", o->image, "Photo (any format; with --frames, a path with a frame token)")
      ->required();
  sub->add_option("--layout", o->layout,
                  "Markers CSV (name,x,y) of a reference photo of the same view: the names")
      ->required();
  sub->add_option("-o,--output", o->output,
                  "2D markers CSV to write (pixels, centres at +0.5); with --frames, a path with "
                  "a frame token")
      ->required();
  sub->add_option(
         "--color", o->colour,
         "Marker colour R,G,B as the photo stores it (0..1 for 8/16-bit files; pick it "
         "from the photo); its chroma (colour minus its grey level) counts, so a pixel of that "
         "chroma scores 1 against --threshold")
      ->delimiter(',')
      ->expected(3)
      ->capture_default_str();
  sub->add_option("--threshold", o->blobs.threshold,
                  "Score (0 grey .. 1 the marker colour) above which a pixel is part of a dot")
      ->capture_default_str();
  sub->add_option("--min-area", o->blobs.min_area, "Smallest dot, pixels above the threshold")
      ->check(kPositive)
      ->capture_default_str();
  sub->add_option("--max-area", o->blobs.max_area, "Largest dot, pixels above the threshold")
      ->check(kPositive)
      ->capture_default_str();
  sub->add_option("--min-roundness", o->blobs.min_roundness,
                  "Smallest minor/major axis ratio of a dot (1 round, 0 a line)")
      ->check(in_range(0.0, 1.0))
      ->capture_default_str();
  sub->add_option("--margin", o->blobs.margin,
                  "Pixels around a dot whose soft edge joins its centroid (about 2x the blur)")
      ->check(kNonNegative)
      ->capture_default_str();
  sub->add_option("--gate", o->naming.gate,
                  "A dot names a marker within this fraction of the marker's distance to its "
                  "nearest neighbour (at most 0.5)")
      ->check(in_range(0.0, 0.5))
      ->capture_default_str();
  sub->add_option("--max-rotation", o->naming.max_rotation_deg,
                  "Largest image rotation of the photo against the layout, degrees")
      ->check(kNonNegative)
      ->capture_default_str();
  sub->add_option("--frames", o->frames, "Frame set, e.g. 1001-1100, 1-100x2, 1,5,10-20");
  sub->add_option("--colorspace", o->colorspace,
                  "Colour space of the photo (default: declared, else sRGB for 8/16-bit files)");
  sub->callback([o, &context] { run_detect(*o, context); });
}

}  // namespace crease
