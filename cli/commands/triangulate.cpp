// SPDX-License-Identifier: Apache-2.0
// `crease triangulate LEFT.csv RIGHT.csv --cameras CAMS.json -o MARKERS3D.csv`: stereo 2D markers
// to 3D (normalised DLT, then Levenberg–Marquardt on the reprojection error;
// nodes/capture/triangulation.h).
#include <algorithm>
#include <optional>

#include <fmt/format.h>

#include "cli/runtime/command.h"
#include "cli/runtime/progress.h"
#include "io/camera_file.h"
#include "io/marker_file.h"
#include "io/triangulation_report.h"
#include "method/stereo_markers.h"
#include "nodes/error.h"

namespace crease {
namespace {

struct TriangulateOptions {
  std::string left, right, cameras, output, report;
};

void run_triangulate(const TriangulateOptions& o, const CommandContext& context) {
  const std::vector<std::filesystem::path> inputs{o.left, o.right, o.cameras};
  AtomicOutput out(o.output, inputs);
  std::optional<AtomicOutput> report;
  if (!o.report.empty()) {
    report.emplace(o.report, inputs);
    // The markers and the report appear together or not at all.
    out.hold();
    report->hold();
  }
  Progress progress("triangulate", report ? 3 : 2, context.quiet);
  const CameraPair cameras = read_camera_pair_file(o.cameras);
  const Markers left = read_marker_file(o.left);
  require_2d_markers(left, o.left);
  const Markers right = read_marker_file(o.right);
  require_2d_markers(right, o.right);
  const StereoTriangulation result =
      triangulate_markers(left, right, cameras.left, cameras.right, o.cameras);

  for (const std::string& name : result.left_only)
    fmt::print(stderr, "triangulate: '{}' is in {} only: left out\n", name, o.left);
  for (const std::string& name : result.right_only)
    fmt::print(stderr, "triangulate: '{}' is in {} only: left out\n", name, o.right);
  for (const RejectedMarker& r : result.rejected)
    fmt::print(stderr, "triangulate: '{}' is {}: left out\n", r.name, r.reason);
  require_triangulated(result, o.left, o.right);
  std::size_t width = 6;
  for (const TriangulatedMarker& m : result.markers) width = std::max(width, m.name.size());
  fmt::print(stderr, "triangulate: {:<{}}  {:>9}  {:>9}  {:>9}  {:>9}\n", "marker", width,
             "left px", "right px", "rms px", "DLT px");
  for (const TriangulatedMarker& m : result.markers)
    fmt::print(stderr, "triangulate: {:<{}}  {:>9.4f}  {:>9.4f}  {:>9.4f}  {:>9.4f}\n", m.name,
               width, m.error_left, m.error_right, m.rms(), m.dlt_rms);
  progress.step(fmt::format("{} of {} markers triangulated", result.markers.size(),
                            result.markers.size() + result.left_only.size() +
                                result.right_only.size() + result.rejected.size()));
  write_marker_file(out, result.points);
  progress.step(fmt::format("wrote {}", o.output));
  if (report) {
    write_triangulation_report(*report, result);
    out.release();
    report->release();
    progress.step(fmt::format("wrote {}", o.report));
  }
}

}  // namespace

void add_triangulate_command(CLI::App& app, CommandContext& context) {
  auto o = std::make_shared<TriangulateOptions>();
  CLI::App* sub = app.add_subcommand(
      "triangulate",
      "3D markers from two calibrated views: linear DLT, then least-squares reprojection error");
  sub->add_option("left", o->left, "2D markers seen by the left camera (name,x,y; pixels)")
      ->required();
  sub->add_option("right", o->right, "2D markers seen by the right camera")->required();
  sub->add_option("--cameras", o->cameras, "CAMS.json: {\"left\": CAMERA, \"right\": CAMERA}")
      ->required();
  sub->add_option("-o,--output", o->output, "3D markers CSV to write (name,x,y,z; world units)")
      ->required();
  sub->add_option("--report", o->report,
                  "JSON to write with each marker's reprojection errors and what was left out");
  sub->callback([o, &context] { run_triangulate(*o, context); });
}

}  // namespace crease
