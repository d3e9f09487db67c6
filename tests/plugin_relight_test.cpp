// SPDX-License-Identifier: Apache-2.0
// The Relight node rendered through the test host in every mode equals `crease render` on the
// same scene (the Detail input and the key light written into the SCENE.json the program
// reads); interactive renders are the program's --preview; abort and a missing scene file come
// back as an error status, the latter with a message naming the file.
#include <algorithm>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/atomic_output.h"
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

// The scene as the program reads it: a subdivided UV sphere, Lambert, a sky; with the node's
// Detail input and key light written in.
std::string scene_json(int width, int height, const std::string& detail, bool key) {
  return fmt::format(
      R"({{"camera": {{"eye": [0, 0.5, 3.5], "target": [0, 0, 0], "up": [0, 1, 0],
                       "fov_deg": 45, "width": {}, "height": {}}},
      "meshes": [{{"obj": "sphere.obj", "subdiv": {{"scheme": "catmark", "level": 1}}, "material": "skin"}}],
      "materials": {{"skin": {{"type": "lambert", "albedo": [0.7, 0.55, 0.45]{}}}}},
      "lights": [{{"type": "environment", "color": [0.2, 0.25, 0.3]}}{}],
      "samples": 2, "max_depth": 3}})",
      width, height,
      detail.empty()
          ? ""
          : fmt::format(R"(, "maps": {{"detail": {{"file": "{}", "strength": 0.8}}}})", detail),
      key ? R"(, {"type": "directional", "name": "key", "direction": [0.5, 0.8, 1], "irradiance": [2, 1.8, 1.6]})"
          : "");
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
    AtomicOutput out(dir / "sphere.obj", {});
    write_mesh_file(out, test::uv_sphere(1, 8, 16));
    scene = test::write_text(dir / "scene.json", scene_json(kWidth, kHeight, "", false));
  }
  NodeRun relight_run(const RenderMode& mode) const {
    NodeRun run;
    run.plugin = "org.crease.Relight";
    run.strings["scene_file"] = scene.string();
    run.inputs["Detail"] = test::at_scale(texture, kTexture.height(), mode);
    run.values["detail_strength"] = {0.8};
    run.values["key"] = {1};
    run.values["key_direction"] = {0.5, 0.8, 1};
    run.values["key_irradiance"] = {2, 1.8, 1.6};
    run.output_top = int(kHeight * mode.scale);
    run.project = {0, 0, kWidth, kHeight};
    return run;
  }
  // The program on the scene with the node's inputs written in, at the mode's scale.
  fs::path cli(const RenderMode& mode, const NodeRun& run, const std::string& extra = "") const {
    const std::string name = mode.name + extra;
    const fs::path map =
        test::write_exr(dir / (name + "_detail.exr"), run.inputs.at("Detail").pixels);
    const fs::path json = test::write_text(
        dir / (name + ".json"),
        scene_json(int(kWidth * mode.scale), int(kHeight * mode.scale), map.string(), true));
    const fs::path out = dir / (name + "_beauty.exr");
    std::vector<std::string> args{"render", json.string(), "-o", out.string()};
    if (!extra.empty()) args.push_back(extra);
    const test::RunResult r = test::run_crease(args);
    EXPECT_EQ(r.code, 0) << r;
    return r.code == 0 ? out : fs::path();
  }
  TempDir dir;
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
  run.values["key"] = {0};
  const RunResult r = run_node(run, mode);
  ASSERT_EQ(r.status, 0) << describe(r);
  const fs::path json =
      test::write_text(dir / "plain.json", scene_json(kWidth / 2, kHeight / 2, "", false));
  const test::RunResult cli =
      test::run_crease({"render", json.string(), "-o", (dir / "plain.exr").string()});
  ASSERT_EQ(cli.code, 0) << cli;
  const Image expected = test::read_rgba(dir / "plain.exr");
  EXPECT_EQ(test::compare(r.output, expected, expected.bounds()).max, 0);
}

}  // namespace
}  // namespace crease
