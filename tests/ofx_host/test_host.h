// SPDX-License-Identifier: Apache-2.0
#pragma once

// A test host written by the project: dlopens the built bundle (Crease.ofx), provides the
// property, image effect, parameter, memory, multithread (2 threads) and message suites, and
// runs one node through the specification's sequence of actions:
//   Load, Describe, DescribeInContext, CreateInstance, GetClipPreferences,
//   GetRegionOfDefinition, GetRegionsOfInterest and IsIdentity (per tile), PurgeCaches,
//   BeginSequenceRender, Render (per tile), EndSequenceRender, DestroyInstance, Unload
// with images whose bounds are not at 0, whose rows may run either way in memory (negative row
// bytes), padded rows, several tiles rendered from two threads, and render scale. A sloppy mode
// sends no GetClipPreferences, GetRegionOfDefinition, GetRegionsOfInterest or IsIdentity, renders
// the whole output at once and delivers every image whole, at its own depth.

#include <map>
#include <set>
#include <string>
#include <vector>

#include "nodes/image/image.h"
#include "tests/ofx_host/host_image.h"

namespace crease::test::ofx_host {

/// One input: float rows (plugin/support/coordinates.h: OpenFX pixel row y is row top − 1 − y) at
/// the render scale, and how the host lays it out in memory.
struct InputImage {
  Image pixels;
  int top = 0;
  ImageLayout layout;
  double par = 1;
};

struct RenderMode {
  std::string name;
  bool sloppy = false;
  double scale = 1;
  int tiles_x = 1, tiles_y = 1;
  unsigned int threads = 2;  ///< the multithread suite's CPUs; ≥ 2 also renders tiles in parallel
  bool top_down = false;     ///< every input stored top row first (negative row bytes)
  int row_padding = 0;
  std::string sloppy_depth = kOfxBitDepthFloat;  ///< the sloppy host's depth for every clip
};

/// The standard modes every node is rendered in.
std::vector<RenderMode> standard_modes();

struct NodeRun {
  std::string plugin;  ///< identifier, e.g. org.crease.NormalDifference
  std::map<std::string, InputImage> inputs;
  std::map<std::string, std::vector<double>> values;  ///< numeric parameters (one per dimension)
  std::map<std::string, std::string> strings;         ///< string parameters
  int output_top = 0;            ///< rows of the returned output: row = output_top − 1 − y
  OfxRectD project{0, 0, 0, 0};  ///< the frame a sloppy host uses with no input connected
  double project_par = 1;  ///< the project's pixel aspect ratio: the output's without an input
  std::string context = kOfxImageEffectContextGeneral;  ///< the context the instance runs in
  /// The contexts the host offers (kOfxImageEffectPropSupportedContexts).
  std::vector<std::string> host_contexts{kOfxImageEffectContextGeneral,
                                         kOfxImageEffectContextFilter};
  std::set<std::string> missing_suites;
  bool interactive = false;
  bool abort = false;  ///< abort() answers yes throughout
  /// Further renders of the same instance, each after setting these numeric parameters (an
  /// artist dragging a slider); tiles, regions of interest and identity as the first render's.
  std::vector<std::map<std::string, std::vector<double>>> then;
};

struct RunResult {
  std::vector<std::string> actions;  ///< "Action=status" in the order sent
  int status = 0;                    ///< the first failing action's status (0: all succeeded)
  std::string failed_action;
  Image output;                     ///< 4 channels over the output's region of definition (rows)
  std::vector<Image> then_outputs;  ///< NodeRun::then's renders, in order
  bool identity = false;            ///< some tile was answered by IsIdentity
  std::vector<std::string> messages;
  std::size_t unreleased_images = 0;
  std::string thread_safety;                                        ///< as the plug-in declared it
  std::map<std::string, std::vector<std::string>> clip_components;  ///< declared per clip
};

/// The failure, the actions sent and the messages, for test failure output.
std::string describe(const RunResult& result);

/// Runs `run` in `mode`. Never throws for the plug-in's failures: they are in the result.
RunResult run_node(const NodeRun& run, const RenderMode& mode);

/// The bundle's binary, found as hosts find it: in a Crease.ofx.bundle in a folder of
/// $OFX_PLUGIN_PATH, else the one the build made.
std::string bundle_binary();

/// The identifiers of every plug-in the bundle exports.
std::vector<std::string> bundle_plugins();

/// A parameter as a plug-in defines it (its descriptor's properties in one context).
struct DeclaredParam {
  std::string name, type, label, hint;
  std::string parent;                      ///< kOfxParamPropParent: its group (empty: none)
  std::vector<std::string> page_children;  ///< a page's kOfxParamPropPageChild
  std::vector<double> value;  ///< the default: one number per dimension (a choice's index)
  std::string text;           ///< a string parameter's default
  std::vector<double> min, max, display_min, display_max;  ///< empty when not set
  std::vector<std::string> options;                        ///< a choice's
  std::string double_type, string_mode;
};

/// A clip as a plug-in defines it.
struct DeclaredClip {
  std::string name;
  std::vector<std::string> components;
  bool optional = false, mask = false, tiles = false;
};

/// What a plug-in declares to a host: the OfxPlugin struct's identifier and version, the
/// descriptor's properties (Describe), and its clips and parameters in one context
/// (DescribeInContext), both in the order it defined them.
struct PluginDeclaration {
  std::string identifier;
  unsigned int version_major = 0, version_minor = 0;
  std::string label, description, grouping;
  std::vector<std::string> contexts, depths;
  std::vector<DeclaredClip> clips;
  std::vector<DeclaredParam> params;
  int status = 0;  ///< the first failing action's status (0: Load, both describes, Unload ran)
  std::string failed_action;
};

/// Loads `plugin` (an identifier) and sends Load, Describe, DescribeInContext (`context`), Unload.
PluginDeclaration declare_plugin(const std::string& plugin,
                                 const std::string& context = kOfxImageEffectContextGeneral);

}  // namespace crease::test::ofx_host
