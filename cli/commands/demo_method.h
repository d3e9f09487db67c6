// SPDX-License-Identifier: Apache-2.0
#pragma once

// The demo's run of the method on the sample capture: every step is a `crease` subcommand run
// through cli/runtime/command_runner.h, with paths relative to the demo's folder (the working
// folder while it runs), so commands.txt there replays the demo in a shell.

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace crease::demo {

/// Sizes and sample counts of one demo run.
struct DemoSettings {
  int photo_size = 512;      ///< the capture's photos
  int uv_size = 256;         ///< baked and synthesized detail maps
  int capture_samples = 32;  ///< samples per pixel of the capture's photos
  int relight_size = 512;    ///< relit images (square)
  int relight_samples = 16;  ///< samples per pixel of the relit images
  int highpass = 24;         ///< crease diff --highpass radius, photo pixels
  int prior_iterations = 8;  ///< crease sfs --prior-iterations of the one-light path
};

/// The full demo, or a reduced one for tests (smaller UV maps and relit images, fewer samples).
DemoSettings demo_settings(bool quick);

/// The relit views: three lights, each of four versions of the held-out face: the fitted mesh
/// with no detail and with the synthesized detail, the true mesh with the true detail (the
/// contact sheet's columns), and the true mesh without it (which says where detail shows, for
/// the errors).
inline constexpr std::array<const char*, 3> kLights{"key_left", "grazing_top", "soft_right"};
inline constexpr std::array<const char*, 4> kVariants{"no_detail", "synthesized", "truth",
                                                      "truth_no_detail"};
inline constexpr int kSheetColumns = 3;

/// Where the demo's files are, relative to its folder.
namespace paths {
inline constexpr char kCapture[] = "capture";
inline constexpr char kExamples[] = "expression_space/EXAMPLES.json";
inline constexpr char kWeights[] = "held_out/weights.json";
inline constexpr char kSynthesized[] = "held_out/detail_uv.exr";
inline constexpr char kSheet[] = "contact_sheet.exr";
inline constexpr char kSheetPng[] = "contact_sheet.png";
/// The lookdev of the relit face: its LOOKDEV.json (beside the relit views' SCENE.json files) and
/// the folder `crease lookdev` makes of it.
inline constexpr char kLookdevJson[] = "relight/lookdev.json";
inline constexpr char kLookdevScene[] = "relight/lookdev_scene.json";
inline constexpr char kLookdev[] = "lookdev";
inline constexpr char kSummary[] = "summary.json";
inline constexpr char kLog[] = "log.txt";
inline constexpr char kCommands[] = "commands.txt";
std::string capture(const std::string& file);  ///< capture/FILE
std::string markers_2d(const std::string& expression, const std::string& view);
std::string markers_3d(const std::string& expression);
std::string fitted_mesh(const std::string& expression);
/// The normals, difference and baked detail of `expression` from photometric stereo (the
/// three front photos), or with `single_light` from the single-light formula on the first.
std::string normals(const std::string& expression, bool single_light = false);
std::string difference(const std::string& expression, bool single_light = false);
std::string baked(const std::string& expression, bool single_light = false);
/// A relit view: relight/LIGHT_VARIANT.EXT, skin with subsurface scattering (the contact
/// sheet's), or with `subsurface` false relight/LIGHT_VARIANT_surface.EXT, the same skin
/// without it (the relight errors').
std::string relit(const std::string& light, const std::string& variant, const std::string& ext,
                  bool subsurface = true);
}  // namespace paths

/// The capture's expressions, as its CAPTURE.json lists them.
struct CaptureExpressions {
  std::string neutral, held_out;
  std::vector<std::string> examples;
};
CaptureExpressions read_capture_expressions(const std::filesystem::path& manifest);

/// How many times run_method() calls `step`.
int method_steps();

/// Runs the method in the working folder (the demo's): the sample capture, then markers →
/// triangulate → fit for every expression, sfs → diff → bake for the examples (photometric stereo
/// from the three front photos for the expression space; the single-light formula on the first
/// photo beside it, for comparison), EXAMPLES.json, solve and blend for the held-out expression,
/// twelve relit renders (three lights, four variants) and the contact sheet. Every
/// command's output goes to log.txt and its command line to commands.txt. Calls `step` after
/// each stage.
void run_method(const DemoSettings& settings, const std::function<void(const std::string&)>& step);

}  // namespace crease::demo
