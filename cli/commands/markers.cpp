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
#include "method/marker_detection.h"
#include "nodes/error.h"

namespace crease {
namespace {

struct DetectOptions {
  std::string image, layout, output, frames;
  std::vector<float> colour{0.0f, 1.0f, 0.0f};
  MarkerDetectionOptions detection;
};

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

  MarkerDetectionOptions detection = o.detection;
  detection.colour = {o.colour[0], o.colour[1], o.colour[2]};
  MarkerTracker tracker(read_marker_file(o.layout), o.layout, detection);
  Progress progress("markers detect", std::int64_t(frames.size()), context.quiet);
  for (int frame : frames) {
    const std::string image = sequence ? expand_frame_path(o.image, frame) : o.image;
    const std::string output = sequence ? expand_frame_path(o.output, frame) : o.output;
    AtomicOutput out(output, {image, o.layout});
    const int layout_size = tracker.layout().size();
    const DetectedMarkers detected = tracker.detect(image);
    const NamedMarkers& named = detected.named;
    write_marker_file(out, named.named);
    fmt::print(stderr,
               "markers detect: {}: {} of {} named (fit RMS {:.3f} px), {} extra blob{} "
               "ignored{}{}\n",
               image, named.named.size(), layout_size, named.rms_residual, named.extra,
               named.extra == 1 ? "" : "s",
               named.unmatched.empty()
                   ? ""
                   : fmt::format("; not found: {}", fmt::join(named.unmatched, ", ")),
               set_aside_text(detected.found));
    progress.step(fmt::format("{}{} markers -> {}", sequence ? fmt::format("frame {} ", frame) : "",
                              named.named.size(), output));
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
  sub->add_option("--threshold", o->detection.blobs.threshold,
                  "Score (0 grey .. 1 the marker colour) above which a pixel is part of a dot")
      ->capture_default_str();
  sub->add_option("--min-area", o->detection.blobs.min_area,
                  "Smallest dot, pixels above the threshold")
      ->check(kPositive)
      ->capture_default_str();
  sub->add_option("--max-area", o->detection.blobs.max_area,
                  "Largest dot, pixels above the threshold")
      ->check(kPositive)
      ->capture_default_str();
  sub->add_option("--min-roundness", o->detection.blobs.min_roundness,
                  "Smallest minor/major axis ratio of a dot (1 round, 0 a line)")
      ->check(in_range(0.0, 1.0))
      ->capture_default_str();
  sub->add_option("--margin", o->detection.blobs.margin,
                  "Pixels around a dot whose soft edge joins its centroid (about 2x the blur)")
      ->check(kNonNegative)
      ->capture_default_str();
  sub->add_option("--gate", o->detection.naming.gate,
                  "A dot names a marker within this fraction of the marker's distance to its "
                  "nearest neighbour (at most 0.5)")
      ->check(in_range(0.0, 0.5))
      ->capture_default_str();
  sub->add_option("--max-rotation", o->detection.naming.max_rotation_deg,
                  "Largest image rotation of the photo against the layout, degrees")
      ->check(kNonNegative)
      ->capture_default_str();
  sub->add_option("--frames", o->frames, "Frame set, e.g. 1001-1100, 1-100x2, 1,5,10-20");
  sub->add_option("--colorspace", o->detection.colorspace,
                  "Colour space of the photo (default: declared, else sRGB for 8/16-bit files)");
  sub->callback([o, &context] { run_detect(*o, context); });
}

}  // namespace crease
