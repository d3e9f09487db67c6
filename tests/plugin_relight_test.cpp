// SPDX-License-Identifier: Apache-2.0
// The Relight node rendered through the test host in every mode equals `crease render` on the
// same scene (the Detail input and the parameters' lights written into the SCENE.json the
// program reads), for the beauty and for each AOV output (the program's channels, with the
// beauty's A); interactive renders are the program's --preview; abort, a missing scene file and
// an unknown output light come back as an error status with a message naming what is wrong.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/atomic_output.h"
#include "io/image_file.h"
#include "io/mesh_file.h"
#include "tests/cli_run.h"
#include "tests/plugin_test_support.h"
#include "tests/synthetic_meshes.h"
#include "tests/synthetic_normals.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;
using namespace test::ofx_host;
using test::TempDir;

constexpr int kWidth = 32, kHeight = 24;
constexpr Rect kTexture{0, 0, 32, 16};

// The parameters' light 1 (directional) as the program reads it.
constexpr const char* kLight1 =
    R"({"type": "directional", "name": "slot1", "direction": [0.5, 0.8, 1], "irradiance": [2, 1.8, 1.6]})";

// The scene as the program reads it: a subdivided UV sphere, Lambert (or skin, whose specular
// lobes give the specular AOV something), a sky `sky` times the scene's (none at 0); with the
// node's Detail input and `lights` (the JSON of further lights, each with a leading comma)
// written in.
std::string scene_json(int width, int height, const std::string& detail, const std::string& lights,
                       const std::string& material = "lambert", double sky = 1) {
  std::string all =
      sky > 0 ? fmt::format(R"({{"type": "environment", "name": "sky", "color": [{}, {}, {}]}})",
                            0.2 * sky, 0.25 * sky, 0.3 * sky) +
                    lights
              : lights.substr(std::min<std::size_t>(lights.size(), 2));
  return fmt::format(
      R"({{"camera": {{"eye": [0, 0.5, 3.5], "target": [0, 0, 0], "up": [0, 1, 0],
                       "fov_deg": 45, "width": {}, "height": {}}},
      "meshes": [{{"obj": "sphere.obj", "subdiv": {{"scheme": "catmark", "level": 1}}, "material": "skin"}}],
      "materials": {{"skin": {{"type": "{}", "albedo": [0.7, 0.55, 0.45]{}}}}},
      "lights": [{}],
      "samples": 2, "max_depth": 3}})",
      width, height, material,
      detail.empty()
          ? ""
          : fmt::format(R"(, "maps": {{"detail": {{"file": "{}", "strength": 0.8}}}})", detail),
      all);
}

// A tangent-space difference map: wavy unit normals minus the flat (0, 0, 1).
Image detail_texture() {
  Image d = test::wavy_normals(0.6, kTexture);
  for (int y = kTexture.y0; y < kTexture.y1; ++y)
    for (int x = kTexture.x0; x < kTexture.x1; ++x) d.at(x, y, 2) -= 1.0f;
  return d;
}

class PluginRelight : public ::testing::Test {
 protected:
  void SetUp() override {
    test::write_mesh(dir / "sphere.obj", test::uv_sphere(1, 8, 16));
    scene = test::write_text(dir / "scene.json", scene_json(kWidth, kHeight, "", ""));
  }
  NodeRun relight_run(const RenderMode& mode) const {
    NodeRun run;
    run.plugin = "org.crease.Relight";
    run.strings["scene_file"] = scene.string();
    run.inputs["Detail"] = test::at_scale(texture, kTexture.height(), mode);
    run.values["detail_strength"] = {0.8};
    run.values["light1"] = {1};
    run.values["light1_direction"] = {0.5, 0.8, 1};
    run.values["light1_color"] = {1, 0.9, 0.8};
    run.values["light1_intensity"] = {2};
    run.output_top = int(kHeight * mode.scale);
    run.project = {0, 0, kWidth, kHeight};
    return run;
  }
  // The program on the scene with the node's inputs written in, at the mode's scale (`lights`:
  // the parameters' lights as JSON; `extra`: more arguments).
  fs::path cli(const RenderMode& mode, const NodeRun& run, const std::string& extra = "",
               const std::string& lights = std::string(", ") + kLight1,
               const std::string& material = "lambert", double sky = 1) const {
    const std::string name = mode.name + extra + std::to_string(counter++);
    const fs::path map =
        test::write_exr(dir / (name + "_detail.exr"), run.inputs.at("Detail").pixels);
    const fs::path json = test::write_text(
        dir / (name + ".json"), scene_json(int(kWidth * mode.scale), int(kHeight * mode.scale),
                                           map.string(), lights, material, sky));
    const fs::path out = dir / (name + "_beauty.exr");
    std::vector<std::string> args{"render", json.string(), "-o", out.string()};
    if (!extra.empty()) {
      const std::size_t space = extra.find(' ');
      args.push_back(extra.substr(0, space));
      if (space != std::string::npos) args.push_back(extra.substr(space + 1));
    }
    const test::RunResult r = test::run_crease(args);
    EXPECT_EQ(r.code, 0) << r;
    return r.code == 0 ? out : fs::path();
  }
  TempDir dir;
  mutable int counter = 0;
  fs::path scene;
  Image texture = detail_texture();
};

TEST_F(PluginRelight, EqualsCreaseRenderInEveryMode) {
  const auto worst = test::expect_matches_cli(
      [&](const RenderMode& mode) { return relight_run(mode); },
      [&](const RenderMode& mode, const NodeRun& run) { return cli(mode, run); }, 0, 4);
  ASSERT_EQ(worst.size(), 4u);
  EXPECT_EQ(worst[0], 0);
}

// At a pixel aspect ratio of 2 the node's frame is twice as wide in canonical coordinates and
// the camera's pixels in pixel coordinates: the program's image, every pixel of it.
TEST_F(PluginRelight, NonSquarePixelsAreTheCamerasPixels) {
  const auto worst = test::expect_matches_cli(
      [&](const RenderMode& mode) {
        NodeRun run = relight_run(mode);
        run.inputs["Detail"].par = 2;
        run.project_par = 2;
        run.project = {0, 0, 2 * kWidth, kHeight};
        return run;
      },
      [&](const RenderMode& mode, const NodeRun& run) { return cli(mode, run); }, 0, 4);
  ASSERT_EQ(worst.size(), 4u);
  EXPECT_EQ(worst[0], 0);
}

TEST_F(PluginRelight, InteractiveRendersAreThePreview) {
  const RenderMode mode = standard_modes()[0];
  NodeRun run = relight_run(mode);
  run.interactive = true;
  const fs::path preview = cli(mode, run, "--preview");
  ASSERT_FALSE(preview.empty());
  const RunResult r = run_node(run, mode);
  ASSERT_EQ(r.status, 0) << describe(r);
  const Image expected = test::read_rgba(preview);
  ASSERT_EQ(r.output.bounds(), expected.bounds());
  EXPECT_EQ(test::compare(r.output, expected, expected.bounds()).max, 0);
  // And it differs from the full render (direct light only, one sample).
  const Image full = test::read_rgba(cli(mode, relight_run(mode)));
  EXPECT_GT(test::compare(full, expected, expected.bounds()).max, 0.01);
}

TEST_F(PluginRelight, ALightDraggedInteractivelyGivesEachPositionsPreview) {
  // One instance renders while the light's direction changes (the node keeps its camera hits,
  // shading points and the sky's share between renders): each render is the program's preview
  // with the light where it is then.
  const RenderMode mode = standard_modes()[0];
  NodeRun run = relight_run(mode);
  run.interactive = true;
  const std::vector<std::vector<double>> directions{{0.2, 0.9, 1}, {-0.4, 0.6, 1}, {-0.4, 0.6, 1}};
  for (const auto& d : directions) run.then.push_back({{"light1_direction", d}});
  const RunResult r = run_node(run, mode);
  ASSERT_EQ(r.status, 0) << describe(r);
  ASSERT_EQ(r.then_outputs.size(), directions.size());
  for (std::size_t i = 0; i < directions.size(); ++i) {
    SCOPED_TRACE(i);
    const std::string light = fmt::format(
        R"(, {{"type": "directional", "name": "slot1", "direction": [{}, {}, {}], "irradiance": [2, 1.8, 1.6]}})",
        directions[i][0], directions[i][1], directions[i][2]);
    const Image expected = test::read_rgba(cli(mode, run, "--preview", light));
    ASSERT_EQ(r.then_outputs[i].bounds(), expected.bounds());
    EXPECT_EQ(test::compare(r.then_outputs[i], expected, expected.bounds()).max, 0);
  }
  EXPECT_GT(test::compare(r.then_outputs[0], r.output, r.output.bounds()).max, 0.01);
}

TEST_F(PluginRelight, AnAbortedRenderFailsQuietly) {
  const RenderMode mode = standard_modes()[0];
  NodeRun run = relight_run(mode);
  run.abort = true;
  const RunResult r = run_node(run, mode);
  EXPECT_EQ(r.status, 1) << describe(r);
  EXPECT_EQ(r.failed_action, "OfxImageEffectActionRender");
  EXPECT_TRUE(r.messages.empty()) << describe(r);
  EXPECT_EQ(r.unreleased_images, 0u);
}

TEST_F(PluginRelight, AMissingSceneFileIsAnErrorNamingIt) {
  for (const RenderMode& mode : standard_modes()) {
    SCOPED_TRACE(mode.name);
    NodeRun run = relight_run(mode);
    run.strings["scene_file"] = (dir / "nowhere.json").string();
    const RunResult r = run_node(run, mode);
    EXPECT_EQ(r.status, 1) << describe(r);
    EXPECT_TRUE(std::any_of(r.messages.begin(), r.messages.end(), [](const std::string& m) {
      return m.find("nowhere.json") != std::string::npos;
    })) << describe(r);
  }
}

TEST_F(PluginRelight, AMissingOptionalDetailRendersTheSceneAsItIs) {
  const RenderMode mode = standard_modes()[1];
  NodeRun run = relight_run(mode);
  run.inputs.erase("Detail");
  run.values["light1"] = {0};
  const RunResult r = run_node(run, mode);
  ASSERT_EQ(r.status, 0) << describe(r);
  const fs::path json =
      test::write_text(dir / "plain.json", scene_json(kWidth / 2, kHeight / 2, "", ""));
  const test::RunResult cli =
      test::run_crease({"render", json.string(), "-o", (dir / "plain.exr").string()});
  ASSERT_EQ(cli.code, 0) << cli;
  const Image expected = test::read_rgba(dir / "plain.exr");
  EXPECT_EQ(test::compare(r.output, expected, expected.bounds()).max, 0);
}

// Each AOV output is the program's channels of that AOV, with the beauty's A (coverage); N and Z
// are declared unpremultiplied, the rest premultiplied.
TEST_F(PluginRelight, EachAovOutputIsTheProgramsChannels) {
  const RenderMode mode = standard_modes()[0];
  struct Case {
    int output;
    std::string channels;  // the program's, read into R, G, B
  };
  const std::vector<Case> cases{{1, "albedo.R,albedo.G,albedo.B"},
                                {2, "N.x,N.y,N.z"},
                                {3, "Z,Z,Z"},
                                {4, "diffuse.R,diffuse.G,diffuse.B"},
                                {5, "specular.R,specular.G,specular.B"},
                                {6, "slot1.R,slot1.G,slot1.B"}};
  const fs::path exr = cli(mode, relight_run(mode), "--aov albedo,N,Z,diffuse,specular,lights",
                           std::string(", ") + kLight1, "skin");
  ASSERT_FALSE(exr.empty());
  const Image beauty = test::read_rgba(exr);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.channels);
    NodeRun run = relight_run(mode);
    run.values["output"] = {double(c.output)};
    run.strings["output_light"] = "slot1";
    // The skin material, as the program's scene has it.
    const fs::path skin = test::write_text(dir / fmt::format("skin{}.json", c.output),
                                           scene_json(kWidth, kHeight, "", "", "skin"));
    run.strings["scene_file"] = skin.string();
    const RunResult r = run_node(run, mode);
    ASSERT_EQ(r.status, 0) << describe(r);
    ReadOptions options;
    options.channels = c.channels;
    const Image aov = read_image(exr, options).pixels;
    ASSERT_EQ(r.output.bounds(), aov.bounds());
    double worst = 0;
    long differing = 0;
    for (int y = aov.bounds().y0; y < aov.bounds().y1; ++y)
      for (int x = aov.bounds().x0; x < aov.bounds().x1; ++x) {
        for (int k = 0; k < 3; ++k) {
          const float a = r.output.at(x, y, k), b = aov.at(x, y, k);
          if (a == b) continue;  // Z is +inf where nothing was hit, in both
          worst = std::max(worst, double(std::abs(a - b)));
          ++differing;
        }
        EXPECT_EQ(r.output.at(x, y, 3), beauty.at(x, y, 3));
      }
    EXPECT_EQ(differing, 0) << "largest difference " << worst;
  }
}

// The scene's lights can be dropped or scaled, and each slot type is the program's light.
TEST_F(PluginRelight, SceneLightsAndEveryLightTypeAreTheProgramsLights) {
  const RenderMode mode = standard_modes()[0];
  struct Case {
    std::string name;
    std::map<std::string, std::vector<double>> values;
    std::string lights;  // for the program, after the sky
    double sky;          // the program's sky, as a multiple of the scene's
  };
  const std::vector<Case> cases{
      {"scene gain 2", {{"scene_light_gain", {2}}}, std::string(", ") + kLight1, 2},
      {"sphere",
       {{"light1_type", {1}}, {"light1_position", {1, 2, 3}}, {"light1_radius", {0.4}}},
       R"(, {"type": "sphere", "name": "slot1", "center": [1, 2, 3], "radius": 0.4, "radiance": [2, 1.8, 1.6]})",
       1},
      // An environment light replaces the scene's.
      {"environment",
       {{"light1_type", {2}}},
       R"(, {"type": "environment", "name": "slot1", "color": [2, 1.8, 1.6]})",
       0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    NodeRun run = relight_run(mode);
    for (const auto& [name, value] : c.values) run.values[name] = value;
    const RunResult r = run_node(run, mode);
    ASSERT_EQ(r.status, 0) << describe(r);
    const Image expected = test::read_rgba(cli(mode, run, "", c.lights, "lambert", c.sky));
    ASSERT_EQ(r.output.bounds(), expected.bounds());
    EXPECT_EQ(test::compare(r.output, expected, expected.bounds()).max, 0);
  }
  // Without the scene's lights: light 1 alone.
  NodeRun run = relight_run(mode);
  run.values["scene_lights"] = {0};
  const RunResult r = run_node(run, mode);
  ASSERT_EQ(r.status, 0) << describe(r);
  const Image with_sky = test::read_rgba(cli(mode, run));
  EXPECT_GT(test::compare(r.output, with_sky, with_sky.bounds()).max, 0.01);
  const Image dark_sky =
      test::read_rgba(cli(mode, run, "", std::string(", ") + kLight1, "lambert", 0));
  EXPECT_EQ(test::compare(r.output, dark_sky, dark_sky.bounds()).max, 0);
}

TEST_F(PluginRelight, TwoEnvironmentLightsAreAnErrorNamingThem) {
  const RenderMode mode = standard_modes()[0];
  NodeRun run = relight_run(mode);
  run.values["light1_type"] = {2};
  run.values["light3"] = {1};
  run.values["light3_type"] = {2};
  const RunResult r = run_node(run, mode);
  EXPECT_EQ(r.status, 1) << describe(r);
  EXPECT_TRUE(std::any_of(r.messages.begin(), r.messages.end(), [](const std::string& m) {
    return m.find("slot3") != std::string::npos && m.find("slot1") != std::string::npos;
  })) << describe(r);
}

TEST_F(PluginRelight, AnUnknownOutputLightIsAnErrorNamingIt) {
  const RenderMode mode = standard_modes()[0];
  NodeRun run = relight_run(mode);
  run.values["output"] = {6};
  run.strings["output_light"] = "rim";
  const RunResult r = run_node(run, mode);
  EXPECT_EQ(r.status, 1) << describe(r);
  EXPECT_TRUE(std::any_of(r.messages.begin(), r.messages.end(), [](const std::string& m) {
    return m.find("'rim'") != std::string::npos && m.find("slot1") != std::string::npos;
  })) << describe(r);
}

TEST_F(PluginRelight, ValuesBeyondTheDeclaredBoundsAreErrorsNamingTheParameter) {
  // A host need not enforce OfxParamPropMin/Max or a menu's length: an output past the menu read
  // past an array, a sphere of radius 0 rendered NaN, negative samples and gains were taken.
  const RenderMode mode = standard_modes()[0];
  for (const auto& [name, value, message] :
       std::vector<std::tuple<std::string, std::vector<double>, std::string>>{
           {"output", {40}, "Output: option 40 does not exist"},
           {"samples", {-4}, "Samples: -4 is outside its range 0 to 1048576"},
           {"scene_light_gain", {-1}, "Scene light gain: -1 is outside its range 0 to 1000000000"},
           {"light1_radius", {0}, "Light 1 radius: 0 is outside its range 1e-06 to 1000000000"},
           {"light1_position", {0, std::nan(""), 1}, "Light 1 position: nan is outside"}}) {
    SCOPED_TRACE(name);
    NodeRun run = relight_run(mode);
    run.values["light1"] = {1};
    run.values["light1_type"] = {1};
    run.values[name] = value;
    const RunResult r = run_node(run, mode);
    EXPECT_EQ(r.status, 1) << describe(r);
    const std::string& wanted = message;
    EXPECT_TRUE(std::any_of(r.messages.begin(), r.messages.end(), [&](const std::string& m) {
      return m.find(wanted) != std::string::npos;
    })) << describe(r);
  }
}

}  // namespace
}  // namespace crease
