// SPDX-License-Identifier: Apache-2.0
// NormalDifference: the difference map D = N_expression − N_neutral, as `crease diff` makes it
// (nodes/detail/normal_difference.h), with the optional high-pass; Mask × Mix is `crease diff
// --mask`.
#include "method/setting_text.h"
#include "nodes/detail/normal_difference.h"
#include "plugin/effects/effect_list.h"
#include "plugin/support/effect_support.h"
#include "plugin/support/host_threads.h"
#include "plugin/support/normal_channels.h"

namespace crease::ofx {
namespace {

constexpr const char* kExpression = "Expression";
constexpr const char* kNeutral = "Neutral";
constexpr const char* kMask = "Mask";
constexpr const char* kOutput = kOfxImageEffectOutputClipName;

// The parameters (then NormalChannels').
const IntParam kHighpass{
    "highpass", "High-pass radius", setting_text::kHighpass, 0, 0, kMaxHighpassRadius, 100};
const DoubleParam kMix{"mix",
                       "Mix",
                       "Scales the validity (A) with the mask: where the detail applies",
                       1.0,
                       {0, 1, 0, 1}};

void describe(const EffectDescriptor& d) {
  d.add_clip(kExpression, {kOfxImageComponentRGBA, kOfxImageComponentRGB}, false);
  d.add_clip(kNeutral, {kOfxImageComponentRGBA, kOfxImageComponentRGB}, false);
  d.add_mask_clip(kMask);
  d.add_output_clip();
  const ParamDefiner p = d.params().page(kControlsPage);
  p.add(kHighpass);
  p.add(kMix);
  NormalChannels::describe(p);
}

class NormalDifferenceEffect final : public Effect {
 public:
  using Effect::Effect;

  std::optional<OfxRectD> region_of_definition(const FrameArgs& a) override {
    const auto e = connected_rod(*this, kExpression, a.time);
    const auto n = connected_rod(*this, kNeutral, a.time);
    if (!e || !n) return std::nullopt;
    return intersection(*e, *n);
  }

  void regions_of_interest(const FrameArgs& a, const OfxRectD& roi,
                           const RegionsOfInterest& out) override {
    const double r = footprint(a.time, a.scale) / std::min(a.scale.x, a.scale.y);
    out.set(kExpression, grown(roi, r, r));
    out.set(kNeutral, grown(roi, r, r));
    out.set(kMask, roi);
  }

  void render(const RenderArgs& a) override {
    const ParamValues params = this->params(a.time);
    const NormalDifferenceOptions options{footprint(a.time, a.scale)};
    const int r = normal_difference_footprint(options);
    const OfxRectI need{a.window.x1 - r, a.window.y1 - r, a.window.x2 + r, a.window.y2 + r};
    const ClipImage expression = fetch_image(*this, kExpression, a, need, true);
    const ClipImage neutral = fetch_image(*this, kNeutral, a, need, true);
    const ClipImage mask = fetch_image(*this, kMask, a, a.window, false);
    if (r > 0) {
      require_square_pixels(expression);
      require_square_pixels(neutral);
    }
    const InputPixels e(expression, 0), n(neutral, 0), m(mask, 0);
    require_vectors(e, kExpression);
    require_vectors(n, kNeutral);
    const NormalChannels channels = NormalChannels::from(params);
    Image e_storage, n_storage;
    const ConstImageView e_view = channels.native(e.view(), e_storage),
                         n_view = channels.native(n.view(), n_storage);

    const Rect window = to_rows(a.window, 0);
    const Rect region = covered_region(window, {&e_view, &n_view});
    const std::optional<Image> weight = mask_times_mix(m.mask_channel(), params.get(kMix), region);
    const ClipImage output = fetch_image(*this, kOutput, a, a.window, true);
    const OutputPixels out(output, window, 0);
    for_each_band(region, [&](const Rect& band) {
      normal_difference(out.view(), e_view, n_view, weight ? weight->view() : ConstImageView(),
                        band, options);
    });
    out.commit();
  }

 private:
  int footprint(OfxTime time, RenderScale scale) const {
    return scaled_pixels(params(time).get(kHighpass), scale);
  }
  std::vector<const char*> clip_names() const override {
    return {kExpression, kNeutral, kMask, kOutput};
  }
};

}  // namespace

const EffectDefinition kNormalDifferenceDefinition{
    "Normal Difference",
    "org.crease.NormalDifference",
    1,  // version 1.0
    0,
    "Difference map D = N_expression - N_neutral (RGB = D, A = validity x mask x mix), as "
    "`crease diff`. Normal maps: RGB = unit xyz in camera space (x right, y up, z toward the "
    "camera; other channel orders, signs and 0-1 packing by parameters), A = validity; never "
    "premultiplied. The difference map is in Crease's own convention.",
    kOfxImageEffectRenderFullySafe,
    &describe,
    [](OfxImageEffectHandle h) -> std::unique_ptr<Effect> {
      return std::make_unique<NormalDifferenceEffect>(h);
    }};

}  // namespace crease::ofx
