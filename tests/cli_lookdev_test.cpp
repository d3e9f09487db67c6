// SPDX-License-Identifier: Apache-2.0
// `crease lookdev` as users and scripts see it: a LOOKDEV.json of variants under a light rig
// gives one EXR per pair equal to `crease render` of the equivalent SCENE.json, a labelled
// contact sheet of those renders, metrics.json equal to the measures computed here from the
// written EXRs, and bad input (exit 2, the file and JSON path named, no folder).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/display_image.h"
#include "io/image_file.h"
#include "nodes/image/contact_sheet.h"
#include "nodes/image/flip.h"
#include "nodes/image/image.h"
#include "tests/cli_run.h"
#include "tests/synthetic_meshes.h"
#include "tests/test_files.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;
using test::run_crease;
using test::RunResult;
using test::TempDir;

constexpr int kWidth = 16, kHeight = 12;

const char* kSkin = R"({"type": "skin", "albedo": [0.7, 0.6, 0.5], "roughness": 1.2})";
const char* kKey = R"([{"type": "directional", "name": "key", "direction": [1, 2, 3],
                        "irradiance": [2, 2, 2]},
                       {"type": "sphere", "name": "fill", "center": [-3, 1, 3], "radius": 0.5,
                        "radiance": [1, 1, 1]}])";
const char* kSky = R"([{"type": "environment", "color": [0.4, 0.5, 0.6]}])";

/// A subdivided cube (material "m") and a plain floor-less sky: `material` and `lights` as JSON.
std::string scene_json(const std::string& material, const std::string& lights) {
  return fmt::format(R"({{"camera": {{"eye": [0, 1, 4], "target": [0, 0, 0], "up": [0, 1, 0],
                                      "fov_deg": 40, "width": {}, "height": {}}},
      "meshes": [{{"obj": "cube.obj", "subdiv": {{"scheme": "catmark", "level": 1}},
                   "material": "m"}}],
      "materials": {{"m": {}}}, "lights": {}, "samples": 2, "max_depth": 3}})",
                     kWidth, kHeight, material, lights);
}

/// The variants as LOOKDEV.json overrides and as the SCENE.json material they amount to.
struct Variant {
  std::string name, overrides, material;
};
const std::vector<Variant> kVariants{
    {"base", "", kSkin},
    {"glossy", R"({"m": {"roughness": 0.4, "specular": 2, "albedo": [0.5, 0.3, 0.2]}})",
     R"({"type": "skin", "albedo": [0.5, 0.3, 0.2], "roughness": 0.4, "specular": 2})"},
    {"detail", R"({"m": {"detail": {"file": "detail.exr", "strength": 2, "mode": "rnm"}}})",
     R"({"type": "skin", "albedo": [0.7, 0.6, 0.5], "roughness": 1.2,
         "maps": {"detail": {"file": "detail.exr", "strength": 2, "mode": "rnm"}}})"}};
struct Lighting {
  std::string name, lights;
};
const std::vector<Lighting> kRig{{"key_fill", kKey}, {"sky", kSky}};

std::string lookdev_json(const std::string& reference = "\"base\"") {
  nlohmann::ordered_json j;
  j["scene"] = "scene.json";
  j["variants"] = nlohmann::ordered_json::array();
  for (const Variant& v : kVariants) {
    nlohmann::ordered_json e{{"name", v.name}};
    if (!v.overrides.empty()) e["materials"] = nlohmann::ordered_json::parse(v.overrides);
    j["variants"].push_back(e);
  }
  j["lights"] = nlohmann::ordered_json::array();
  for (const Lighting& l : kRig)
    j["lights"].push_back({{"name", l.name}, {"lights", nlohmann::ordered_json::parse(l.lights)}});
  if (!reference.empty()) j["reference"] = nlohmann::ordered_json::parse(reference);
  return j.dump(2);
}

int channel(const ImageFile& f, const std::string& name) {
  const auto& n = f.header.channel_names;
  const auto it = std::find(n.begin(), n.end(), name);
  EXPECT_NE(it, n.end()) << name;
  return int(it - n.begin());
}

/// The beauty's RGB of a written render.
Image beauty(const ImageFile& f) {
  Image rgb(f.pixels.bounds(), 3);
  const int c[3] = {channel(f, "R"), channel(f, "G"), channel(f, "B")};
  for (int y = rgb.bounds().y0; y < rgb.bounds().y1; ++y)
    for (int x = rgb.bounds().x0; x < rgb.bounds().x1; ++x)
      for (int k = 0; k < 3; ++k) rgb.at(x, y, k) = f.pixels.at(x, y, c[k]);
  return rgb;
}

Image clamped_display(const Image& rgb) {
  Image d = display_image(rgb);
  for (int y = d.bounds().y0; y < d.bounds().y1; ++y)
    for (int x = d.bounds().x0; x < d.bounds().x1; ++x)
      for (int k = 0; k < 3; ++k) d.at(x, y, k) = std::clamp(d.at(x, y, k), 0.0f, 1.0f);
  return d;
}

class CliLookdev : public ::testing::Test {
 protected:
  void SetUp() override {
    test::write_mesh(dir / "cube.obj", test::cube_mesh(1));
    Image detail(Rect::from_size(8, 8), 4);
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x) {
        detail.at(x, y, 0) = 0.3f * std::sin(float(x));
        detail.at(x, y, 1) = 0.2f * std::cos(float(y));
        detail.at(x, y, 2) = 0;
        detail.at(x, y, 3) = 1;
      }
    test::write_rgba_exr(dir / "detail.exr", detail);
    test::write_text(dir / "scene.json", scene_json(kSkin, kKey));
  }
  RunResult lookdev(const std::string& json,
                    const std::vector<std::string>& extra = {"--spp", "1"}) {
    test::write_text(dir / "look.json", json);
    std::vector<std::string> args{"lookdev", (dir / "look.json").string(), "-o",
                                  (dir / "out").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_crease(args);
  }
  void expect_bad(const std::string& json, const std::vector<std::string>& needles) {
    const RunResult r = lookdev(json);
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_NE(r.err.find("look.json"), std::string::npos) << r;
    for (const std::string& n : needles)
      EXPECT_NE(r.err.find(n), std::string::npos) << "'" << n << "' not in\n" << r;
    EXPECT_FALSE(fs::exists(dir / "out")) << r;
    EXPECT_FALSE(test::has_temporary(dir.path())) << r;
  }
  TempDir dir;
};

TEST_F(CliLookdev, RendersSheetAndMetricsHoldWhatTheyShould) {
  const RunResult r = lookdev(lookdev_json());
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("key_fill/detail sample pass 1/1"), std::string::npos) << r;
  EXPECT_NE(r.err.find("built the scene's meshes"), std::string::npos) << r;

  // Each render equals `crease render` of the equivalent scene, bit for bit, in every channel.
  std::vector<ImageFile> renders;
  for (const Lighting& l : kRig)
    for (const Variant& v : kVariants) {
      const fs::path file = dir / "out" / "renders" / "camera" / l.name / (v.name + ".exr");
      ASSERT_TRUE(fs::exists(file)) << file;
      renders.push_back(read_image(file));
      test::write_text(dir / "equivalent.json", scene_json(v.material, l.lights));
      const RunResult e = run_crease({"render", (dir / "equivalent.json").string(), "-o",
                                      (dir / "equivalent.exr").string(), "--spp", "1"});
      ASSERT_EQ(e.code, 0) << e;
      const ImageFile expected = read_image(dir / "equivalent.exr");
      const ImageFile& got = renders.back();
      EXPECT_EQ(got.header.colorspace, "ACEScg");
      ASSERT_EQ(got.header.channel_names, expected.header.channel_names) << l.name << v.name;
      ASSERT_EQ(got.pixels.bounds(), expected.pixels.bounds());
      ASSERT_EQ(got.pixels.channels(), expected.pixels.channels());
      bool equal = true;
      for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x)
          for (int c = 0; c < got.pixels.channels(); ++c)
            equal = equal && got.pixels.at(x, y, c) == expected.pixels.at(x, y, c);
      EXPECT_TRUE(equal) << l.name << "/" << v.name << " differs from crease render";
    }
  // The variants differ from one another (the overrides reached the renderer).
  EXPECT_NE(renders[0].pixels.at(8, 6, 0), renders[1].pixels.at(8, 6, 0));
  EXPECT_NE(renders[0].pixels.at(8, 6, 0), renders[2].pixels.at(8, 6, 0));

  // The sheet: rows the rig, columns the variants, each tile the render's RGB; labelled strips.
  const ImageFile sheet = read_image(dir / "out" / "contact_sheet.exr");
  EXPECT_EQ(sheet.header.colorspace, "ACEScg");
  ContactSheetOptions options;
  options.columns = int(kVariants.size());
  for (const Variant& v : kVariants) options.column_labels.push_back(v.name);
  for (const Lighting& l : kRig) options.row_labels.push_back(l.name);
  options.label_scale = 1;
  const ContactSheetLayout layout =
      contact_sheet_layout(int(renders.size()), kWidth, kHeight, options);
  ASSERT_EQ(sheet.pixels.bounds(), layout.bounds);
  for (std::size_t k = 0; k < renders.size(); ++k) {
    const int row = int(k) / options.columns, column = int(k) % options.columns;
    const int x0 = layout.row_header_width + options.gap + column * (kWidth + options.gap);
    const int y0 = layout.column_header_height + options.gap + row * (kHeight + options.gap);
    const Image rgb = beauty(renders[k]);
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x)
        for (int c = 0; c < 3; ++c)
          ASSERT_EQ(sheet.pixels.at(x0 + x, y0 + y, c), rgb.at(x, y, c))
              << k << " " << x << "," << y;
  }
  auto strip_has_text = [&](const Rect& strip) {
    for (int y = strip.y0; y < strip.y1; ++y)
      for (int x = strip.x0; x < strip.x1; ++x)
        if (sheet.pixels.at(x, y, 0) != options.background[0]) return true;
    return false;
  };
  ASSERT_GT(layout.column_header_height, 0);
  ASSERT_GT(layout.row_header_width, 0);
  EXPECT_TRUE(strip_has_text({0, 0, layout.bounds.x1, layout.column_header_height}));
  EXPECT_TRUE(
      strip_has_text({0, layout.column_header_height, layout.row_header_width, layout.bounds.y1}));
  const ImageFile png = read_image(dir / "out" / "contact_sheet.png");
  EXPECT_EQ(png.pixels.bounds(), layout.bounds);

  // metrics.json: each render against the reference variant under the same lights, computed here
  // by plain loops from the written EXRs (ꟻLIP through nodes/image/flip.h).
  std::ifstream in(dir / "out" / "metrics.json");
  const nlohmann::json metrics = nlohmann::json::parse(in);
  EXPECT_NE(metrics["command"].get<std::string>().find("lookdev"), std::string::npos);
  EXPECT_EQ(metrics["reference"], "base");
  EXPECT_EQ(metrics["display"], default_display_view().display);
  EXPECT_EQ(metrics["view"], default_display_view().view);
  ASSERT_EQ(metrics["renders"].size(), renders.size());
  for (std::size_t k = 0; k < renders.size(); ++k) {
    const nlohmann::json& m = metrics["renders"][k];
    const std::size_t l = k / kVariants.size(), v = k % kVariants.size();
    EXPECT_EQ(m["lights"], kRig[l].name);
    EXPECT_EQ(m["variant"], kVariants[v].name);
    EXPECT_EQ(m["camera"], "camera");
    EXPECT_EQ(m["status"], "ok");
    EXPECT_EQ(m["file"], fmt::format("renders/camera/{}/{}.exr", kRig[l].name, kVariants[v].name));
    const Image ref = beauty(renders[l * kVariants.size()]), test = beauty(renders[k]);
    double err = 0, sig = 0;
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x)
        for (int c = 0; c < 3; ++c) {
          err += std::pow(double(test.at(x, y, c)) - ref.at(x, y, c), 2);
          sig += std::pow(double(ref.at(x, y, c)), 2);
        }
    const Image dr = clamped_display(ref), dt = clamped_display(test);
    double mse = 0;
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x)
        for (int c = 0; c < 3; ++c) mse += std::pow(double(dt.at(x, y, c)) - dr.at(x, y, c), 2);
    mse /= 3.0 * kWidth * kHeight;
    Image map(ref.bounds(), 1);
    flip(map, dr, dt, ref.bounds());
    double flip_sum = 0;
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) flip_sum += map.at(x, y, 0);
    if (v == 0) {  // the reference itself
      EXPECT_EQ(m["relative_rmse"], 0.0);
      EXPECT_EQ(m["psnr_db"], "inf");
      EXPECT_EQ(m["flip_mean"], 0.0);
      continue;
    }
    const double rmse = std::sqrt(err / sig), psnr = 10 * std::log10(1 / mse);
    EXPECT_GT(rmse, 0);
    EXPECT_NEAR(m["relative_rmse"].get<double>(), rmse, 1e-9 * rmse) << k;
    EXPECT_NEAR(m["psnr_db"].get<double>(), psnr, 1e-9 * psnr) << k;
    EXPECT_NEAR(m["flip_mean"].get<double>(), flip_sum / (kWidth * kHeight), 1e-9) << k;
    EXPECT_GT(m["flip_mean"].get<double>(), 0) << k;
  }
}

TEST_F(CliLookdev, WithoutReferenceNoMetricsAndAPreviousOutputIsReplaced) {
  ASSERT_EQ(lookdev(lookdev_json()).code, 0);
  ASSERT_TRUE(fs::exists(dir / "out" / "metrics.json"));
  const RunResult r = lookdev(lookdev_json(""), {"--preview"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("no metrics.json"), std::string::npos) << r;
  EXPECT_FALSE(fs::exists(dir / "out" / "metrics.json"));
  EXPECT_TRUE(fs::exists(dir / "out" / "contact_sheet.exr"));
  EXPECT_TRUE(fs::exists(dir / "out" / "renders" / "camera" / "sky" / "detail.exr"));
  EXPECT_FALSE(test::has_temporary(dir.path()));
}

TEST_F(CliLookdev, DetailOverridesChangeOrRemoveTheScenesMap) {
  const std::string with_map =
      R"({"type": "lambert", "albedo": [0.6, 0.6, 0.6],
          "maps": {"detail": {"file": "detail.exr", "strength": 0.5, "mode": "rnm"}}})";
  test::write_text(dir / "scene.json", scene_json(with_map, kKey));
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(lookdev_json(""));
  j["variants"] = nlohmann::ordered_json::parse(
      R"([{"name": "stronger", "materials": {"m": {"detail": {"strength": 3}}}},
          {"name": "none", "materials": {"m": {"detail": null}}}])");
  j["lights"] =
      nlohmann::ordered_json::parse(fmt::format(R"([{{"name": "key", "lights": {}}}])", kKey));
  ASSERT_EQ(lookdev(j.dump(), {"--preview"}).code, 0);
  const std::vector<std::pair<std::string, std::string>> equivalents{
      {"stronger", R"({"type": "lambert", "albedo": [0.6, 0.6, 0.6],
          "maps": {"detail": {"file": "detail.exr", "strength": 3, "mode": "rnm"}}})"},
      {"none", R"({"type": "lambert", "albedo": [0.6, 0.6, 0.6]})"}};
  for (const auto& [name, material] : equivalents) {
    test::write_text(dir / "equivalent.json", scene_json(material, kKey));
    ASSERT_EQ(run_crease({"render", (dir / "equivalent.json").string(), "-o",
                          (dir / "equivalent.exr").string(), "--preview"})
                  .code,
              0);
    const ImageFile expected = read_image(dir / "equivalent.exr");
    const ImageFile got = read_image(dir / "out" / "renders" / "camera" / "key" / (name + ".exr"));
    ASSERT_EQ(got.pixels.size(), expected.pixels.size());
    EXPECT_EQ(
        std::memcmp(got.pixels.data(), expected.pixels.data(), got.pixels.size() * sizeof(float)),
        0)
        << name;
  }
  const ImageFile stronger =
      read_image(dir / "out" / "renders" / "camera" / "key" / "stronger.exr");
  const ImageFile none = read_image(dir / "out" / "renders" / "camera" / "key" / "none.exr");
  EXPECT_NE(
      std::memcmp(stronger.pixels.data(), none.pixels.data(), none.pixels.size() * sizeof(float)),
      0);
}

TEST_F(CliLookdev, BadInputExitsTwoNamingFileAndPathAndWritesNothing) {
  nlohmann::ordered_json good = nlohmann::ordered_json::parse(lookdev_json());
  auto with = [&](auto change) {
    nlohmann::ordered_json j = good;
    change(j);
    return j.dump();
  };
  expect_bad(with([](auto& j) { j["reference"] = "nope"; }), {"reference", "nope"});
  expect_bad(with([](auto& j) { j["variants"][2]["name"] = "base"; }),
             {"variants[2].name", "same name"});
  expect_bad(with([](auto& j) { j["lights"][1]["name"] = "key_fill"; }),
             {"lights[1].name", "same name"});
  expect_bad(with([](auto& j) {
               j["variants"][1]["materials"] = {{"skin", {{"specular", 1}}}};
             }),
             {"variants[1].materials", "skin"});
  expect_bad(with([](auto& j) { j["variants"][1]["name"] = "a/b"; }), {"variants[1].name"});
  expect_bad(with([](auto& j) { j["variants"][1]["materials"]["m"]["roughness"] = 100; }),
             {"variants[1].materials", "roughness"});
  expect_bad(with([](auto& j) { j["variants"][2]["materials"]["m"]["detail"]["file"] = "no.exr"; }),
             {"variants[2].materials", "detail", "no.exr"});
  expect_bad(with([](auto& j) { j["variants"][0]["subdiv"] = 2; }), {"variants[0]", "subdiv"});
  expect_bad(with([](auto& j) { j["lights"][0]["lights"] = nlohmann::ordered_json::array(); }),
             {"lights[0].lights"});
  expect_bad(with([](auto& j) { j["scene"] = "missing.json"; }), {"scene", "missing.json"});
  expect_bad(with([](auto& j) { j.erase("lights"); }), {"lights"});
  expect_bad(with([](auto& j) {
               j["variants"][0]["materials"] = {{"m", {{"detail", {{"strength", 2}}}}}};
             }),
             {"variants[0].materials.m.detail", "no detail map"});
  // A folder of other things is refused and kept as it was.
  test::write_text(dir / "out" / "mine.txt", "mine");
  const RunResult foreign = lookdev(lookdev_json());
  EXPECT_EQ(foreign.code, 2) << foreign;
  EXPECT_TRUE(fs::exists(dir / "out" / "mine.txt"));
  EXPECT_FALSE(fs::exists(dir / "out" / "contact_sheet.exr"));
  fs::remove_all(dir / "out");
  // A problem of the scene is named in the scene's words, after the LOOKDEV.json key.
  test::write_text(dir / "scene.json", scene_json(R"({"type": "plastic"})", kKey));
  expect_bad(lookdev_json(), {"scene", "scene.json", "materials.m.type"});
}

/// The largest |a − b| over every channel of two images of one layout.
float max_difference(const ImageFile& a, const ImageFile& b) {
  EXPECT_EQ(a.pixels.size(), b.pixels.size());
  float d = 0;
  for (std::size_t i = 0; i < std::min(a.pixels.size(), b.pixels.size()); ++i)
    d = std::max(d, std::abs(a.pixels.data()[i] - b.pixels.data()[i]));
  return d;
}

TEST_F(CliLookdev, SweepsCamerasAndMeshOverridesEqualTheScenesTheyAmountTo) {
  // A key light orbiting in 4 steps about +y, an environment map turned in 4 steps, two cameras
  // and a variant at subdivision level 2.
  Image sky(Rect::from_size(16, 8), 4);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x) {
      for (int c = 0; c < 3; ++c) sky.at(x, y, c) = float((x * 7 + y * 3 + c) % 5) * 0.3f;
      sky.at(x, y, 3) = 1;
    }
  test::write_rgba_exr(dir / "sky.exr", sky);
  nlohmann::ordered_json j;
  j["scene"] = "scene.json";
  j["cameras"] = nlohmann::ordered_json::parse(fmt::format(
      R"([{{"name": "front", "camera": {{"eye": [0, 1, 4], "target": [0, 0, 0], "up": [0, 1, 0],
                                         "fov_deg": 40, "width": {0}, "height": {1}}}}},
          {{"name": "side", "camera": {{"eye": [4, 1, 0], "target": [0, 0, 0], "up": [0, 1, 0],
                                        "fov_deg": 40, "width": {0}, "height": {1}}}}}])",
      kWidth, kHeight));
  j["variants"] = nlohmann::ordered_json::parse(
      R"([{"name": "base"},
          {"name": "fine", "meshes": [{"subdiv": {"scheme": "catmark", "level": 2}}]}])");
  j["lights"] = nlohmann::ordered_json::parse(
      R"([{"name": "orbit", "lights": [{"type": "directional", "name": "key",
                                          "direction": [1, 2, 3], "irradiance": [2, 2, 2]}],
           "sweep": {"light": "key", "steps": 4}},
          {"name": "turn", "lights": [{"type": "environment", "name": "sky", "map": "sky.exr"}],
           "sweep": {"light": "sky", "steps": 4}}])");
  const RunResult r = lookdev(j.dump(), {"--preview"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("built the scene's meshes"), std::string::npos) << r;
  EXPECT_NE(r.err.find("built variant fine's meshes"), std::string::npos) << r;

  // Step k turns the key by k · 90° about +y: (x, z) → (x cos + z sin, −x sin + z cos), worked
  // out by hand for (1, 2, 3).
  const char* directions[4] = {"[1, 2, 3]", "[3, 2, -1]", "[-1, 2, -3]", "[-3, 2, 1]"};
  const char* eyes[2] = {"[0, 1, 4]", "[4, 1, 0]"};
  const char* cameras[2] = {"front", "side"};
  for (int c = 0; c < 2; ++c)
    for (int k = 0; k < 4; ++k)
      for (int level : {1, 2}) {
        std::string scene = scene_json(
            kSkin, fmt::format(R"([{{"type": "directional", "name": "key", "direction": {},
                                     "irradiance": [2, 2, 2]}}])",
                               directions[k]));
        nlohmann::ordered_json s = nlohmann::ordered_json::parse(scene);
        s["camera"]["eye"] = nlohmann::ordered_json::parse(eyes[c]);
        s["meshes"][0]["subdiv"]["level"] = level;
        test::write_text(dir / "equivalent.json", s.dump());
        ASSERT_EQ(run_crease({"render", (dir / "equivalent.json").string(), "-o",
                              (dir / "equivalent.exr").string(), "--preview"})
                      .code,
                  0);
        const ImageFile got =
            read_image(dir / "out" / "renders" / cameras[c] / fmt::format("orbit.{:02}", k) /
                       (level == 1 ? "base.exr" : "fine.exr"));
        // The turned direction is the hand-computed one to float rounding (sin π = −8.7e-8).
        EXPECT_LT(max_difference(got, read_image(dir / "equivalent.exr")), 1e-4f)
            << cameras[c] << " step " << k << " level " << level;
      }

  // Turning the environment by 90° about +y is shifting its lat-long map a quarter of its
  // width (4 texels): toward −x, as a direction's φ grows.
  for (int k = 0; k < 4; ++k) {
    Image shifted(sky.bounds(), 4);
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 16; ++x)
        for (int c = 0; c < 4; ++c) shifted.at(x, y, c) = sky.at((x - 4 * k + 16) % 16, y, c);
    test::write_rgba_exr(dir / "shifted.exr", shifted);
    test::write_text(
        dir / "equivalent.json",
        scene_json(kSkin, R"([{"type": "environment", "name": "sky", "map": "shifted.exr"}])"));
    ASSERT_EQ(run_crease({"render", (dir / "equivalent.json").string(), "-o",
                          (dir / "equivalent.exr").string(), "--preview"})
                  .code,
              0);
    const ImageFile got =
        read_image(dir / "out" / "renders" / "front" / fmt::format("turn.{:02}", k) / "base.exr");
    const ImageFile expected = read_image(dir / "equivalent.exr");
    // Where the environment is seen directly (A = 0) the pixel is the map's value along the
    // ray: the same texel of the turned and of the shifted map, to within rounding at a texel's
    // edge. (Lit pixels differ by noise: the same random numbers pick other texels of the two.)
    const int a = channel(got, "A");
    int background = 0, differing = 0;
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        if (expected.pixels.at(x, y, a) != 0) continue;
        ++background;
        for (int c = 0; c < 3; ++c)
          differing += std::abs(got.pixels.at(x, y, c) - expected.pixels.at(x, y, c)) > 1e-5f;
      }
    EXPECT_GT(background, kWidth * kHeight / 4) << "step " << k;
    EXPECT_LE(differing, 3 * background / 20) << "step " << k;
  }

  // The sheet: a row per (camera, step), labelled with both.
  const ImageFile sheet = read_image(dir / "out" / "contact_sheet.exr");
  ContactSheetOptions options;
  options.columns = 2;
  options.column_labels = {"base", "fine"};
  options.label_scale = 1;
  for (const char* c : cameras)
    for (const char* l : {"orbit", "turn"})
      for (int k = 0; k < 4; ++k) options.row_labels.push_back(fmt::format("{} {}.{:02}", c, l, k));
  EXPECT_EQ(sheet.pixels.bounds(), contact_sheet_layout(32, kWidth, kHeight, options).bounds);
}

TEST_F(CliLookdev, ReferenceImagesGiveMetricsAndDifferencesWhereTheyExist) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(lookdev_json(""));
  ASSERT_EQ(lookdev(j.dump(), {"--preview"}).code, 0);
  fs::create_directories(dir / "ref");
  // The glossy render under key_fill as the reference photo of key_fill; none for sky.
  fs::copy_file(dir / "out" / "renders" / "camera" / "key_fill" / "glossy.exr",
                dir / "ref" / "key_fill.exr");
  j["reference"] = {{"images", "ref/{lights}.exr"}};
  const RunResult r = lookdev(j.dump(), {"--preview"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("no reference image"), std::string::npos) << r;
  EXPECT_NE(r.err.find("sky"), std::string::npos) << r;
  std::ifstream in(dir / "out" / "metrics.json");
  const nlohmann::json metrics = nlohmann::json::parse(in);
  ASSERT_EQ(metrics["renders"].size(), 6u);
  for (const nlohmann::json& m : metrics["renders"]) {
    if (m["lights"] == "sky") {
      EXPECT_FALSE(m.contains("relative_rmse")) << m;
      continue;
    }
    if (m["variant"] == "glossy") {  // identical to its reference
      EXPECT_EQ(m["relative_rmse"], 0.0);
      EXPECT_EQ(m["psnr_db"], "inf");
    } else {
      EXPECT_GT(m["relative_rmse"].get<double>(), 0);
    }
    // The absolute difference image is |test − reference| of the EXRs, pixel by pixel, stored
    // as half floats.
    const ImageFile abs = read_image(dir / "out" / m["differences"]["absolute"].get<std::string>());
    const Image test = beauty(read_image(dir / "out" / m["file"].get<std::string>()));
    const Image ref = beauty(read_image(dir / "ref" / "key_fill.exr"));
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x)
        for (int c = 0; c < 3; ++c)
          ASSERT_NEAR(abs.pixels.at(x, y, c), std::abs(test.at(x, y, c) - ref.at(x, y, c)),
                      1e-3f * std::abs(test.at(x, y, c) - ref.at(x, y, c)) + 1e-7f);  // half
    // The ꟻLIP heat map: the render's size and its colour scale's strip below.
    const ImageFile heat = read_image(dir / "out" / m["differences"]["flip"].get<std::string>());
    EXPECT_EQ(heat.pixels.bounds().width(), kWidth);
    EXPECT_EQ(heat.pixels.bounds().height(), kHeight + 21);
  }
  // A reference image of another size is refused before anything is rendered.
  test::write_rgba_exr(dir / "ref" / "sky.exr", Image(Rect::from_size(4, 4), 4));
  fs::remove_all(dir / "out");
  expect_bad(j.dump(), {"sky.exr", "4x4"});
}

TEST_F(CliLookdev, AGraphRendersTheCellsAndReportOnlyAssemblesThem) {
  // The same set-up run in one process and through a graph: the frames equal the renders.
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(lookdev_json());
  j["lights"].push_back(nlohmann::ordered_json::parse(
      R"({"name": "orbit", "lights": [{"type": "sphere", "name": "lamp", "center": [3, 1, 2],
                                        "radius": 0.5, "radiance": [4, 4, 4]}],
          "sweep": {"light": "lamp", "steps": 3}})"));
  ASSERT_EQ(lookdev(j.dump(), {"--preview"}).code, 0);
  fs::rename(dir / "out", dir / "direct");
  const fs::path graph = dir / "farm" / "look graph.json";  // a space: quoted where it is shown
  fs::create_directories(graph.parent_path());
  const RunResult g = lookdev(j.dump(), {"--preview", "--graph", graph.string()});
  ASSERT_EQ(g.code, 0) << g;
  EXPECT_FALSE(fs::exists(dir / "out")) << g;
  const int frames = 1 * 5 * 3;
  EXPECT_NE(g.err.find(fmt::format("--frames 1-{}", frames)), std::string::npos) << g;
  EXPECT_NE(g.err.find("'"), std::string::npos) << g;
  const RunResult run =
      run_crease({"run", graph.string(), "--frames", fmt::format("1-{}", frames), "--quiet"});
  ASSERT_EQ(run.code, 0) << run;
  const RunResult report = lookdev(j.dump(), {"--report-only", "--graph", graph.string()});
  ASSERT_EQ(report.code, 0) << report;
  for (const char* l : {"key_fill", "sky", "orbit.00", "orbit.01", "orbit.02"})
    for (const Variant& v : kVariants) {
      const fs::path name = fs::path("renders") / "camera" / l / (v.name + ".exr");
      // Equal but for float rounding of the turned lamp's centre written as text.
      EXPECT_LT(max_difference(read_image(dir / "out" / name), read_image(dir / "direct" / name)),
                1e-4f)
          << name;
    }
  std::ifstream a(dir / "out" / "metrics.json"), b(dir / "direct" / "metrics.json");
  const nlohmann::json ma = nlohmann::json::parse(a), mb = nlohmann::json::parse(b);
  ASSERT_EQ(ma["renders"].size(), mb["renders"].size());
  for (std::size_t k = 0; k < ma["renders"].size(); ++k) {
    if (ma["renders"][k]["relative_rmse"].is_number()) {
      EXPECT_NEAR(ma["renders"][k]["relative_rmse"].get<double>(),
                  mb["renders"][k]["relative_rmse"].get<double>(), 1e-4);
    }
  }

  // Writing the graph again keeps the frames whose scenes did not change and removes the renders
  // of those that did (variant glossy: frames 2, 5, 8, 11, 14), which have not run yet: failed
  // cells, shown, listed, exit 1, the folder still whole.
  const fs::path frames_dir = graph.parent_path() / "look graph.frames";
  ASSERT_EQ(lookdev(j.dump(), {"--preview", "--graph", graph.string()}).code, 0);
  for (int f = 1; f <= frames; ++f)
    EXPECT_TRUE(fs::exists(frames_dir / fmt::format("{:04}.exr", f))) << f;
  j["variants"][1]["materials"]["m"]["roughness"] = 0.5;
  ASSERT_EQ(lookdev(j.dump(), {"--preview", "--graph", graph.string()}).code, 0);
  for (int f = 1; f <= frames; ++f)
    EXPECT_EQ(fs::exists(frames_dir / fmt::format("{:04}.exr", f)), f % 3 != 2) << f;
  const RunResult partial = lookdev(j.dump(), {"--report-only", "--graph", graph.string()});
  EXPECT_EQ(partial.code, 1) << partial;
  EXPECT_NE(partial.err.find("5 of 15 renders failed"), std::string::npos) << partial;
  std::ifstream c(dir / "out" / "metrics.json");
  const nlohmann::json mc = nlohmann::json::parse(c);
  EXPECT_EQ(mc["renders"][4]["status"], "failed");
  EXPECT_NE(mc["renders"][4]["error"].get<std::string>().find("0005.exr"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out" / "renders" / "camera" / "sky" / "glossy.exr"));
  EXPECT_TRUE(fs::exists(dir / "out" / "index.html"));
  EXPECT_FALSE(test::has_temporary(dir.path()));
  // --report-only needs the graph.
  EXPECT_EQ(lookdev(j.dump(), {"--report-only"}).code, 2);
}

}  // namespace
}  // namespace crease
