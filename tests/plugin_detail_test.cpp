// SPDX-License-Identifier: Apache-2.0
// The detail-map nodes (NormalDifference, ApplyDetail, DetailBlend) rendered through the test host
// in every mode equal `crease diff`, `crease apply` and `crease blend` on the same inputs: bit for
// bit in float, within half's rounding when the host works in half.
#include <algorithm>
#include <array>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/atomic_output.h"
#include "io/image_file.h"
#include "nodes/detail/apply_detail.h"
#include "nodes/detail/normal_difference.h"
#include "tests/cli_run.h"
#include "tests/plugin_test_support.h"
#include "tests/synthetic_normals.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;
using namespace test::ofx_host;
using test::TempDir;

constexpr Rect kData{-6, 4, 58, 44};  // rows (y down); even, so half resolution is exact
constexpr int kTop = 50;              // OpenFX pixel row y is row kTop - 1 - y

bool has_message(const RunResult& r, const std::string& needle) {
  return std::any_of(r.messages.begin(), r.messages.end(),
                     [&](const std::string& m) { return m.find(needle) != std::string::npos; });
}

fs::path run_cli(const std::vector<std::string>& args, const fs::path& output) {
  const test::RunResult r = test::run_crease(args);
  EXPECT_EQ(r.code, 0) << r;
  return r.code == 0 ? output : fs::path();
}

// A soft mask (one channel) over the data.
Image soft_mask(const Rect& window) {
  Image m(window, 1);
  for (int y = window.y0; y < window.y1; ++y)
    for (int x = window.x0; x < window.x1; ++x)
      m.at(x, y, 0) = float(x - window.x0) / float(window.width());
  return m;
}

TEST(PluginNormalDifference, EqualsCreaseDiffInEveryMode) {
  TempDir dir;
  const Image e = test::wavy_normals(0.4, kData), n = test::wavy_normals(2.1, kData);
  const Image mask = soft_mask(kData);
  ImageLayout alpha;
  alpha.components = "OfxImageComponentAlpha";
  const auto worst = test::expect_matches_cli(
      [&](const RenderMode& mode) {
        NodeRun run;
        run.plugin = "org.crease.NormalDifference";
        run.inputs["Expression"] = test::at_scale(e, kTop, mode);
        run.inputs["Neutral"] = test::at_scale(n, kTop, mode);
        run.inputs["Mask"] = test::at_scale(mask, kTop, mode, alpha);
        run.values["highpass"] = {4};
        run.output_top = test::top_at_scale(kTop, mode);
        return run;
      },
      [&](const RenderMode& mode, const NodeRun& run) {
        const std::string p = (dir / mode.name).string();
        test::write_exr(p + "_e.exr", run.inputs.at("Expression").pixels);
        test::write_exr(p + "_n.exr", run.inputs.at("Neutral").pixels);
        test::write_exr(p + "_m.exr", run.inputs.at("Mask").pixels, {"Y"});
        return run_cli({"diff", p + "_e.exr", p + "_n.exr", "-o", p + "_d.exr", "--mask",
                        p + "_m.exr", "--highpass", mode.scale < 1 ? "2" : "4"},
                       p + "_d.exr");
      },
      0, 4);
  ASSERT_EQ(worst.size(), 4u);
  EXPECT_EQ(worst[0], 0);  // float modes: the same bits
  EXPECT_GT(worst[2], 0);  // half mode: the host's rounding shows, within its tolerance
}

TEST(PluginApplyDetail, EqualsCreaseApplyInEveryModeForBothModes) {
  TempDir dir;
  const Image base = test::wavy_normals(0.3, kData), expression = test::wavy_normals(1.7, kData);
  Image detail(kData, 4);
  for (int y = kData.y0; y < kData.y1; ++y)
    for (int x = kData.x0; x < kData.x1; ++x)
      for (int c = 0; c < 4; ++c)
        detail.at(x, y, c) =
            c < 3 ? 0.5f * (expression.at(x, y, c) - base.at(x, y, c)) : expression.at(x, y, 3);
  for (const char* mode_name : {"add", "rnm"}) {
    SCOPED_TRACE(mode_name);
    test::expect_matches_cli(
        [&](const RenderMode& mode) {
          NodeRun run;
          run.plugin = "org.crease.ApplyDetail";
          run.inputs["Base"] = test::at_scale(base, kTop, mode);
          run.inputs["Detail"] = test::at_scale(detail, kTop, mode);
          run.values["strength"] = {1.6};
          run.values["mode"] = {std::string(mode_name) == "rnm" ? 1.0 : 0.0};
          run.output_top = test::top_at_scale(kTop, mode);
          return run;
        },
        [&](const RenderMode& mode, const NodeRun& run) {
          const std::string p = (dir / (mode.name + mode_name)).string();
          test::write_exr(p + "_b.exr", run.inputs.at("Base").pixels);
          test::write_exr(p + "_d.exr", run.inputs.at("Detail").pixels);
          return run_cli({"apply", p + "_b.exr", p + "_d.exr", "-o", p + "_o.exr", "--strength",
                          "1.6", "--mode", mode_name},
                         p + "_o.exr");
        },
        0, 2);
  }
}

TEST(PluginApplyDetail, NonSquarePixelsAreFetchedWhereTheyAre) {
  // Pixels twice as wide as tall: canonical x is twice the pixel x, so a plug-in that forgot
  // the ratio would ask a strict host for the wrong pixels of each tile.
  TempDir dir;
  const Image base = test::wavy_normals(0.3, kData), detail = test::wavy_normals(-0.8, kData);
  const RenderMode mode = standard_modes()[0];
  NodeRun run;
  run.plugin = "org.crease.ApplyDetail";
  run.inputs["Base"] = {base, kTop, {}, 2.0};
  run.inputs["Detail"] = {detail, kTop, {}, 2.0};
  run.output_top = kTop;
  const RunResult r = run_node(run, mode);
  ASSERT_EQ(r.status, 0) << describe(r);
  Image expected(kData, 4);
  apply_detail(expected, base, detail, {}, kData);
  ASSERT_EQ(r.output.bounds(), kData);
  EXPECT_EQ(test::compare(r.output, expected, kData).max, 0);
}

TEST(PluginApplyDetail, MaskAndMixScaleTheDetailsWeight) {
  // Mask × mix m multiplies the weight: the node's output equals apply_detail with the
  // detail's validity multiplied by m, which at m = 0 is the base and at m = 1 the full detail.
  const RenderMode mode = standard_modes()[0];
  const Image base = test::wavy_normals(0.3, kData), detail = test::wavy_normals(-0.8, kData);
  const Image mask = soft_mask(kData);
  ImageLayout alpha;
  alpha.components = "OfxImageComponentAlpha";
  NodeRun run;
  run.plugin = "org.crease.ApplyDetail";
  run.inputs["Base"] = {base, kTop, {}, 1};
  run.inputs["Detail"] = {detail, kTop, {}, 1};
  run.inputs["Mask"] = {mask, kTop, alpha, 1};
  run.values["mix"] = {0.5};
  run.output_top = kTop;
  const RunResult r = run_node(run, mode);
  ASSERT_EQ(r.status, 0) << describe(r);
  Image weighted = detail;
  for (int y = kData.y0; y < kData.y1; ++y)
    for (int x = kData.x0; x < kData.x1; ++x) weighted.at(x, y, 3) *= 0.5f * mask.at(x, y, 0);
  Image expected(kData, 4);
  apply_detail(expected, base, weighted, {}, kData);
  EXPECT_EQ(test::compare(r.output, expected, kData).max, 0);
}

TEST(PluginApplyDetail, StrengthZeroIsAnIdentityOfTheBase) {
  const Image base = test::wavy_normals(0.3, kData), detail = test::wavy_normals(-0.8, kData);
  for (const RenderMode& mode : standard_modes()) {
    SCOPED_TRACE(mode.name);
    NodeRun run;
    run.plugin = "org.crease.ApplyDetail";
    run.inputs["Base"] = test::at_scale(base, kTop, mode);
    run.inputs["Detail"] = test::at_scale(detail, kTop, mode);
    run.values["strength"] = {0};
    run.output_top = test::top_at_scale(kTop, mode);
    const RunResult r = run_node(run, mode);
    ASSERT_EQ(r.status, 0) << describe(r);
    // A strict host takes the short-cut and passes the base through; a sloppy one renders,
    // which gives the base normalised (and RGBA = 0 where it is invalid).
    EXPECT_EQ(r.identity, !mode.sloppy);
    const Image& b = run.inputs.at("Base").pixels;
    Image expected(b.bounds(), 4);
    if (mode.sloppy)
      apply_detail(expected, b, run.inputs.at("Detail").pixels, {}, b.bounds(), {0.0f});
    else
      expected = b;
    EXPECT_LE(test::compare(r.output, expected, b.bounds()).max, test::mode_tolerance(mode, 0, 1));
  }
}

// An expression space of three examples over 2D markers (pixels), its difference maps written
// beside EXAMPLES.json with the data window kData in a display window of height kTop (so the
// maps' rows are OpenFX rows flipped about it, as the node reads them).
struct ExpressionSpace {
  fs::path examples, frame;
  std::vector<Image> maps;
  const std::vector<std::string> names{"brow", "mouth", "chin", "nose"};
  std::string csv(const std::vector<std::array<double, 2>>& p) const {
    std::string text = "name,x,y\n";
    for (std::size_t i = 0; i < names.size(); ++i)
      text += fmt::format("{},{},{}\n", names[i], p[i][0], p[i][1]);
    return text;
  }
  explicit ExpressionSpace(const fs::path& root) {
    const std::vector<std::array<double, 2>> neutral{{20, 10}, {26, 30}, {26, 38}, {27, 20}};
    auto moved = [&](int marker, double dx, double dy) {
      auto p = neutral;
      p[std::size_t(marker)][0] += dx;
      p[std::size_t(marker)][1] += dy;
      return p;
    };
    test::write_text(root / "neutral.csv", csv(neutral));
    test::write_text(root / "a.csv", csv(moved(0, 0, -4)));
    test::write_text(root / "b.csv", csv(moved(1, 5, 0)));
    test::write_text(root / "c.csv", csv(moved(2, 0, 4)));
    const Image base = test::wavy_normals(0.2, kData);
    for (int i = 0; i < 3; ++i) {
      Image d = test::wavy_normals(1.1 + i, kData);
      for (int y = kData.y0; y < kData.y1; ++y)
        for (int x = kData.x0; x < kData.x1; ++x)
          for (int c = 0; c < 3; ++c) d.at(x, y, c) -= base.at(x, y, c);
      ImageHeader header;
      header.format = "openexr";
      header.display_window = Rect{0, 0, 64, kTop};
      header.channel_names = {"R", "G", "B", "A"};
      AtomicOutput out(root / fmt::format("{}_diff.exr", char('a' + i)), {});
      write_image(out, d, header, {});
      maps.push_back(std::move(d));
    }
    examples = test::write_text(root / "EXAMPLES.json", R"({
  "neutral": {"markers": "neutral.csv"},
  "examples": [
    {"name": "a", "markers": "a.csv", "detail": "a_diff.exr"},
    {"name": "b", "markers": "b.csv", "detail": "b_diff.exr"},
    {"name": "c", "markers": "c.csv", "detail": "c_diff.exr"}
  ]
})");
    // Half of a, a third of c, a little noise.
    frame = test::write_text(root / "frame.csv",
                             csv({{20.1, 8.0}, {26.2, 29.9}, {25.9, 39.3}, {27.0, 20.1}}));
  }
};

TEST(PluginDetailBlend, ExampleInputsWithWeightsEqualCreaseBlendWeights) {
  TempDir dir;
  const ExpressionSpace space(dir.path());
  const fs::path weights = test::write_text(
      dir / "w.json", R"({"weights": {"neutral": 0.2, "a": 0.5, "b": 0.0, "c": 0.3}})");
  const test::RunResult cli =
      test::run_crease({"blend", space.examples.string(), "--weights", weights.string(), "-o",
                        (dir / "full.exr").string()});
  ASSERT_EQ(cli.code, 0) << cli;
  test::expect_matches_cli(
      [&](const RenderMode& mode) {
        NodeRun run;
        run.plugin = "org.crease.DetailBlend";
        for (int i = 0; i < 3; ++i)
          run.inputs["Example" + std::to_string(i + 1)] =
              test::at_scale(space.maps[std::size_t(i)], kTop, mode);
        run.values["weight1"] = {0.5};
        run.values["weight2"] = {0.0};
        run.values["weight3"] = {0.3};
        run.output_top = test::top_at_scale(kTop, mode);
        return run;
      },
      [&](const RenderMode& mode, const NodeRun& run) {
        // The program blends the files; at half scale and in half the node blends the host's
        // proxies, so the program blends those too.
        if (mode.scale == 1 && !mode.sloppy) return dir / "full.exr";
        const std::string p = (dir / mode.name).string();
        std::string json = R"({"neutral": {"markers": "neutral.csv"}, "examples": [)";
        for (int i = 0; i < 3; ++i) {
          const std::string map = fmt::format("{}_{}.exr", p, i);
          test::write_exr(map, run.inputs.at("Example" + std::to_string(i + 1)).pixels);
          json += fmt::format(R"({}{{"name": "{}", "markers": "{}.csv", "detail": "{}"}})",
                              i ? ", " : "", char('a' + i), char('a' + i), map);
        }
        const fs::path set = test::write_text(dir / (mode.name + "_EXAMPLES.json"), json + "]}");
        return run_cli({"blend", set.string(), "--weights", weights.string(), "-o", p + "_o.exr"},
                       p + "_o.exr");
      },
      0, 2);
}

// The node in markers mode with "mouth" moved by (1.5, 2) canonical (x right, y up) against
// `crease blend --markers` on the frame with the marker moved by hand: at `par` a pixel is `par`
// canonical units wide, so 1.5 canonical is 1.5 / par px right, and 2 px up, which in the file's
// rows (y down) is y − 2. The mouth is at x = 26.2 in the frame.
void expect_markers_mode_matches_the_cli(double par) {
  TempDir dir;
  const ExpressionSpace space(dir.path());
  const fs::path offset_frame = test::write_text(
      dir / "moved.csv",
      space.csv({{20.1, 8.0}, {26.2 + 1.5 / par, 27.9}, {25.9, 39.3}, {27.0, 20.1}}));
  const fs::path full = dir / "full.exr";
  const test::RunResult cli = test::run_crease(
      {"blend", space.examples.string(), "--markers", offset_frame.string(), "-o", full.string()});
  ASSERT_EQ(cli.code, 0) << cli;
  const auto worst = test::expect_matches_cli(
      [&](const RenderMode& mode) {
        NodeRun run;
        run.plugin = "org.crease.DetailBlend";
        run.values["source"] = {1};
        run.strings["examples_file"] = space.examples.string();
        run.strings["markers_file"] = space.frame.string();
        run.strings["marker1_name"] = "mouth";
        run.values["marker1_offset"] = {1.5, 2.0};
        run.output_top = test::top_at_scale(kTop, mode);
        run.project = {0, 0, 64 * par, kTop};
        run.project_par = par;
        return run;
      },
      [&](const RenderMode& mode, const NodeRun&) {
        if (mode.scale == 1) return full;
        // The node blends at full resolution and reduces by 2, as the host's proxy would.
        const fs::path half = dir / (mode.name + "_half.exr");
        test::write_exr(half, test::half_resolution(test::read_rgba(full)));
        return half;
      },
      0, 2);
  ASSERT_EQ(worst.size(), 4u);
  EXPECT_EQ(worst[0], 0);
}

TEST(PluginDetailBlend, MarkersModeEqualsCreaseBlendMarkersWithOffsets) {
  expect_markers_mode_matches_the_cli(1.0);
}

// At a pixel aspect ratio of 2 the offset's x is divided by 2, and the frame is the maps' pixels.
TEST(PluginDetailBlend, MarkerOffsetsAreCanonicalAtNonSquarePixels) {
  expect_markers_mode_matches_the_cli(2.0);
}

TEST(PluginDetailBlend, BadFilesAndMarkersAreErrorsWithMessages) {
  TempDir dir;
  const ExpressionSpace space(dir.path());
  for (const RenderMode& mode : standard_modes()) {
    SCOPED_TRACE(mode.name);
    NodeRun run;
    run.plugin = "org.crease.DetailBlend";
    run.values["source"] = {1};
    run.strings["examples_file"] = (dir / "missing.json").string();
    run.strings["markers_file"] = space.frame.string();
    run.project = {0, 0, 64, kTop};
    RunResult r = run_node(run, mode);
    EXPECT_EQ(r.status, 1) << describe(r);
    EXPECT_TRUE(has_message(r, "missing.json")) << describe(r);

    run.strings["examples_file"] = space.examples.string();
    run.strings["marker2_name"] = "ear";
    run.values["marker2_offset"] = {1, 0};
    r = run_node(run, mode);
    EXPECT_EQ(r.status, 1) << describe(r);
    EXPECT_TRUE(has_message(r, "no marker named 'ear'")) << describe(r);
  }
}

// A DirectX-style packed map, written here independently of the plug-in: R = -y, G = x, B = z,
// each as v * 0.5 + 0.5; A as it is.
Image packed_swizzled(const ConstImageView& normals) {
  Image out(normals.bounds(), 4);
  for (int y = normals.bounds().y0; y < normals.bounds().y1; ++y)
    for (int x = normals.bounds().x0; x < normals.bounds().x1; ++x) {
      const float* n = normals.pixel(x, y);
      float* p = out.pixel(x, y);
      p[0] = -n[1] * 0.5f + 0.5f;
      p[1] = n[0] * 0.5f + 0.5f;
      p[2] = n[2] * 0.5f + 0.5f;
      p[3] = n[3];
    }
  return out;
}

void set_packed_swizzled(NodeRun& run) {
  run.values["normal_x"] = {1};  // G
  run.values["normal_y"] = {3};  // -R
  run.values["normal_z"] = {2};  // B
  run.values["normal_packed"] = {1};
}

// Normal maps in another channel order, sign and packing give the native results: ApplyDetail
// reads its base and writes its output in that convention, NormalDifference reads both inputs in
// it (its difference map stays native). Packing rounds, so within 1e-5.
TEST(PluginNormalChannels, OtherConventionsGiveTheNativeResults) {
  const Image base = test::wavy_normals(0.3, kData), detail = test::wavy_normals(-0.8, kData);
  const Image expression = test::wavy_normals(1.7, kData);
  const RenderMode mode = standard_modes()[0];

  NodeRun apply;
  apply.plugin = "org.crease.ApplyDetail";
  apply.inputs["Base"] = {packed_swizzled(base), kTop, {}, 1};
  apply.inputs["Detail"] = {detail, kTop, {}, 1};
  apply.output_top = kTop;
  set_packed_swizzled(apply);
  RunResult r = run_node(apply, mode);
  ASSERT_EQ(r.status, 0) << describe(r);
  Image native(kData, 4);
  apply_detail(native, base, detail, {}, kData);
  ASSERT_EQ(r.output.bounds(), kData);
  EXPECT_LT(test::compare(r.output, packed_swizzled(native), kData).max, 1e-5);

  NodeRun diff;
  diff.plugin = "org.crease.NormalDifference";
  diff.inputs["Expression"] = {packed_swizzled(expression), kTop, {}, 1};
  diff.inputs["Neutral"] = {packed_swizzled(base), kTop, {}, 1};
  diff.output_top = kTop;
  set_packed_swizzled(diff);
  r = run_node(diff, mode);
  ASSERT_EQ(r.status, 0) << describe(r);
  Image difference(kData, 4);
  normal_difference(difference, expression, base, {}, kData);
  ASSERT_EQ(r.output.bounds(), kData);
  EXPECT_LT(test::compare(r.output, difference, kData).max, 1e-5);
}

TEST(PluginNormalChannels, AnAxisTwiceIsAnError) {
  NodeRun run;
  run.plugin = "org.crease.ApplyDetail";
  run.inputs["Base"] = {test::wavy_normals(0.3, kData), kTop, {}, 1};
  run.inputs["Detail"] = {test::wavy_normals(-0.8, kData), kTop, {}, 1};
  run.output_top = kTop;
  run.values["normal_y"] = {0};  // R, as x
  const RunResult r = run_node(run, standard_modes()[0]);
  EXPECT_EQ(r.status, 1) << describe(r);
  EXPECT_TRUE(std::any_of(r.messages.begin(), r.messages.end(), [](const std::string& m) {
    return m.find("different channel") != std::string::npos;
  })) << describe(r);
}

}  // namespace
}  // namespace crease
