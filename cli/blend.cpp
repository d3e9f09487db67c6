// SPDX-License-Identifier: Apache-2.0
// `crease blend EXAMPLES.json --weights W.json -o DIFF`: a difference map synthesized from the
// expression space's examples, Σ c_i D_i (per region when the weights file has regions).
#include <cstdint>

#include <fmt/format.h>

#include "cli/command.h"
#include "cli/example_solver.h"
#include "cli/progress.h"
#include "io/data_image_file.h"
#include "io/examples_file.h"
#include "io/marker_file.h"
#include "io/weights_file.h"
#include "nodes/blend_detail.h"

namespace crease {
namespace {

// Soft masks from 8-bit files sum to 1 only within their quantization (1/255 per mask).
constexpr double kMaskSumTolerance = 0.01;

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

/// Example i's column (weights[i + 1]; [0] is the neutral's) restricted to the maps in `used`.
std::vector<float> used_weights(const WeightVector& v, const std::vector<std::size_t>& used) {
  std::vector<float> w;
  for (std::size_t i : used) w.push_back(float(v.values[i + 1]));
  return w;
}

void check_regions(const BlendOptions& o, const ExampleSet& set, const Weights& weights) {
  if (set.regions.size() != weights.regions.size())
    throw_bad_input(fmt::format("{}: has weights for {} region(s) but {} defines {}", o.weights,
                                weights.regions.size(), o.examples, set.regions.size()));
  for (std::size_t r = 0; r < set.regions.size(); ++r)
    if (!weights.regions[r].mask.empty() && weights.regions[r].mask != set.regions[r].mask)
      throw_bad_input(fmt::format(
          "{}: regions[{}] was solved for the mask \"{}\" but region {} of {} is \"{}\"", o.weights,
          r, weights.regions[r].mask, r, o.examples, set.regions[r].mask));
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
  require_exr_output(o.output);

  const Weights weights = blend_weights(o, set);
  const bool regional = !weights.regions.empty();
  if (regional) check_regions(o, set, weights);
  std::vector<const WeightVector*> vectors;
  if (regional)
    for (const WeightVector& v : weights.regions) vectors.push_back(&v);
  else
    vectors.push_back(&weights.global);
  std::vector<std::size_t> used;  // the examples some vector weights: only their maps are read
  for (std::size_t i = 0; i < set.examples.size(); ++i)
    for (const WeightVector* v : vectors)
      if (v->values[i + 1] != 0) {
        used.push_back(i);
        break;
      }

  Progress progress("blend", std::int64_t(4 + used.size() + (regional ? set.regions.size() : 0)),
                    context.quiet);
  progress.step(fmt::format("read {} ({} examples)", o.examples, set.examples.size()));
  progress.step(fmt::format("{} {} ({})", o.markers.empty() ? "read" : "solved for",
                            o.markers.empty() ? o.weights : o.markers,
                            regional              ? "per-region weights"
                            : set.regions.empty() ? "weights"
                                                  : "whole-face weights; it has no regions"));
  std::vector<ImageFile> maps;
  std::vector<ConstImageView> views;
  for (std::size_t i : used) {
    maps.push_back(read_detail(set, i));
    progress.step(fmt::format("read {}", set.examples[i].detail_file.string()));
  }
  for (const ImageFile& m : maps) views.push_back(m.pixels);

  const Rect window = set.data_window;
  Image result(window, 4);
  if (regional) {
    std::vector<Image> masks;
    std::vector<ConstImageView> mask_views;
    for (std::size_t r = 0; r < set.regions.size(); ++r) {
      masks.push_back(read_region_mask(set, r));
      progress.step(fmt::format("read {}", set.regions[r].mask_file.string()));
    }
    for (const Image& m : masks) mask_views.push_back(m);
    if (double error = region_mask_sum_error(mask_views, window); error > kMaskSumTolerance)
      throw_bad_input(fmt::format(
          "{}: the region masks sum to 1 ± {:.3g} where they are non-zero; they must sum to 1 "
          "(within {}) so that the regions' detail adds up",
          o.examples, error, kMaskSumTolerance));
    RegionalBlendOptions options;
    for (const WeightVector* v : vectors) options.weights.push_back(used_weights(*v, used));
    blend_detail_regions(result, views, mask_views, window, options);
  } else {
    blend_detail(result, views, window, {used_weights(weights.global, used)});
  }
  progress.step(fmt::format("blend of {} map(s){}", used.size(),
                            regional ? fmt::format(" in {} regions", set.regions.size()) : ""));
  write_vector_image(out, result, set.examples.front().detail_header, context.command_line);
  progress.step(fmt::format("wrote {}", o.output));
}

}  // namespace

void add_blend_command(CLI::App& app, CommandContext& context) {
  auto o = std::make_shared<BlendOptions>();
  CLI::App* sub = app.add_subcommand(
      "blend", "Synthesize a difference map from the expression space: sum of c_i D_i");
  sub->add_option("examples", o->examples, "EXAMPLES.json (the expression space)")->required();
  sub->add_option("--weights", o->weights,
                  "WEIGHTS.json: {\"weights\": {\"neutral\": c0, \"NAME\": c1, ...}} (with "
                  "\"regions\": one blend per region mask)");
  sub->add_option("--markers", o->markers,
                  "Markers CSV to solve the weights for (as crease solve does), instead of "
                  "--weights")
      ->excludes("--weights");
  sub->add_flag("--similarity", o->similarity,
                "With --markers: stabilize with rigid motion plus uniform scale")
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
