// SPDX-License-Identifier: Apache-2.0
// `crease apply BASE DIFF -o NORMALS`: puts a difference map onto a base normal map.
#include <fmt/format.h>

#include "cli/runtime/command.h"
#include "cli/runtime/progress.h"
#include "io/data_image_file.h"
#include "method/setting_text.h"
#include "nodes/detail/apply_detail.h"

namespace crease {
namespace {

struct ApplyOptions {
  std::string base, diff, output, neutral, channels, mode = "add";
  float strength = 1.0f;
};

void run_apply(const ApplyOptions& o, const CommandContext& context) {
  if (!o.neutral.empty() && o.mode != "rnm")
    throw_bad_input("--neutral is used by --mode rnm only; --mode add puts D on the base as it is");
  std::vector<std::filesystem::path> inputs{o.base, o.diff};
  if (!o.neutral.empty()) inputs.push_back(o.neutral);
  AtomicOutput out(o.output, inputs);
  require_exr_output(o.output, "normal maps");
  Progress progress("apply", o.neutral.empty() ? 4 : 5, context.quiet);

  const ImageFile base = read_vector_image(o.base, o.channels);
  progress.step(fmt::format("read {}", o.base));
  const ImageFile diff = read_vector_image(o.diff);
  require_same_window(base, o.base, diff, o.diff);
  progress.step(fmt::format("read {}", o.diff));
  ImageFile neutral;
  if (!o.neutral.empty()) {
    neutral = read_vector_image(o.neutral, o.channels);
    require_same_window(base, o.base, neutral, o.neutral);
    progress.step(fmt::format("read {}", o.neutral));
  }

  const Rect window = base.pixels.bounds();
  Image result(window, 4);
  ApplyDetailOptions options;
  options.strength = o.strength;
  options.mode = o.mode == "rnm" ? DetailMode::Rnm : DetailMode::Add;
  apply_detail(result, base.pixels, diff.pixels, neutral.pixels, window, options);
  progress.step(fmt::format("{} detail, strength {}", o.mode, o.strength));
  write_vector_image(out, result, base.header, context.command_line);
  progress.step(fmt::format("wrote {}", o.output));
}

}  // namespace

void add_apply_command(CLI::App& app, CommandContext& context) {
  auto o = std::make_shared<ApplyOptions>();
  CLI::App* sub =
      app.add_subcommand("apply", "Put a difference map onto a base normal map (add or rnm)");
  sub->add_option("base", o->base, "Base normal map (EXR, RGB = xyz, A = valid)")->required();
  sub->add_option("diff", o->diff, "Difference map (RGB = D, A = validity), the same data window")
      ->required();
  sub->add_option("-o,--output", o->output, "Normal map to write (float EXR)")->required();
  sub->add_option("--strength", o->strength, setting_text::kStrength)->capture_default_str();
  sub->add_option("--mode", o->mode, setting_text::kDetailMode)
      ->check(CLI::IsMember({"add", "rnm"}))
      ->capture_default_str();
  sub->add_option("--neutral", o->neutral,
                  "rnm: the neutral normals D was measured against (default: the base itself)");
  sub->add_option("--channels", o->channels,
                  "Channels or layer holding the base (and neutral) normals, e.g. 'N' (default: "
                  "R,G,B[,A])");
  sub->callback([o, &context] { run_apply(*o, context); });
}

}  // namespace crease
