// SPDX-License-Identifier: Apache-2.0
// `crease render` as users and scripts see it: a round trip through SCENE.json, OBJ and EXR
// files (the file holds exactly what the library renders), frame sequences, and bad
// input (exit 2, a message naming the file and the JSON path, nothing written).
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/atomic_output.h"
#include "io/image_file.h"
#include "io/mesh_file.h"
#include "renderer/integrator.h"
#include "renderer/scene_file.h"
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
using test::write_mesh;

/// A scene of a subdivided cube under a key light and a sky; `material`, `lights` and `subdiv`
/// replace the defaults when given (JSON text).
std::string scene_json(
    const std::string& obj = "cube.obj",
    const std::string& material = R"({"type": "lambert", "albedo": [0.7, 0.6, 0.5]})",
    const std::string& lights =
        R"([{"type": "directional", "name": "key", "direction": [1, 2, 3],
                                "irradiance": [2, 2, 2]},
                               {"type": "environment", "color": [0.2, 0.3, 0.4]}])",
    const std::string& subdiv = R"({"scheme": "catmark", "level": 2})") {
  return fmt::format(R"({{"camera": {{"eye": [0, 1, 4], "target": [0, 0, 0], "up": [0, 1, 0],
                                      "fov_deg": 40, "width": 16, "height": 12}},
      "meshes": [{{"obj": "{}", "subdiv": {}, "material": "m"}}],
      "materials": {{"m": {}}}, "lights": {}, "samples": 2, "max_depth": 3}})",
                     obj, subdiv, material, lights);
}

class CliRender : public ::testing::Test {
 protected:
  void SetUp() override { write_mesh(dir / "cube.obj", test::cube_mesh(1)); }
  /// Runs `crease render` on `json` and expects bad input naming `fragments`, nothing written.
  void expect_bad(const std::string& json, const std::vector<std::string>& fragments) {
    test::write_text(dir / "scene.json", json);
    const RunResult r =
        run_crease({"render", (dir / "scene.json").string(), "-o", (dir / "out.exr").string()});
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_NE(r.err.find("scene.json"), std::string::npos) << r;
    for (const std::string& f : fragments)
      EXPECT_NE(r.err.find(f), std::string::npos) << f << "\n" << r;
    EXPECT_FALSE(fs::exists(dir / "out.exr"));
  }
  TempDir dir;
};

TEST_F(CliRender, RoundTripHoldsWhatTheLibraryRenders) {
  test::write_text(dir / "scene.json", scene_json());
  const RunResult r = run_crease({"render", (dir / "scene.json").string(), "-o",
                                  (dir / "out.exr").string(), "--png", (dir / "out.png").string(),
                                  "--aov", "albedo,N,Z,diffuse,specular,lights"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("sample pass 2/2"), std::string::npos) << r;
  const ImageFile file = read_image(dir / "out.exr");
  EXPECT_EQ(file.header.colorspace, "ACEScg");
  const std::vector<std::string> expected{
      "R",         "G",         "B",          "A",          "albedo.R",   "albedo.G",
      "albedo.B",  "N.x",       "N.y",        "N.z",        "Z",          "diffuse.R",
      "diffuse.G", "diffuse.B", "specular.R", "specular.G", "specular.B", "key.R",
      "key.G",     "key.B",     "light1.R",   "light1.G",   "light1.B"};
  // OIIO orders the channels it reads as the file stores them: compare as sets of names.
  std::vector<std::string> names = file.header.channel_names, sorted = expected;
  std::sort(names.begin(), names.end());
  std::sort(sorted.begin(), sorted.end());
  ASSERT_EQ(names, sorted);

  // The library, called directly on the same scene, gives the same floats.
  const renderer::SceneFile scene_file = renderer::read_scene_file(dir / "scene.json");
  const renderer::RenderScene scene(scene_file.scene);
  const renderer::AovLayout layout({"albedo", "N", "Z", "diffuse", "specular", "lights"},
                                   scene_file.scene.lights);
  Image direct(Rect::from_size(16, 12), layout.channels());
  renderer::render(scene, layout, {}, direct.bounds(), direct);
  const std::vector<std::string> ours = layout.channel_names();
  for (std::size_t c = 0; c < ours.size(); ++c) {
    const auto it =
        std::find(file.header.channel_names.begin(), file.header.channel_names.end(), ours[c]);
    const int fc = int(it - file.header.channel_names.begin());
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 16; ++x)
        ASSERT_EQ(file.pixels.at(x, y, fc), direct.at(x, y, int(c)))
            << ours[c] << " " << x << "," << y;
  }
  const ImageFile png = read_image(dir / "out.png");
  EXPECT_EQ(png.pixels.bounds(), Rect::from_size(16, 12));
  EXPECT_EQ(png.header.channel_names.size(), 3u);
}

TEST_F(CliRender, FramesExpandTokensAndChangeTheNoise) {
  test::write_text(dir / "scene.json", scene_json());
  const RunResult r =
      run_crease({"render", (dir / "scene.json").string(), "-o", (dir / "out.####.exr").string(),
                  "--frames", "7-8", "--spp", "1"});
  ASSERT_EQ(r.code, 0) << r;
  const ImageFile a = read_image(dir / "out.0007.exr"), b = read_image(dir / "out.0008.exr");
  EXPECT_NE(std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)), 0);
  const RunResult no_token = run_crease({"render", (dir / "scene.json").string(), "-o",
                                         (dir / "out.exr").string(), "--frames", "1-2"});
  EXPECT_EQ(no_token.code, 2) << no_token;
}

TEST_F(CliRender, PreviewIsOneDirectSample) {
  test::write_text(dir / "scene.json", scene_json());
  const RunResult r = run_crease(
      {"render", (dir / "scene.json").string(), "-o", (dir / "out.exr").string(), "--preview"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("sample pass 1/1"), std::string::npos) << r;
}

TEST_F(CliRender, EdgeLengthChoosesTheLevelAndSaysWhich) {
  // Halving the edge length asks for one level more (each halves the edges), four times the
  // triangles: the cube's 6 quads give 12 × 4^L.
  std::vector<int> levels;
  for (const double px : {8.0, 4.0}) {
    test::write_text(
        dir / "scene.json",
        scene_json("cube.obj", R"({"type": "lambert"})",
                   R"([{"type": "directional", "direction": [0, 1, 1], "irradiance": [1, 1, 1]}])",
                   fmt::format(R"({{"scheme": "catmark", "edge_px": {}}})", px)));
    const RunResult r = run_crease(
        {"render", (dir / "scene.json").string(), "-o", (dir / "out.exr").string(), "--preview"});
    ASSERT_EQ(r.code, 0) << r;
    const std::size_t at = r.err.find(fmt::format("cube.obj at level "));
    ASSERT_NE(at, std::string::npos) << r;
    const int level = std::stoi(r.err.substr(at + std::strlen("cube.obj at level ")));
    EXPECT_NE(r.err.find(fmt::format("at level {} for edges of {} px", level, px)),
              std::string::npos)
        << r;
    EXPECT_NE(r.err.find(fmt::format("({} triangles;", 12 << (2 * level))), std::string::npos) << r;
    levels.push_back(level);
  }
  EXPECT_GE(levels[0], 1);
  EXPECT_EQ(levels[1], levels[0] + 1);
}

TEST_F(CliRender, SubdivisionNeedsOneOfLevelAndEdgeLength) {
  const std::string
      material = R"({"type": "lambert"})",
      lights = R"([{"type": "directional", "direction": [0, 1, 1], "irradiance": [1, 1, 1]}])";
  // Scheme none accepts, and ignores, a level (docs/formats/scene.md, "Subdivision").
  test::write_text(dir / "scene.json",
                   scene_json("cube.obj", material, lights, R"({"scheme": "none", "level": 0})"));
  const RunResult none = run_crease(
      {"render", (dir / "scene.json").string(), "-o", (dir / "out.exr").string(), "--preview"});
  EXPECT_EQ(none.code, 0) << none;
  EXPECT_NE(none.err.find("(12 triangles)"), std::string::npos) << none;
  fs::remove(dir / "out.exr");
  expect_bad(scene_json("cube.obj", material, lights,
                        R"({"scheme": "catmark", "level": 2, "edge_px": 2})"),
             {"meshes[0].subdiv", "edge_px"});
  expect_bad(scene_json("cube.obj", material, lights, R"({"scheme": "loop"})"),
             {"meshes[0].subdiv", "level"});
  expect_bad(scene_json("cube.obj", material, lights, R"({"scheme": "catmark", "edge_px": 0})"),
             {"meshes[0].subdiv.edge_px", "pixels"});
  // 64² quads in view: edges of 0.001 px need 7 levels, 1.3e8 triangles, over the budget.
  write_mesh(dir / "grid.obj",
             test::grid_mesh(
                 [](const Eigen::Vector2d& uv) { return Eigen::Vector3d(uv.x(), uv.y(), 0); }, 64));
  expect_bad(scene_json("grid.obj", material, lights, R"({"scheme": "catmark", "edge_px": 0.001})"),
             {"meshes[0].subdiv", "level 7 (for edges of 0.001 px) would make", "raise edge_px"});
}

/// `json` (an object's text) with `key_and_value` added at its end.
std::string with_key(std::string json, const std::string& key_and_value) {
  return json.insert(json.rfind('}'), ", " + key_and_value);
}

TEST_F(CliRender, TheScenesAovsAreWrittenUnlessTheOptionSaysOtherwise) {
  test::write_text(dir / "scene.json", with_key(scene_json(), R"("aovs": ["N", "lights"])"));
  const auto channels = [&](std::vector<std::string> extra) {
    std::vector<std::string> args{"render", (dir / "scene.json").string(), "-o",
                                  (dir / "out.exr").string(), "--preview"};
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = run_crease(args);
    EXPECT_EQ(r.code, 0) << r;
    std::vector<std::string> names = read_image(dir / "out.exr").header.channel_names;
    std::sort(names.begin(), names.end());
    return names;
  };
  using Names = std::vector<std::string>;
  EXPECT_EQ(channels({}), (Names{"A", "B", "G", "N.x", "N.y", "N.z", "R", "key.B", "key.G", "key.R",
                                 "light1.B", "light1.G", "light1.R"}));
  EXPECT_EQ(channels({"--aov", "Z"}), (Names{"A", "B", "G", "R", "Z"}));
  fs::remove(dir / "out.exr");
  expect_bad(with_key(scene_json(), R"("aovs": ["N", "bogus"])"), {"aovs", "bogus"});
  expect_bad(with_key(scene_json(), R"("aovs": ["N", 3])"), {"aovs[1]", "string"});
}

TEST_F(CliRender, SamplerAndAdaptiveSamplingAreCheckedWhereTheyAreWritten) {
  expect_bad(with_key(scene_json(), R"("sampler": "halton")"),
             {"sampler", "halton", "sobol or independent"});
  expect_bad(with_key(scene_json(), R"("adaptive": {"min_samples": 4})"),
             {"adaptive", "threshold"});
  expect_bad(with_key(scene_json(), R"("adaptive": {"threshold": 0})"),
             {"adaptive.threshold", "(0, 1]"});
  expect_bad(with_key(scene_json(), R"("adaptive": {"threshold": 0.01, "min_samples": 1})"),
             {"adaptive.min_samples", "2 to"});
  expect_bad(with_key(scene_json(), R"("adaptive": {"threshold": 0.01, "every": 2})"),
             {"adaptive", "every"});
  // And a good one renders.
  test::write_text(
      dir / "scene.json",
      with_key(scene_json(), R"("sampler": "independent", "adaptive": {"threshold": 0.05})"));
  const RunResult r =
      run_crease({"render", (dir / "scene.json").string(), "-o", (dir / "out.exr").string()});
  EXPECT_EQ(r.code, 0) << r;
}

TEST_F(CliRender, MeanFreePathIsOneLengthOrOnePerChannel) {
  for (const auto& [text, expected] :
       {std::pair{"0.5", renderer::Rgb(0.5f, 0.5f, 0.5f)}, {"[1, 0.35, 0.2]", {1, 0.35f, 0.2f}}}) {
    test::write_text(
        dir / "scene.json",
        scene_json("cube.obj", fmt::format(R"({{"type": "skin", "mean_free_path": {}}})", text)));
    EXPECT_TRUE((renderer::read_scene_file(dir / "scene.json").scene.materials[0].mean_free_path ==
                 expected)
                    .all())
        << text;
  }
  expect_bad(scene_json("cube.obj", R"({"type": "skin", "mean_free_path": [1, 0, 0.2]})"),
             {"materials.m.mean_free_path", "positive in every channel"});
}

TEST_F(CliRender, MeshWithOutOfRangeIndexIsBadInput) {
  test::write_text(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  expect_bad(scene_json("bad.obj"), {"meshes[0].obj", "bad.obj"});
}

TEST_F(CliRender, MeshWithNanVertexIsBadInput) {
  test::write_text(dir / "nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
  expect_bad(scene_json("nan.obj"), {"meshes[0].obj", "nan.obj"});
}

TEST_F(CliRender, MapWithoutUvsIsBadInput) {
  Mesh no_uvs = test::cube_mesh(1);
  no_uvs.uvs.clear();
  no_uvs.uv_indices.clear();
  write_mesh(dir / "plain.obj", no_uvs);
  test::write_rgba_exr(dir / "albedo.exr", Image(Rect::from_size(4, 4), 4, 0.5f));
  expect_bad(scene_json("plain.obj", R"({"type": "lambert", "maps": {"albedo": "albedo.exr"}})"),
             {"meshes[0].obj", "no texture coordinates"});
}

TEST_F(CliRender, MissingTextureIsBadInput) {
  expect_bad(
      scene_json("cube.obj", R"({"type": "skin", "maps": {"detail": {"file": "gone.exr"}}})"),
      {"materials.m.maps.detail.file", "gone.exr"});
}

TEST_F(CliRender, EnvironmentThatIsNotTwoToOneIsBadInput) {
  test::write_rgba_exr(dir / "sky.exr", Image(Rect::from_size(8, 8), 4, 1.0f));
  expect_bad(scene_json("cube.obj", R"({"type": "lambert"})",
                        R"([{"type": "environment", "map": "sky.exr"}])"),
             {"lights[0].map", "8x8"});
}

// An environment map bomb: a 16 × 50000 file whose header claims 100000 × 50000 (2:1, as an
// environment must be; 40 GB of half pixels) is refused from its header, before any pixel is
// allocated, naming the map and the scene's key.
TEST_F(CliRender, EnvironmentMapHeaderBombIsBadInput) {
  const fs::path sky = dir / "sky.exr";
  ImageHeader header;
  header.display_window = Rect::from_size(16, 50000);
  header.channel_names = {"R", "G", "B", "A"};
  WriteOptions options;
  options.type = PixelType::Half;
  {
    AtomicOutput out(sky, {});
    write_image(out, Image(header.display_window, 4, 0.5f), header, options);
  }
  test::claim_exr_width(sky, 100000);
  expect_bad(scene_json("cube.obj", R"({"type": "lambert"})",
                        R"([{"type": "environment", "map": "sky.exr"}])"),
             {"lights[0].map", "sky.exr", "100000×50000", "cannot hold"});
}

TEST_F(CliRender, EnvironmentWithAnInfinitePixelIsBadInput) {
  // One infinity in the sky would spread NaNs over the render (measured before the check:
  // 20,054 NaN pixels from four inf texels of a 64 × 32 map).
  Image sky(Rect::from_size(16, 8), 4, 0.5f);
  sky.at(5, 3, 1) = std::numeric_limits<float>::infinity();
  test::write_rgba_exr(dir / "sky.exr", sky);
  expect_bad(scene_json("cube.obj", R"({"type": "lambert"})",
                        R"([{"type": "environment", "map": "sky.exr"}])"),
             {"lights[0].map", "sky.exr", "pixel (5, 3)", "inf", "channel G"});
}

TEST_F(CliRender, UnknownTypesAreBadInput) {
  expect_bad(scene_json("cube.obj", R"({"type": "velvet"})"), {"materials.m.type", "velvet"});
  expect_bad(scene_json("cube.obj", R"({"type": "lambert"})", R"([{"type": "laser"}])"),
             {"lights[0].type", "laser"});
}

TEST_F(CliRender, SceneJsonErrorsAreBadInput) {
  expect_bad("{\"camera\": ", {"scene.json:1"});
  expect_bad(scene_json("cube.obj", R"({"type": "lambert", "albedo": [1, -1, 0]})"),
             {"materials.m.albedo", "negative"});
  expect_bad(scene_json("cube.obj", R"({"type": "lambert", "albedo": [1, 1.5, 0]})"),
             {"materials.m.albedo", "[0, 1]"});
  expect_bad(scene_json("cube.obj", R"({"type": "lambert"})",
                        R"([{"type": "environment", "color": [1e39, 0, 0]}])"),
             {"lights[0].color", "1e+39", "float"});
  expect_bad(scene_json("cube.obj", R"({"type": "lambert", "shine": 1})"), {"shine"});
  expect_bad(scene_json("missing.obj"), {"meshes[0].obj", "missing.obj"});
}

TEST_F(CliRender, BadAovListsNameTheOption) {
  test::write_text(dir / "scene.json", scene_json());
  for (const auto& [list, problem] : std::vector<std::pair<std::string, std::string>>{
           {"N,Z,N", "--aov: AOV \"N\" is asked for twice"},
           {"albedo,normal", "--aov: unknown AOV \"normal\""}}) {
    const RunResult r = run_crease(
        {"render", (dir / "scene.json").string(), "-o", (dir / "out.exr").string(), "--aov", list});
    EXPECT_EQ(r.code, 2) << r;
    EXPECT_NE(r.err.find(problem), std::string::npos) << r;
    EXPECT_FALSE(fs::exists(dir / "out.exr"));
  }
}

TEST_F(CliRender, AnOutputThatIsNotExrIsBadInputSayingWhatIsWritten) {
  test::write_text(dir / "scene.json", scene_json());
  const RunResult r =
      run_crease({"render", (dir / "scene.json").string(), "-o", (dir / "out.png").string()});
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_NE(r.err.find("out.png: renders (beauty and AOVs) are written as float EXR"),
            std::string::npos)
      << r;
  EXPECT_FALSE(fs::exists(dir / "out.png"));
}

TEST(SceneFile, CaptureCameraAndTransformAreRead) {
  TempDir dir;
  write_mesh(dir / "cube.obj", test::cube_mesh(1));
  test::write_text(dir / "cam.json",
                   R"({"width": 8, "height": 6, "K": [[10, 0, 4], [0, 10, 3], [0, 0, 1]],
                                   "R": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "t": [0, 0, 5]})");
  test::write_text(dir / "scene.json", R"({"camera": {"capture": "cam.json"},
      "meshes": [{"obj": "cube.obj", "material": "m",
                  "transform": [[2, 0, 0, 1], [0, 2, 0, 0], [0, 0, 2, 0], [0, 0, 0, 1]]}],
      "materials": {"m": {"type": "lambert"}},
      "lights": [{"type": "rect", "center": [0, 0, 3], "edge_u": [1, 0, 0], "edge_v": [0, 1, 0],
                  "radiance": [1, 1, 1]}]})");
  const renderer::SceneFile file = renderer::read_scene_file(dir / "scene.json");
  EXPECT_EQ(file.scene.camera.width, 8);
  EXPECT_EQ(file.scene.camera.t.z(), 5);
  EXPECT_EQ(file.scene.meshes[0].mesh.positions[7], Eigen::Vector3d(3, 2, 2));
  EXPECT_EQ(file.inputs.size(), 3u);  // scene, camera, mesh
}

}  // namespace
}  // namespace crease
