// SPDX-License-Identifier: Apache-2.0
#include "plugin/support/effect.h"

#include "plugin/support/host.h"
#include "plugin/support/status.h"

namespace crease::ofx {

void RegionsOfInterest::set(const std::string& clip, const OfxRectD& r) const {
  const std::string name = kOfxImageClipPropRoIPrefix + clip;
  out_.set_doubles(name.c_str(), {r.x1, r.y1, r.x2, r.y2});
}

Effect::Effect(OfxImageEffectHandle handle) : handle_(handle) {
  check(suites().effect->getParamSet(handle, &params_), "getParamSet");
}

void Effect::clip_preferences(const PropertySet& out) {
  for (const char* name : clip_names()) {
    const std::string depth = std::string(kOfxImageClipPropDepthPrefix) + name;
    out.set_string(depth.c_str(), kOfxBitDepthFloat);
  }
  const std::string output =
      std::string(kOfxImageClipPropComponentsPrefix) + kOfxImageEffectOutputClipName;
  out.set_string(output.c_str(), kOfxImageComponentRGBA);
  out.set_string(kOfxImageEffectPropPreMultiplication, kOfxImageUnPreMultiplied);
}

ParamValues Effect::params(OfxTime time) const {
  return ParamValues(params_, time);
}

void Effect::throw_if_aborted() const {
  if (suites().effect->abort && suites().effect->abort(handle_)) throw RenderAborted{};
}

}  // namespace crease::ofx
