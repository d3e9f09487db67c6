// SPDX-License-Identifier: Apache-2.0
// `crease diff EXPRESSION NEUTRAL -o DIFF`: the difference map D = N_expression − N_neutral.
#include <fmt/format.h>

#include "cli/runtime/command.h"
#include "cli/runtime/number_checks.h"
#include "cli/runtime/progress.h"
#include "io/data_image_file.h"
#include "method/setting_text.h"
#include "nodes/detail/normal_difference.h"

namespace crease {
namespace {

struct DiffOptions {
  std::string expression, neutral, output, mask, channels;
  int highpass = 0;
};

void run_diff(const DiffOptions& o, const CommandContext& context) {
  std::vector<std::filesystem::path> inputs{o.expression, o.neutral};
  if (!o.mask.empty()) inputs.push_back(o.mask);
  AtomicOutput out(o.output, inputs);
  require_exr_output(o.output, "difference maps");
  Progress progress("diff", o.mask.empty() ? 4 : 5, context.quiet);

  const ImageFile expression = read_vector_image(o.expression, o.channels);
  progress.step(fmt::format("read {}", o.expression));
  const ImageFile neutral = read_vector_image(o.neutral, o.channels);
  require_same_window(expression, o.expression, neutral, o.neutral);
  progress.step(fmt::format("read {}", o.neutral));
  const Rect window = expression.pixels.bounds();
  Image mask;
  if (!o.mask.empty()) {
    mask = read_mask_image(o.mask, window, o.expression);
    progress.step(fmt::format("read {}", o.mask));
  }

  Image diff(window, 4);
  normal_difference(diff, expression.pixels, neutral.pixels, mask, window, {o.highpass});
  progress.step(o.highpass > 0 ? fmt::format("difference, high-pass radius {}", o.highpass)
                               : std::string("difference"));
  write_vector_image(out, diff, expression.header, context.command_line);
  progress.step(fmt::format("wrote {}", o.output));
}

}  // namespace

void add_diff_command(CLI::App& app, CommandContext& context) {
  auto o = std::make_shared<DiffOptions>();
  CLI::App* sub = app.add_subcommand(
      "diff", "Difference map D = N_expression - N_neutral (RGB = D, A = validity x mask)");
  sub->add_option("expression", o->expression, "Expression normal map (EXR, RGB = xyz, A = valid)")
      ->required();
  sub->add_option("neutral", o->neutral, "Neutral normal map, the same data window")->required();
  sub->add_option("-o,--output", o->output, "Difference map to write (float EXR)")->required();
  sub->add_option("--mask", o->mask,
                  "Where the detail applies: the file's first channel, soft (0..1), covering the "
                  "maps");
  sub->add_option("--highpass", o->highpass, setting_text::kHighpass)
      ->check(in_range(0, kMaxHighpassRadius))
      ->capture_default_str();
  sub->add_option("--channels", o->channels,
                  "Channels or layer holding the normals, e.g. 'N' or 'N.x,N.y,N.z' (default: "
                  "R,G,B[,A])");
  sub->callback([o, &context] { run_diff(*o, context); });
}

}  // namespace crease
