// SPDX-License-Identifier: Apache-2.0
#include "plugin/support/effect_definition.h"

#include <algorithm>

#include "plugin/support/host.h"
#include "plugin/support/status.h"

namespace crease::ofx {

EffectDescriptor::EffectDescriptor(OfxImageEffectHandle handle) : handle_(handle) {
  OfxPropertySetHandle props = nullptr;
  check(suites().effect->getPropertySet(handle, &props), "getPropertySet");
  props_ = PropertySet(props);
}

PropertySet EffectDescriptor::add_clip(const char* name,
                                       std::initializer_list<const char*> components, bool optional,
                                       bool tiles) const {
  OfxPropertySetHandle props = nullptr;
  check(suites().effect->clipDefine(handle_, name, &props), "clipDefine", name);
  PropertySet clip(props);
  clip.set_strings(kOfxImageEffectPropSupportedComponents, components);
  clip.set_int(kOfxImageClipPropOptional, optional ? 1 : 0);
  clip.set_int(kOfxImageEffectPropSupportsTiles, tiles ? 1 : 0);
  clip.set_int(kOfxImageEffectPropTemporalClipAccess, 0);
  return clip;
}

PropertySet EffectDescriptor::add_mask_clip(const char* name) const {
  // Masks are Alpha where the host has it; its alpha channel of RGBA otherwise.
  PropertySet clip =
      host_capabilities().has_component(kOfxImageComponentAlpha)
          ? add_clip(name, {kOfxImageComponentAlpha, kOfxImageComponentRGBA}, /*optional=*/true)
          : add_clip(name, {kOfxImageComponentRGBA}, /*optional=*/true);
  clip.set_int(kOfxImageClipPropIsMask, 1);
  return clip;
}

void EffectDescriptor::add_output_clip() const {
  add_clip(kOfxImageEffectOutputClipName, {kOfxImageComponentRGBA}, false);
}

ParamDefiner EffectDescriptor::params() const {
  OfxParamSetHandle set = nullptr;
  check(suites().effect->getParamSet(handle_, &set), "getParamSet");
  return ParamDefiner(set);
}

std::vector<std::string> contexts(const EffectDefinition& node) {
  if (node.filter) return {kOfxImageEffectContextGeneral, kOfxImageEffectContextFilter};
  return {kOfxImageEffectContextGeneral};
}

void describe_effect(const EffectDescriptor& d, const EffectDefinition& node) {
  const std::vector<std::string> offered = contexts(node);
  if (std::none_of(offered.begin(), offered.end(), [](const std::string& c) {
        return host_capabilities().has_context(c.c_str());
      })) {
    std::string names;
    for (const std::string& c : offered) names += (names.empty() ? "" : ", ") + c;
    throw HostError(kOfxStatErrMissingHostFeature, "the host offers none of the contexts " +
                                                       std::string(node.label) + " runs in (" +
                                                       names + ")");
  }
  const PropertySet& p = d.properties();
  p.set_string(kOfxPropLabel, node.label);
  p.set_string(kOfxPropShortLabel, node.label);
  p.set_string(kOfxPropLongLabel, std::string("Crease ") + node.label);
  p.set_string(kOfxImageEffectPluginPropGrouping, "Crease");
  p.set_string(kOfxPropPluginDescription, node.description);
  p.set_strings(kOfxImageEffectPropSupportedContexts, offered);
  p.set_strings(kOfxImageEffectPropSupportedPixelDepths,
                {kOfxBitDepthByte, kOfxBitDepthShort, kOfxBitDepthHalf, kOfxBitDepthFloat});
  p.set_int(kOfxImageEffectPropSupportsTiles, 1);
  p.set_int(kOfxImageEffectPropSupportsMultiResolution, 1);
  p.set_int(kOfxImageEffectPropSupportsMultipleClipDepths, 0);
  p.set_int(kOfxImageEffectPropSupportsMultipleClipPARs, 0);
  p.set_int(kOfxImageEffectPropTemporalClipAccess, 0);
  p.set_int(kOfxImageEffectPluginPropSingleInstance, 0);
  p.set_int(kOfxImageEffectPluginPropFieldRenderTwiceAlways, 0);
  p.set_string(kOfxImageEffectPluginRenderThreadSafety, node.thread_safety);
  // The nodes thread their renders themselves (plugin/support/host_threads.h).
  p.set_int(kOfxImageEffectPluginPropHostFrameThreading, 0);
}

}  // namespace crease::ofx
