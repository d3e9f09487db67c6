// SPDX-License-Identifier: Apache-2.0
// ApplyDetail: a difference map put onto a base normal map, as `crease apply` does
// (nodes/detail/apply_detail.h: add or rnm, strength, optional neutral). Mask × Mix scales the
// detail's weight per pixel (w = strength · A_detail · mask · mix), so a soft mask fades the detail
// in.
#include "method/setting_text.h"
#include "nodes/detail/apply_detail.h"
#include "nodes/error.h"
#include "nodes/image/channel_arithmetic.h"
#include "nodes/image/copy_channels.h"
#include "plugin/effects/effect_list.h"
#include "plugin/support/effect_support.h"
#include "plugin/support/host_threads.h"
#include "plugin/support/normal_channels.h"

namespace crease::ofx {
namespace {

constexpr const char* kBase = "Base";
constexpr const char* kDetail = "Detail";
constexpr const char* kNeutral = "Neutral";
constexpr const char* kMask = "Mask";
constexpr const char* kOutput = kOfxImageEffectOutputClipName;

// The parameters (then NormalChannels').
enum Mode { kAdd = 0, kRnm = 1 };
const ChoiceParam kMode{"mode", "Mode", setting_text::kDetailMode, {"add", "rnm"}, kAdd};
const DoubleParam kStrength{
    "strength", "Strength", setting_text::kStrength, 1.0, {-100, 100, 0, 2}};
const DoubleParam kMix{"mix", "Mix", "Scales the detail's weight with the mask", 1.0, {0, 1, 0, 1}};

void describe(const EffectDescriptor& d) {
  d.add_clip(kBase, {kOfxImageComponentRGBA, kOfxImageComponentRGB}, false);
  d.add_clip(kDetail, {kOfxImageComponentRGBA, kOfxImageComponentRGB}, false);
  d.add_clip(kNeutral, {kOfxImageComponentRGBA, kOfxImageComponentRGB}, true);
  d.add_mask_clip(kMask);
  d.add_output_clip();
  const ParamDefiner p = d.params().page(kControlsPage);
  p.add(kMode);
  p.add(kStrength);
  p.add(kMix);
  NormalChannels::describe(p);
}

class ApplyDetailEffect final : public Effect {
 public:
  using Effect::Effect;

  std::optional<OfxRectD> region_of_definition(const FrameArgs& a) override {
    const auto base = connected_rod(*this, kBase, a.time);
    const auto detail = connected_rod(*this, kDetail, a.time);
    if (!base || !detail) return std::nullopt;
    return intersection(*base, *detail);
  }

  std::optional<Identity> is_identity(const RenderArgs& a) override {
    const ParamValues p = params(a.time);
    if (p.get(kStrength) == 0 || p.get(kMix) == 0) return Identity{kBase, a.time};
    return std::nullopt;
  }

  void render(const RenderArgs& a) override {
    const ParamValues params = this->params(a.time);
    ApplyDetailOptions options;
    options.strength = float(params.get(kStrength));
    options.mode = params.get(kMode) == kRnm ? DetailMode::Rnm : DetailMode::Add;
    const ClipImage base = fetch_image(*this, kBase, a, a.window, true);
    const ClipImage detail = fetch_image(*this, kDetail, a, a.window, true);
    const ClipImage neutral = fetch_image(*this, kNeutral, a, a.window, false);
    const ClipImage mask = fetch_image(*this, kMask, a, a.window, false);
    if (!neutral.empty() && options.mode != DetailMode::Rnm)
      throw_bad_input("the Neutral input is used by mode rnm only; mode add puts D on the base");
    const InputPixels b(base, 0), d(detail, 0), n(neutral, 0), m(mask, 0);
    require_vectors(b, kBase);
    require_vectors(d, kDetail);
    require_vectors(n, kNeutral);
    // The base and neutral are normal maps in the node's convention, and so is its output; the
    // detail is a difference map, in Crease's.
    const NormalChannels channels = NormalChannels::from(params);
    Image b_storage, n_storage;
    const ConstImageView b_view = channels.native(b.view(), b_storage),
                         n_view = channels.native(n.view(), n_storage);

    const Rect window = to_rows(a.window, 0);
    const Rect region = covered_region(window, {&b_view, &d.view(), &n_view});
    const std::optional<Image> weight = mask_times_mix(m.mask_channel(), params.get(kMix), region);
    const Image weighted = weight ? weighted_detail(d.view(), *weight, region) : Image();
    const ConstImageView detail_view = weight ? weighted.view() : d.view();
    const ClipImage output = fetch_image(*this, kOutput, a, a.window, true);
    const OutputPixels out(output, window, 0);
    for_each_band(region, [&](const Rect& band) {
      apply_detail(out.view(), b_view, detail_view, n_view, band, options);
      if (!channels.is_native()) channels.encode(out.view(), band);
    });
    out.commit();
  }

 private:
  // The detail with A = A_detail × weight: apply_detail's weight is strength × A.
  static Image weighted_detail(const ConstImageView& detail, const Image& weight,
                               const Rect& region) {
    Image w(region, 4);
    copy_channels(w, detail, region, {{0, 1, 2, detail.channels() > 3 ? 3 : -1}, 1.0f});
    multiply_channel(w, weight, region, {3});
    return w;
  }
  std::vector<const char*> clip_names() const override {
    return {kBase, kDetail, kNeutral, kMask, kOutput};
  }
};

}  // namespace

const EffectDefinition kApplyDetailDefinition{
    "Apply Detail",
    "org.crease.ApplyDetail",
    1,  // version 1.0
    0,
    "Puts a difference map (RGB = D, A = validity) onto a base normal map, add or rnm, as "
    "`crease apply`; Mask x Mix fades the detail per pixel. Strength 0 or Mix 0 passes the "
    "base through. Vectors in camera space, never premultiplied.",
    kOfxImageEffectRenderFullySafe,
    &describe,
    [](OfxImageEffectHandle h) -> std::unique_ptr<Effect> {
      return std::make_unique<ApplyDetailEffect>(h);
    }};

}  // namespace crease::ofx
