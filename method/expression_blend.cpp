// SPDX-License-Identifier: Apache-2.0
#include "method/expression_blend.h"

#include <fmt/format.h>

#include "nodes/detail/blend_detail.h"
#include "nodes/error.h"

namespace crease {
namespace {

// Soft masks from 8-bit files sum to 1 only within their quantization (1/255 per mask).
constexpr double kMaskSumTolerance = 0.01;

void check_regions(const ExampleSet& set, const Weights& weights, const std::string& file) {
  if (set.regions.size() != weights.regions.size())
    throw_bad_input(fmt::format("{}: has weights for {} region(s) but {} defines {}", file,
                                weights.regions.size(), set.file.string(), set.regions.size()));
  for (std::size_t r = 0; r < set.regions.size(); ++r)
    if (!weights.regions[r].mask.empty() && weights.regions[r].mask != set.regions[r].mask)
      throw_bad_input(fmt::format(
          "{}: regions[{}] was solved for the mask \"{}\" but region {} of {} is \"{}\"", file, r,
          weights.regions[r].mask, r, set.file.string(), set.regions[r].mask));
}

}  // namespace

BlendPlan plan_blend(const ExampleSet& set, const Weights& weights,
                     const std::string& weights_file) {
  BlendPlan plan;
  plan.regional = !weights.regions.empty();
  if (plan.regional) check_regions(set, weights, weights_file);
  std::vector<const WeightVector*> vectors;
  if (plan.regional)
    for (const WeightVector& v : weights.regions) vectors.push_back(&v);
  else
    vectors.push_back(&weights.global);
  for (std::size_t i = 0; i < set.examples.size(); ++i)
    for (const WeightVector* v : vectors)
      if (v->values[i + 1] != 0) {
        plan.used.push_back(i);
        break;
      }
  for (const WeightVector* v : vectors) {
    std::vector<float> w;
    for (std::size_t i : plan.used) w.push_back(float(v->values[i + 1]));
    plan.weights.push_back(std::move(w));
  }
  return plan;
}

void check_region_masks(std::span<const ConstImageView> masks, const Rect& window,
                        const std::string& examples_file) {
  if (double error = region_mask_sum_error(masks, window); error > kMaskSumTolerance)
    throw_bad_input(fmt::format(
        "{}: the region masks sum to 1 ± {:.3g} where they are non-zero; they must sum to 1 "
        "(within {}) so that the regions' detail adds up",
        examples_file, error, kMaskSumTolerance));
}

void blend_examples(const ImageView& dst, const BlendPlan& plan,
                    std::span<const ConstImageView> maps, std::span<const ConstImageView> masks,
                    const Rect& region) {
  if (plan.regional)
    blend_detail_regions(dst, maps, masks, region, {plan.weights});
  else
    blend_detail(dst, maps, region, {plan.weights.front()});
}

BlendInputs read_blend_inputs(const ExampleSet& set, const BlendPlan& plan,
                              const std::string& examples_file,
                              const std::function<void(const std::string& file)>& on_read) {
  BlendInputs inputs;
  for (std::size_t i : plan.used) {
    inputs.maps.push_back(read_detail(set, i));
    if (on_read) on_read(set.examples[i].detail_file.string());
  }
  for (const ImageFile& m : inputs.maps) inputs.map_views.push_back(m.pixels);
  if (plan.regional) {
    for (std::size_t r = 0; r < set.regions.size(); ++r) {
      inputs.masks.push_back(read_region_mask(set, r));
      if (on_read) on_read(set.regions[r].mask_file.string());
    }
    for (const Image& m : inputs.masks) inputs.mask_views.push_back(m);
    check_region_masks(inputs.mask_views, set.data_window, examples_file);
  }
  return inputs;
}

}  // namespace crease
