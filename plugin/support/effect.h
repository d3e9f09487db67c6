// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>
#include <string>

#include "plugin/support/clip.h"
#include "plugin/support/coordinates.h"
#include "plugin/support/params.h"
#include "plugin/support/properties.h"

namespace crease::ofx {

/// GetRegionOfDefinition's and GetRegionsOfInterest's arguments (canonical coordinates).
struct FrameArgs {
  OfxTime time = 0;
  RenderScale scale;
};

/// Render's and IsIdentity's arguments. `window` is in pixels (y up) at `scale`.
struct RenderArgs {
  OfxTime time = 0;
  RenderScale scale;
  OfxRectI window{};
  /// The host renders for a user waiting on it (an interactive viewer, draft quality), as
  /// opposed to a final or background render: nodes may answer with a preview.
  bool interactive = false;
};

/// The out-arguments of GetRegionsOfInterest: the canonical region needed from each input.
class RegionsOfInterest {
 public:
  explicit RegionsOfInterest(PropertySet out) : out_(out) {}
  void set(const std::string& clip, const OfxRectD& region) const;

 private:
  PropertySet out_;
};

/// An identity answer: the output equals `clip` at `time`.
struct Identity {
  std::string clip;
  OfxTime time = 0;
};

/// One instance of a node, created at CreateInstance and kept in the instance's
/// kOfxPropInstanceData until DestroyInstance. Each action the host may skip (regions, clip
/// preferences, identity) has a default that is right without it: render() never assumes the
/// host asked for, or honoured, the regions a node would have asked for.
class Effect {
 public:
  explicit Effect(OfxImageEffectHandle handle);
  virtual ~Effect() = default;
  Effect(const Effect&) = delete;
  Effect& operator=(const Effect&) = delete;

  /// nullopt: the host's default (the union of the inputs').
  virtual std::optional<OfxRectD> region_of_definition(const FrameArgs&) { return std::nullopt; }
  /// Sets nothing by default: the host then supplies each input's region of definition.
  virtual void regions_of_interest(const FrameArgs&, const OfxRectD& /*output*/,
                                   const RegionsOfInterest&) {}
  /// By default every clip is asked for float (the nodes' depth) and the output is declared
  /// RGBA, unpremultiplied: the nodes write vectors and validity, not colour over alpha.
  virtual void clip_preferences(const PropertySet& out);
  virtual std::optional<Identity> is_identity(const RenderArgs&) { return std::nullopt; }
  /// The host wants memory back (PurgeCaches): drop what can be read or built again.
  virtual void purge_caches() {}
  virtual void render(const RenderArgs& args) = 0;

  OfxImageEffectHandle handle() const { return handle_; }
  Clip clip(const char* name) const { return Clip(handle_, name); }
  ParamValues params(OfxTime time) const;
  /// Throws RenderAborted when the host asks the render to stop.
  void throw_if_aborted() const;

 protected:
  /// Clip names the default clip_preferences() asks float for (inputs and the output).
  virtual std::vector<const char*> clip_names() const = 0;

 private:
  OfxImageEffectHandle handle_;
  OfxParamSetHandle params_ = nullptr;
};

}  // namespace crease::ofx
