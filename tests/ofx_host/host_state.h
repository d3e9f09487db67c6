// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "nodes/image/image.h"
#include "plugin/abi/ofx_image_effect.h"
#include "tests/ofx_host/host_image.h"
#include "tests/ofx_host/param_store.h"
#include "tests/ofx_host/property_store.h"

namespace crease::test::ofx_host {

/// A clip of a descriptor or an instance; an instance's input holds the test's image.
struct HostClip {
  std::string name;
  PropertyStore props;
  bool connected = false;
  Image source;  ///< float rows (plugin/support/coordinates.h) at the render scale
  int top = 0;
  ImageLayout layout;
  double par = 1;
  OfxImageClipHandle handle() { return reinterpret_cast<OfxImageClipHandle>(this); }
};

/// An effect descriptor or instance: properties, parameters, clips.
struct HostEffect {
  PropertyStore props;
  ParamStore params;
  std::map<std::string, std::unique_ptr<HostClip>> clips;
  std::vector<std::string> clip_order;  ///< the clips' names in the order they were defined
  OfxImageEffectHandle handle() { return reinterpret_cast<OfxImageEffectHandle>(this); }
  static HostEffect* from(OfxImageEffectHandle h) { return reinterpret_cast<HostEffect*>(h); }
};

/// What one Render (or IsIdentity) call sees, set on the thread that makes it and passed on to
/// the threads the multithread suite spawns.
struct RenderContext {
  double scale = 1;
  bool sloppy = false;
  std::map<std::string, OfxRectI> roi;           ///< per input, pixels (strict mode)
  std::map<std::string, std::string> depths;     ///< per clip, from GetClipPreferences
  std::string sloppy_depth = kOfxBitDepthFloat;  ///< what a sloppy host delivers
  HostImage* output = nullptr;
  OfxRectD output_rod{};
  double output_par = 1;
};

RenderContext*& current_render();

/// The test host's process-wide state (suites are plain C function tables).
struct HostState {
  std::mutex mutex;
  std::map<OfxPropertySetHandle, std::unique_ptr<HostImage>> images;  ///< not yet released
  std::vector<std::string> messages;
  std::set<std::string> missing_suites;
  std::atomic<bool> abort{false};
  unsigned int threads = 2;
  double scale = 1;  ///< the render scale of this run (images are given at it)
  PropertyStore host_props;
};

HostState& host_state();

/// The suites the test host provides (null for one listed in missing_suites).
const void* fetch_suite(OfxPropertySetHandle host, const char* name, int version);

const OfxImageEffectSuiteV1* image_effect_suite();
const OfxMultiThreadSuiteV1* multithread_suite();
const OfxMemorySuiteV1* memory_suite();
const OfxMessageSuiteV1* message_suite_v1();
const OfxMessageSuiteV2* message_suite_v2();

}  // namespace crease::test::ofx_host
