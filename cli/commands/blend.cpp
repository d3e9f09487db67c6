// SPDX-License-Identifier: Apache-2.0
// `crease blend EXAMPLES.json --weights W.json -o DIFF`: a difference map synthesized from the
// expression space's examples, Σ c_i D_i (per region when the weights file has regions).
#include <cstdint>

#include <fmt/format.h>

#include "cli/runtime/command.h"
#include "cli/runtime/progress.h"
#include "io/data_image_file.h"
#include "io/examples_file.h"
#include "io/marker_file.h"
#include "io/weights_file.h"
#include "method/expression_blend.h"
#include "method/expression_solve.h"
#include "method/setting_text.h"

namespace crease {
namespace {

struct BlendOptions {
  std::string examples, weights, markers, output;
  bool normalize = false, similarity = false;
};

/// The weights to blend with: read from --weights, or solved from --markers exactly as
/// `crease solve` solves them.
Weights blend_weights(const BlendOptions& o, const ExampleSet& set) {
  if (!o.markers.empty())
    return ExampleSolver(set, o.similarity).solve(read_marker_file(o.markers), o.markers).weights;
  return read_weights_file(o.weights, set.weight_names(), {o.normalize});
}

void run_blend(const BlendOptions& o, const CommandContext& context) {
  const ExampleSet set = read_examples_file(o.examples);
  std::vector<std::filesystem::path> inputs{o.examples, o.markers.empty() ? o.weights : o.markers,
                                            set.neutral_markers_file};
  for (const Example& e : set.examples) {
    inputs.push_back(e.markers_file);
    inputs.push_back(e.detail_file);
  }
  for (const ExampleRegion& r : set.regions) inputs.push_back(r.mask_file);
  AtomicOutput out(o.output, inputs);
  require_exr_output(o.output, "difference maps");

  const Weights weights = blend_weights(o, set);
  const BlendPlan plan = plan_blend(set, weights, o.weights);
  const bool regional = plan.regional;

  Progress progress("blend",
                    std::int64_t(4 + plan.used.size() + (regional ? set.regions.size() : 0)),
                    context.quiet);
  progress.step(fmt::format("read {} ({} examples)", o.examples, set.examples.size()));
  progress.step(fmt::format("{} {} ({})", o.markers.empty() ? "read" : "solved for",
                            o.markers.empty() ? o.weights : o.markers,
                            regional              ? "per-region weights"
                            : set.regions.empty() ? "weights"
                                                  : "whole-face weights; it has no regions"));
  const BlendInputs read = read_blend_inputs(
      set, plan, o.examples, [&](const std::string& file) { progress.step("read " + file); });
  const Rect window = set.data_window;
  Image result(window, 4);
  blend_examples(result, plan, read.map_views, read.mask_views, window);
  progress.step(fmt::format("blend of {} map(s){}", plan.used.size(),
                            regional ? fmt::format(" in {} regions", set.regions.size()) : ""));
  write_vector_image(out, result, set.examples.front().detail_header, context.command_line);
  progress.step(fmt::format("wrote {}", o.output));
}

}  // namespace

void add_blend_command(CLI::App& app, CommandContext& context) {
  auto o = std::make_shared<BlendOptions>();
  CLI::App* sub = app.add_subcommand(
      "blend", "Synthesize a difference map from the expression space: sum of c_i D_i");
  sub->add_option("examples", o->examples, setting_text::kExamplesFile)->required();
  sub->add_option("--weights", o->weights,
                  "WEIGHTS.json: {\"weights\": {\"neutral\": c0, \"NAME\": c1, ...}} (with "
                  "\"regions\": one blend per region mask)");
  sub->add_option(
         "--markers", o->markers,
         std::string(setting_text::kMarkersFile) + " (as crease solve does), instead of --weights")
      ->excludes("--weights");
  sub->add_flag("--similarity", o->similarity,
                std::string(setting_text::kSimilarity) + "; with --markers")
      ->needs("--markers");
  sub->add_option("-o,--output", o->output, "Difference map to write (float EXR)")->required();
  sub->add_flag("--normalize", o->normalize,
                "Rescale weights to sum to 1 instead of rejecting ones that do not");
  sub->callback([o, &context] {
    if (o->weights.empty() == o->markers.empty())
      throw_bad_input(
          "blend: give the weights (--weights W.json) or markers to solve them for "
          "(--markers M.csv)");
    run_blend(*o, context);
  });
}

}  // namespace crease
