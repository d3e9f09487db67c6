// SPDX-License-Identifier: Apache-2.0
// `crease sample-capture --out DIR`: writes Crease's own sample capture (sample/): a procedural
// face photographed by the renderer, with the truth the demo measures against.
#include "sample/sample_capture.h"

#include <fmt/format.h>

#include "cli/runtime/command.h"
#include "cli/runtime/number_checks.h"
#include "cli/runtime/progress.h"
#include "io/atomic_directory.h"
#include "sample/capture_files.h"

namespace crease {
namespace {

struct SampleCaptureCommandOptions {
  std::string out;
  sample::SampleCaptureOptions capture;
};

void run_sample_capture(const SampleCaptureCommandOptions& o, const CommandContext& context) {
  AtomicDirectory folder(o.out, sample::files::kManifest);
  Progress progress("sample-capture", sample::sample_capture_steps(), context.quiet);
  sample::write_sample_capture(folder.temporary(), o.capture, context.command_line,
                               [&](const std::string& what) { progress.step(what); });
  folder.commit();
}

}  // namespace

void add_sample_capture_command(CLI::App& app, CommandContext& context) {
  auto o = std::make_shared<SampleCaptureCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "sample-capture",
      "Write Crease's sample capture: a procedural face with markers, neutral and five "
      "expressions photographed front, left and right by the renderer under calibrated lights, "
      "and their ground truth");
  sub->add_option("--out", o->out,
                  "Folder to write (must not exist, be empty, or be an earlier sample capture, "
                  "which is replaced)")
      ->required();
  sub->add_option("--photo-size", o->capture.photo_size, "Photos are N x N pixels")
      ->check(in_range(64, 4096))
      ->capture_default_str();
  sub->add_option("--uv-size", o->capture.uv_size, "The true detail maps are N x N texels")
      ->check(in_range(32, 4096))
      ->capture_default_str();
  sub->add_option("--samples", o->capture.samples, "Samples per pixel of every photo")
      ->check(in_range(1, 1024))
      ->capture_default_str();
  sub->callback([o, &context] { run_sample_capture(*o, context); });
}

}  // namespace crease
