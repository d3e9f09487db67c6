// SPDX-License-Identifier: Apache-2.0
#include "cli/commands/demo_method.h"

#include <algorithm>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/runtime/command.h"
#include "cli/runtime/command_runner.h"
#include "io/atomic_output.h"
#include "io/colour.h"
#include "io/display_image.h"
#include "io/image_file.h"
#include "io/json_file.h"
#include "io/light_file.h"
#include "nodes/error.h"
#include "nodes/image/contact_sheet.h"
#include "sample/capture_files.h"
#include "sample/expressions.h"

namespace crease::demo {
namespace fs = std::filesystem;

DemoSettings demo_settings(bool quick) {
  DemoSettings s;
  if (quick) {
    // The photos keep their size: the dots are ~4 px across, and detection needs them whole.
    s.uv_size = 128;
    s.capture_samples = 2;
    s.relight_size = 256;
    s.relight_samples = 8;
    s.prior_iterations = 3;
  }
  return s;
}

namespace paths {
std::string capture(const std::string& file) {
  return std::string(kCapture) + "/" + file;
}
std::string markers_2d(const std::string& expression, const std::string& view) {
  return "markers/" + expression + "_" + view + ".csv";
}
std::string markers_3d(const std::string& expression) {
  return "markers/" + expression + "_3d.csv";
}
std::string fitted_mesh(const std::string& expression) {
  return "meshes/" + expression + ".obj";
}
std::string normals(const std::string& expression, bool single_light) {
  return "normals/" + expression + (single_light ? "_single_light" : "") + ".exr";
}
std::string difference(const std::string& expression, bool single_light) {
  return "detail/" + expression + (single_light ? "_single_light" : "") + "_diff.exr";
}
std::string baked(const std::string& expression, bool single_light) {
  return "detail/" + expression + (single_light ? "_single_light" : "") + "_uv.exr";
}
std::string relit(const std::string& light, const std::string& variant, const std::string& ext,
                  bool subsurface) {
  return "relight/" + light + "_" + variant + (subsurface ? "." : "_surface.") + ext;
}
}  // namespace paths

CaptureExpressions read_capture_expressions(const fs::path& manifest) {
  const nlohmann::json document = read_json_file(manifest);
  const JsonValue root(manifest, document, "");
  CaptureExpressions e;
  for (const JsonValue& entry : root["expressions"].array(1)) {
    const std::string name = entry["name"].string(), role = entry["role"].string();
    if (role == "neutral")
      e.neutral = name;
    else if (role == "held_out")
      e.held_out = name;
    else if (role == "example")
      e.examples.push_back(name);
    else
      entry["role"].fail("expected \"neutral\", \"example\" or \"held_out\"");
  }
  if (e.neutral.empty() || e.held_out.empty() || e.examples.empty())
    root["expressions"].fail("needs a neutral, at least one example and a held-out expression");
  return e;
}

int method_steps() {
  // The capture; markers and fit per expression; SFS for all but the held-out one; detail per
  // example; EXAMPLES.json; solve and blend; the relit views; the contact sheet; the lookdev.
  const int n = int(sample::sample_expressions().size());
  return 1 + n + (n - 1) + (n - 2) + 1 + 1 + int(kLights.size() * kVariants.size()) + 1 + 1;
}

namespace {

// X,Y,Z for an option, each number in its shortest round-trip form.
template <class Number>
std::string numbers(const std::vector<Number>& values) {
  std::vector<std::string> text;
  for (Number v : values) text.push_back(fmt::format("{}", v));
  return fmt::format("{}", fmt::join(text, ","));
}

std::vector<double> json_numbers(const JsonValue& value, std::size_t count) {
  std::vector<double> v;
  for (const JsonValue& e : value.array(count)) v.push_back(e.number());
  if (v.size() != count) value.fail(fmt::format("expected {} numbers", count));
  return v;
}

void write_json(const std::string& path, const nlohmann::ordered_json& json) {
  AtomicOutput out(path, {});
  write_json_text(out.temporary(), path, json);
  out.commit();
}

class MethodRun {
 public:
  MethodRun(const DemoSettings& settings, const std::function<void(const std::string&)>& step)
      : settings_(settings), step_(step) {}

  void run() {
    std::vector<std::string> folders{"markers",          "meshes",   "normals", "detail",
                                     "expression_space", "held_out", "relight"};
    for (const std::string& folder : folders) fs::create_directories(folder);
    note(fmt::format("mkdir -p {}", fmt::join(folders, " ")));
    run({"sample-capture", "--out", paths::kCapture, "--photo-size",
         std::to_string(settings_.photo_size), "--uv-size", std::to_string(settings_.uv_size),
         "--samples", std::to_string(settings_.capture_samples)});
    step_("sample capture");
    read_capture();

    std::vector<std::string> all{expressions_.neutral};
    all.insert(all.end(), expressions_.examples.begin(), expressions_.examples.end());
    all.push_back(expressions_.held_out);
    for (const std::string& e : all) {
      markers_and_fit(e);
      step_(fmt::format("{}: markers detected, triangulated, face fitted", e));
    }
    for (const std::string& e : all)
      if (e != expressions_.held_out) {
        shape_from_shading(e);
        step_(fmt::format("{}: shape from shading", e));
      }
    for (const std::string& e : expressions_.examples) {
      detail(e);
      step_(fmt::format("{}: difference map, baked to UV", e));
    }
    expression_space();
    step_(paths::kExamples);
    run({"solve", paths::kExamples, paths::markers_3d(expressions_.held_out), "-o",
         paths::kWeights});
    run({"blend", paths::kExamples, "--weights", paths::kWeights, "-o", paths::kSynthesized});
    step_(fmt::format("{}: weights solved, detail synthesized", expressions_.held_out));
    for (const char* light : kLights)
      for (std::size_t v = 0; v < kVariants.size(); ++v) {
        // The contact sheet's versions with subsurface scattering, as a lookdev artist sees
        // skin; every version without it for the errors, which the walk's noise would swamp.
        if (v < std::size_t(kSheetColumns)) relight(light, kVariants[v], true);
        relight(light, kVariants[v], false);
        step_(fmt::format("relit: {}, {}", light, kVariants[v]));
      }
    contact_sheet();
    step_(paths::kSheet);
    lookdev();
    step_(fmt::format("{}/{}", paths::kLookdev, "index.html"));
  }

 private:
  // A subcommand, recorded in commands.txt and logged to log.txt.
  void run(const std::vector<std::string>& args) {
    std::vector<std::string> line{"crease"};
    line.insert(line.end(), args.begin(), args.end());
    note(command_line_text(line));
    run_command(args, paths::kLog);
  }
  void note(const std::string& text) {
    std::ofstream(paths::kCommands, std::ios::app) << text << '\n';
  }

  void read_capture() {
    const fs::path manifest = paths::capture(sample::files::kManifest);
    expressions_ = read_capture_expressions(manifest);
    const nlohmann::json document = read_json_file(manifest);
    const JsonValue root(manifest, document, "");
    marker_colour_ = numbers(json_numbers(root["marker_color"], 3));
    rigid_ = root["rigid"].string_list();
    const std::vector<PhotometricLight> lights =
        read_light_file(paths::capture(sample::files::kFrontLights));
    if (lights.size() != 3)
      throw_bad_input(fmt::format("{}: expected three lights, one per front photo",
                                  paths::capture(sample::files::kFrontLights)));
    const Eigen::Vector3f& s = lights.front().direction;
    light_ = numbers(std::vector<float>{s.x(), s.y(), s.z()});
  }

  void markers_and_fit(const std::string& e) {
    for (const char* view : {"left", "right"}) {
      const std::string layout = paths::capture(
          std::string(view) == "left" ? sample::files::kLeftLayout : sample::files::kRightLayout);
      // Side views see dots on the far cheek at up to ~70°, squashed further where an expression
      // compresses the skin (round ≥ 0.2), and turned from the light (a score from 0.3 of the
      // paint's colour up); a smile moves the mouth corners up to half their neighbours'
      // distance (gate 0.5).
      run({"markers", "detect", paths::capture(sample::files::photo(e, view)), "--layout", layout,
           "--color", marker_colour_, "--threshold", "0.3", "--min-roundness", "0.2", "--gate",
           "0.5", "-o", paths::markers_2d(e, view)});
    }
    run({"triangulate", paths::markers_2d(e, "left"), paths::markers_2d(e, "right"), "--cameras",
         paths::capture(sample::files::kStereoCameras), "-o", paths::markers_3d(e), "--report",
         "markers/" + e + "_report.json"});
    run({"fit", paths::capture(sample::files::kGeneric), paths::capture(sample::files::kLandmarks),
         paths::markers_3d(e), "-o", paths::fitted_mesh(e)});
  }

  // Photometric stereo from the three front photos gives the normals the expression space is
  // built from. The method's own capture, one photo under one light, runs beside it on the first
  // photo: the face fitted to that expression's markers, seen by the front camera, refined so
  // that its shading explains the photo (summary.json compares the two detail maps).
  void shape_from_shading(const std::string& e) {
    const std::string mask = paths::capture(sample::files::kFrontMask);
    run({"sfs", paths::capture(sample::files::photo(e, "front")),
         paths::capture(sample::files::photo(e, "front_2")),
         paths::capture(sample::files::photo(e, "front_3")), "--lights",
         paths::capture(sample::files::kFrontLights), "--mask", mask, "-o", paths::normals(e)});
    run({"sfs", paths::capture(sample::files::photo(e, "front")), "-o", paths::normals(e, true),
         "--light", light_, "--mask", mask, "--calibration", paths::capture(sample::files::kSphere),
         "--calibration-mask", paths::capture(sample::files::kSphereMask), "--prior",
         paths::fitted_mesh(e), "--camera", paths::capture(sample::files::kFrontCamera),
         "--prior-iterations", std::to_string(settings_.prior_iterations)});
  }

  void detail(const std::string& e) {
    for (bool single_light : {false, true}) {
      run({"diff", paths::normals(e, single_light),
           paths::normals(expressions_.neutral, single_light), "--mask",
           paths::capture(sample::files::kFrontMask), "--highpass",
           std::to_string(settings_.highpass), "-o", paths::difference(e, single_light)});
      run({"bake", paths::fitted_mesh(e), paths::difference(e, single_light), "--camera",
           paths::capture(sample::files::kFrontCamera), "--size", std::to_string(settings_.uv_size),
           "-o", paths::baked(e, single_light)});
    }
  }

  void expression_space() {
    nlohmann::ordered_json examples = nlohmann::ordered_json::array();
    for (const std::string& e : expressions_.examples)
      examples.push_back({{"name", e},
                          {"markers", "../" + paths::markers_3d(e)},
                          {"detail", "../" + paths::baked(e)}});
    nlohmann::ordered_json json;
    json["neutral"] = {{"markers", "../" + paths::markers_3d(expressions_.neutral)}};
    json["examples"] = examples;
    json["rigid"] = rigid_;
    write_json(paths::kExamples, json);
    note(fmt::format("# the demo wrote {} (the examples' markers and baked detail)",
                     paths::kExamples));
  }

  // SCENE.json for one relit view of the held-out face and `variant` of its detail, rendered:
  // skin with its subsurface walk, or without (`subsurface` false: the skin's surface alone,
  // with the same diffuse albedo, far less noisy at the same samples).
  void relight(const std::string& light, const std::string& variant, bool subsurface) {
    const bool truth = variant.rfind("truth", 0) == 0;
    const std::string mesh = truth
                                 ? paths::capture(sample::files::truth_mesh(expressions_.held_out))
                                 : paths::fitted_mesh(expressions_.held_out);
    // Skin with subsurface scattering, in mm (the face's units): with this albedo the random walk
    // carries light about 3.7, 1.35 and 0.7 mm before it is absorbed (its diffusion lengths,
    // 1 / √(3 σa σt)), the distances measured in human skin (Jensen et al. 2001), red furthest.
    nlohmann::ordered_json material{{"type", "skin"}, {"albedo", {0.56, 0.36, 0.28}}};
    if (subsurface) material["mean_free_path"] = {1.6, 1.0, 0.6};
    if (variant == "synthesized" || variant == "truth") {
      const std::string map =
          truth ? paths::capture(sample::files::truth_detail(expressions_.held_out))
                : std::string(paths::kSynthesized);
      material["maps"] = {{"detail", {{"file", "../" + map}, {"mode", "add"}}}};
    }
    nlohmann::ordered_json lights = nlohmann::ordered_json::array();
    if (light == "key_left")
      lights.push_back({{"type", "directional"},
                        {"direction", {-0.55, 0.5, 0.67}},
                        {"irradiance", {2.6, 2.5, 2.4}}});
    else if (light == "grazing_top")
      lights.push_back(
          {{"type", "directional"}, {"direction", {0.1, 0.93, 0.35}}, {"irradiance", {3, 3, 3}}});
    else
      lights.push_back({{"type", "rect"},
                        {"center", {380, 80, 320}},
                        {"edge_u", {-150, 0, 180}},
                        {"edge_v", {0, 240, 0}},
                        {"radiance", {14, 14, 15}}});
    lights.push_back({{"type", "environment"}, {"color", {0.12, 0.13, 0.15}}});
    nlohmann::ordered_json scene;
    // A three-quarter view from a little below the eyes, so the relit face is not the photos'
    // front view, and the jaw and the neck show.
    scene["camera"] = {{"eye", {230, 0, 530}},
                       {"target", {0, -14, 20}},
                       {"up", {0, 1, 0}},
                       {"fov_deg", 25},
                       {"width", settings_.relight_size},
                       {"height", settings_.relight_size}};
    scene["meshes"] = {{{"obj", "../" + mesh},
                        {"subdiv", {{"scheme", "catmark"}, {"level", 1}}},
                        {"material", "skin"}}};
    scene["materials"] = {{"skin", material}};
    scene["lights"] = lights;
    scene["samples"] = settings_.relight_samples;
    // The surface-only renders are what summary.json compares, detail against detail: direct
    // light only there, as a bounce's rare paths (a diffuse bounce, then a grazing GGX highlight
    // toward the key light, 10× a pixel's value) would otherwise make one pixel most of the RMS
    // of a difference of renders at the demo's samples.
    scene["max_depth"] = subsurface ? 3 : 1;
    const std::string scene_path = paths::relit(light, variant, "json", subsurface);
    write_json(scene_path, scene);
    note(fmt::format("# the demo wrote {}", scene_path));
    if (subsurface)
      run({"render", scene_path, "-o", paths::relit(light, variant, "exr"), "--png",
           paths::relit(light, variant, "png"), "--aov", "N"});
    else
      run({"render", scene_path, "-o", paths::relit(light, variant, "exr", false)});
  }

  // Rows: the lights; columns: no detail, synthesized detail, ground truth.
  void contact_sheet() {
    std::vector<ImageFile> renders;
    for (const char* light : kLights)
      for (int v = 0; v < kSheetColumns; ++v)
        renders.push_back(
            read_image(paths::relit(light, kVariants[std::size_t(v)], "exr"), {"R,G,B", ""}));
    std::vector<ConstImageView> tiles;
    for (const ImageFile& r : renders) tiles.push_back(r.pixels);
    ContactSheetOptions options;
    options.columns = kSheetColumns;
    const Rect& tile = tiles.front().bounds();
    options.column_labels = {"no detail", "synthesized", "truth"};
    options.row_labels.assign(kLights.begin(), kLights.end());
    // One font pixel per 128 pixels of tile width: scale 2 on the quick demo's 256² renders, 4 on
    // the full demo's 512².
    options.label_scale = std::clamp(tile.width() / 128, 1, 64);
    const Rect bounds =
        contact_sheet_bounds(int(tiles.size()), tile.width(), tile.height(), options);
    Image sheet(bounds, 3);
    crease::contact_sheet(sheet, tiles, bounds, options);
    const std::string command =
        "crease demo (contact sheet: rows key_left, grazing_top, "
        "soft_right; columns no detail, synthesized, truth)";
    AtomicOutput exr(paths::kSheet, {}), png(paths::kSheetPng, {});
    write_working_and_display(exr, png, sheet, command);
    note(fmt::format("# the demo wrote {} and {}", paths::kSheet, paths::kSheetPng));
  }

  // LOOKDEV.json of the relit face: the sheet's three columns as variants (the truth on its own
  // mesh), its three lights and the key light turned round the face in 12 steps, the truth as
  // the reference; the scene is a relit view's SCENE.json (the rig replaces its lights).
  void lookdev() {
    // The scene: a surface-only relit view's (the renders summary.json measures), beauty only.
    // At the demo's samples the subsurface walk's noise is larger than the detail's effect, so the
    // report's differences and metrics would compare noise; and 45 renders of AOVs nobody
    // compares would be most of the folder.
    nlohmann::json scene = read_json_file(paths::relit(kLights[0], "no_detail", "json", false));
    scene["aovs"] = nlohmann::json::array();
    write_json(paths::kLookdevScene, scene);
    nlohmann::ordered_json look;
    look["scene"] = fs::path(paths::kLookdevScene).filename().string();
    note(fmt::format("# the demo wrote {}", paths::kLookdevScene));
    const std::string truth_mesh =
        "../" + paths::capture(sample::files::truth_mesh(expressions_.held_out));
    const std::string truth_detail =
        "../" + paths::capture(sample::files::truth_detail(expressions_.held_out));
    auto detail = [](const std::string& file) {
      return nlohmann::ordered_json{{"skin", {{"detail", {{"file", file}, {"mode", "add"}}}}}};
    };
    look["variants"] = {
        {{"name", "no_detail"}},
        {{"name", "synthesized"}, {"materials", detail("../" + std::string(paths::kSynthesized))}},
        {{"name", "truth"},
         {"meshes", {{{"obj", truth_mesh}}}},
         {"materials", detail(truth_detail)}}};
    look["lights"] = nlohmann::ordered_json::array();
    for (const char* light : kLights) {
      const nlohmann::json relit = read_json_file(paths::relit(light, "no_detail", "json", false));
      look["lights"].push_back({{"name", light}, {"lights", relit["lights"]}});
    }
    nlohmann::ordered_json orbit = look["lights"][0];
    orbit["name"] = "key_orbit";
    orbit["sweep"] = {{"light", "light0"}, {"steps", 12}};  // key_left's key, unnamed
    look["lights"].push_back(orbit);
    look["reference"] = "truth";
    write_json(paths::kLookdevJson, look);
    note(fmt::format("# the demo wrote {}", paths::kLookdevJson));
    run({"lookdev", paths::kLookdevJson, "-o", paths::kLookdev});
  }

  const DemoSettings& settings_;
  const std::function<void(const std::string&)>& step_;
  CaptureExpressions expressions_;
  std::string marker_colour_, light_;
  std::vector<std::string> rigid_;
};

}  // namespace

void run_method(const DemoSettings& settings, const std::function<void(const std::string&)>& step) {
  MethodRun(settings, step).run();
}

}  // namespace crease::demo
