// SPDX-License-Identifier: Apache-2.0
// The bundle's exported entry points and the action dispatch, behind one exception barrier:
// nothing thrown inside the plug-in crosses mainEntry; failures become a status and a message
// the host shows.
#include <algorithm>
#include <array>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "nodes/error.h"
#include "plugin/effects/effect_list.h"
#include "plugin/support/host.h"
#include "plugin/support/status.h"

namespace crease::ofx {
namespace {

constexpr std::array kNodes{&kNormalDifferenceDefinition, &kApplyDetailDefinition,
                            &kShapeFromShadingDefinition, &kPhotometricStereoDefinition,
                            &kDetailBlendDefinition,      &kRelightDefinition};

int g_loads = 0;  // Load and Unload come once per plug-in of the binary

PropertySet effect_properties(const void* handle) {
  OfxPropertySetHandle props = nullptr;
  check(suites().effect->getPropertySet(OfxImageEffectHandle(handle), &props), "getPropertySet");
  return PropertySet(props);
}

Effect& instance(const void* handle) {
  auto* effect = static_cast<Effect*>(effect_properties(handle).get_pointer(kOfxPropInstanceData));
  if (!effect)
    throw HostError(kOfxStatErrBadHandle,
                    "the host sent an action to an instance it never created");
  return *effect;
}

RenderScale render_scale(const PropertySet& in) {
  return {in.get_double_or(kOfxImageEffectPropRenderScale, 1, 0),
          in.get_double_or(kOfxImageEffectPropRenderScale, 1, 1)};
}

RenderArgs render_args(const PropertySet& in) {
  RenderArgs a;
  a.time = in.get_double(kOfxPropTime);
  a.scale = render_scale(in);
  a.window = {in.get_int(kOfxImageEffectPropRenderWindow, 0),
              in.get_int(kOfxImageEffectPropRenderWindow, 1),
              in.get_int(kOfxImageEffectPropRenderWindow, 2),
              in.get_int(kOfxImageEffectPropRenderWindow, 3)};
  a.interactive = !host_capabilities().background &&
                  (in.get_int_or(kOfxImageEffectPropInteractiveRenderStatus, 0) != 0 ||
                   in.get_int_or(kOfxImageEffectPropRenderQualityDraft, 0) != 0);
  return a;
}

OfxStatus act(const EffectDefinition& node, const std::string& action, const void* handle,
              OfxPropertySetHandle in_args, OfxPropertySetHandle out_args) {
  const auto effect = OfxImageEffectHandle(handle);
  if (action == kOfxActionLoad) {
    load_host();
    ++g_loads;
    return kOfxStatOK;
  }
  if (action == kOfxActionUnload) {
    if (g_loads > 0 && --g_loads == 0) unload_host();
    return kOfxStatOK;
  }
  if (action == kOfxActionDescribe) {
    describe_effect(EffectDescriptor(effect), node);
    return kOfxStatOK;
  }
  if (action == kOfxImageEffectActionDescribeInContext) {
    const std::vector<std::string> offered = contexts(node);
    if (std::find(offered.begin(), offered.end(),
                  PropertySet(in_args).get_string(kOfxImageEffectPropContext)) == offered.end())
      return kOfxStatErrUnsupported;
    node.describe_in_context(EffectDescriptor(effect));
    return kOfxStatOK;
  }
  if (action == kOfxActionCreateInstance) {
    std::unique_ptr<Effect> created = node.create(effect);
    effect_properties(handle).set_pointer(kOfxPropInstanceData, created.get());
    created.release();  // owned by the host's instance until DestroyInstance
    return kOfxStatOK;
  }
  if (action == kOfxActionDestroyInstance) {
    const PropertySet props = effect_properties(handle);
    delete static_cast<Effect*>(props.get_pointer(kOfxPropInstanceData));
    props.set_pointer(kOfxPropInstanceData, nullptr);
    return kOfxStatOK;
  }
  if (action == kOfxImageEffectActionGetRegionOfDefinition) {
    const PropertySet in(in_args);
    const auto rod =
        instance(handle).region_of_definition({in.get_double(kOfxPropTime), render_scale(in)});
    if (!rod) return kOfxStatReplyDefault;
    PropertySet(out_args).set_doubles(kOfxImageEffectPropRegionOfDefinition,
                                      {rod->x1, rod->y1, rod->x2, rod->y2});
    return kOfxStatOK;
  }
  if (action == kOfxImageEffectActionGetRegionsOfInterest) {
    const PropertySet in(in_args);
    const auto roi = in.get_doubles<4>(kOfxImageEffectPropRegionOfInterest);
    instance(handle).regions_of_interest({in.get_double(kOfxPropTime), render_scale(in)},
                                         {roi[0], roi[1], roi[2], roi[3]},
                                         RegionsOfInterest(PropertySet(out_args)));
    return kOfxStatOK;
  }
  if (action == kOfxImageEffectActionGetClipPreferences) {
    instance(handle).clip_preferences(PropertySet(out_args));
    return kOfxStatOK;
  }
  if (action == kOfxImageEffectActionIsIdentity) {
    const auto identity = instance(handle).is_identity(render_args(PropertySet(in_args)));
    if (!identity) return kOfxStatReplyDefault;
    const PropertySet out(out_args);
    out.set_string(kOfxPropName, identity->clip);
    out.set_double(kOfxPropTime, identity->time);
    return kOfxStatOK;
  }
  if (action == kOfxImageEffectActionRender) {
    instance(handle).render(render_args(PropertySet(in_args)));
    return kOfxStatOK;
  }
  if (action == kOfxActionPurgeCaches) {
    instance(handle).purge_caches();
    return kOfxStatOK;
  }
  if (action == kOfxImageEffectActionBeginSequenceRender ||
      action == kOfxImageEffectActionEndSequenceRender)
    return kOfxStatOK;
  return kOfxStatReplyDefault;
}

// The barrier: every exception becomes a status and, unless the host aborted, a message.
OfxStatus dispatch(const EffectDefinition& node, const char* action, const void* handle,
                   OfxPropertySetHandle in_args, OfxPropertySetHandle out_args) noexcept {
  const bool has_handle =
      action && std::string(action) != kOfxActionLoad && std::string(action) != kOfxActionUnload;
  void* message_handle = has_handle ? const_cast<void*>(handle) : nullptr;
  const auto report = [&](const char* what) {
    post_message(message_handle, kOfxMessageError, std::string(node.identifier) + ": " + what);
  };
  try {
    if (!action) return kOfxStatErrBadHandle;
    return act(node, action, handle, in_args, out_args);
  } catch (const RenderAborted&) {
    return kOfxStatFailed;
  } catch (const HostError& e) {
    report(e.what());
    return e.status() == kOfxStatOK ? kOfxStatFailed : e.status();
  } catch (const OutOfMemory& e) {
    report(e.what());
    return kOfxStatErrMemory;
  } catch (const Error& e) {
    report(e.what());
    return kOfxStatFailed;
  } catch (const std::bad_alloc&) {
    report("out of memory");
    return kOfxStatErrMemory;
  } catch (const std::exception& e) {
    report(e.what());
    return kOfxStatErrUnknown;
  } catch (...) {
    report("unknown error");
    return kOfxStatErrUnknown;
  }
}

template <std::size_t N>
OfxStatus main_entry(const char* action, const void* handle, OfxPropertySetHandle in_args,
                     OfxPropertySetHandle out_args) {
  return dispatch(*kNodes[N], action, handle, in_args, out_args);
}

void set_host_entry(OfxHost* host) {
  set_host(host);
}

template <std::size_t... N>
std::array<OfxPlugin, sizeof...(N)> make_plugins(std::index_sequence<N...>) {
  return {OfxPlugin{kOfxImageEffectPluginApi, kOfxImageEffectPluginApiVersion,
                    kNodes[N]->identifier, kNodes[N]->version_major, kNodes[N]->version_minor,
                    &set_host_entry, &main_entry<N>}...};
}

std::array<OfxPlugin, kNodes.size()> g_plugins =
    make_plugins(std::make_index_sequence<kNodes.size()>());

}  // namespace
}  // namespace crease::ofx

extern "C" {

__attribute__((visibility("default"))) int OfxGetNumberOfPlugins(void) {
  return int(crease::ofx::g_plugins.size());
}

__attribute__((visibility("default"))) crease::ofx::OfxPlugin* OfxGetPlugin(int nth) {
  if (nth < 0 || nth >= int(crease::ofx::g_plugins.size())) return nullptr;
  return &crease::ofx::g_plugins[std::size_t(nth)];
}

__attribute__((visibility("default"))) crease::ofx::OfxStatus OfxSetHost(
    const crease::ofx::OfxHost* host) {
  crease::ofx::set_host(const_cast<crease::ofx::OfxHost*>(host));
  return crease::ofx::kOfxStatOK;
}

}  // extern "C"
