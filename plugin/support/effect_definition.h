// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "plugin/support/effect.h"
#include "plugin/support/params.h"
#include "plugin/support/properties.h"

namespace crease::ofx {

/// An effect descriptor (Describe, DescribeInContext): its properties, clips and parameters.
class EffectDescriptor {
 public:
  explicit EffectDescriptor(OfxImageEffectHandle handle);

  const PropertySet& properties() const { return props_; }
  /// A clip reading `components`. `tiles` false asks the host for whole images (a node that
  /// looks pixels up anywhere, such as a texture).
  PropertySet add_clip(const char* name, std::initializer_list<const char*> components,
                       bool optional, bool tiles = true) const;
  /// An optional mask input (Alpha, or the alpha of RGBA), flagged so hosts show it as a mask.
  PropertySet add_mask_clip(const char* name) const;
  /// The RGBA output clip.
  void add_output_clip() const;
  ParamDefiner params() const;

 private:
  OfxImageEffectHandle handle_;
  PropertySet props_;
};

/// A node of the bundle: what Describe and DescribeInContext declare and how an instance is
/// made. Every node is in the grouping "Crease", runs in the General context, takes byte, short,
/// half and float images (converted to float), tiles and any render scale, and does its own
/// threading through the host's multithread suite.
struct EffectDefinition {
  /// What hosts show the user: words with spaces ("Normal Difference").
  const char* label;
  /// "org.crease." and the label's words run together ("org.crease.NormalDifference"): what
  /// projects and scripts know the node by, so it never changes with the label.
  const char* identifier;
  /// The plug-in's version, major.minor (OfxPlugin's pluginVersionMajor and pluginVersionMinor,
  /// which hosts read before loading): each node has its own, set in its file.
  unsigned int version_major;
  unsigned int version_minor;
  const char* description;
  /// Truthful: every node's render is re-entrant (no state but mutex-guarded caches).
  const char* thread_safety;
  /// Declares the clips and parameters, the same in every context the node offers.
  void (*describe_in_context)(const EffectDescriptor& descriptor);
  std::unique_ptr<Effect> (*create)(OfxImageEffectHandle handle);
  /// Also offered in the Filter context, for hosts that have no other: the node's one main input
  /// is the clip "Source" and every other input is optional, as that context requires.
  bool filter = false;
};

/// The contexts `node` offers: General, and Filter where it has one main input.
std::vector<std::string> contexts(const EffectDefinition& node);

/// Declares what every node shares (labels, grouping, contexts, depths, tiles, threading).
/// Throws HostError with kOfxStatErrMissingHostFeature when the host offers none of the node's
/// contexts.
void describe_effect(const EffectDescriptor& descriptor, const EffectDefinition& node);

}  // namespace crease::ofx
