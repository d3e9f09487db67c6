// SPDX-License-Identifier: Apache-2.0
// The detail-map nodes (NormalDifference, ApplyDetail) rendered through the test host in every
// mode equal `crease diff` and `crease apply` on the same inputs: bit for bit in float, within
// half's rounding when the host works in half.
#include <string>

#include <gtest/gtest.h>

#include "nodes/apply_detail.h"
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

}  // namespace
}  // namespace crease
