// SPDX-License-Identifier: Apache-2.0
// The bundle as hosts see it: what it exports and declares, the action sequence, and failures
// (a host lacking a suite, unsupported components or depths, a missing input) that must come
// back as an error status and a message, never a crash.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli_run.h"
#include "tests/plugin_test_support.h"
#include "tests/test_support.h"

namespace crease {
namespace {
using namespace test::ofx_host;
using test::TempDir;

constexpr Rect kData{-6, 4, 58, 44};  // rows (y down); even, so half resolution is exact
constexpr int kTop = 50;              // OpenFX pixel row y is row kTop - 1 - y

Image normals(double seed, const Rect& window) {
  Image n(window, 4);
  for (int y = window.y0; y < window.y1; ++y)
    for (int x = window.x0; x < window.x1; ++x) {
      const double a = 0.9 * std::sin(0.13 * x + seed) * std::cos(0.07 * y - seed);
      const double b = 3 * std::sin(0.05 * (x - y) + seed);
      float* p = n.pixel(x, y);
      p[0] = float(std::sin(a) * std::cos(b));
      p[1] = float(std::sin(a) * std::sin(b));
      p[2] = float(std::cos(a));
      p[3] = (x * 7 + y * 3) % 29 == 0 ? 0.0f : 1.0f;
    }
  return n;
}

NodeRun difference_run(const RenderMode& mode) {
  NodeRun run;
  run.plugin = "org.crease.NormalDifference";
  Image e = normals(0.4, kData), n = normals(2.1, kData);
  const bool half = mode.scale < 1;
  run.inputs["Expression"] = {half ? test::half_resolution(e) : e, half ? kTop / 2 : kTop, {}, 1};
  run.inputs["Neutral"] = {half ? test::half_resolution(n) : n, half ? kTop / 2 : kTop, {}, 1};
  run.output_top = half ? kTop / 2 : kTop;
  return run;
}

TEST(PluginBundle, ExportsEveryNodeUnderOrgCrease) {
  const std::vector<std::string> ids = bundle_plugins();
  for (const char* id : {"org.crease.NormalDifference"})
    EXPECT_NE(std::find(ids.begin(), ids.end(), id), ids.end()) << id;
}

TEST(PluginBundle, SendsTheActionsInTheSpecificationsOrder) {
  const RenderMode mode = standard_modes()[0];
  const RunResult r = run_node(difference_run(mode), mode);
  ASSERT_EQ(r.status, 0) << describe(r);
  std::vector<std::string> names;
  for (const std::string& a : r.actions) names.push_back(a.substr(0, a.find('=')));
  ASSERT_GE(names.size(), 8u);
  EXPECT_EQ(names[0], "OfxActionLoad");
  EXPECT_EQ(names[1], "OfxActionDescribe");
  EXPECT_EQ(names[2], "OfxImageEffectActionDescribeInContext");
  EXPECT_EQ(names[3], "OfxActionCreateInstance");
  EXPECT_EQ(names[4], "OfxImageEffectActionGetClipPreferences");
  EXPECT_EQ(names[5], "OfxImageEffectActionGetRegionOfDefinition");
  EXPECT_EQ(names[names.size() - 2], "OfxActionDestroyInstance");
  EXPECT_EQ(names.back(), "OfxActionUnload");
  EXPECT_EQ(std::count(names.begin(), names.end(), "OfxImageEffectActionRender"), 6);
  EXPECT_EQ(r.unreleased_images, 0u);
  EXPECT_EQ(r.thread_safety, "OfxImageEffectRenderFullySafe");
}

TEST(PluginNormalDifference, EqualsTheCliInEveryMode) {
  TempDir dir;
  for (const RenderMode& mode : standard_modes()) {
    SCOPED_TRACE(mode.name);
    NodeRun run = difference_run(mode);
    const int radius = mode.scale < 1 ? 2 : 4;
    run.values["highpass"] = {4};
    const auto e = test::write_exr(dir / (mode.name + "_e.exr"), run.inputs["Expression"].pixels);
    const auto n = test::write_exr(dir / (mode.name + "_n.exr"), run.inputs["Neutral"].pixels);
    const auto out = dir / (mode.name + "_d.exr");
    const test::RunResult cli = test::run_crease(
        {"diff", e.string(), n.string(), "-o", out.string(), "--highpass", std::to_string(radius)});
    ASSERT_EQ(cli.code, 0) << cli;
    const RunResult r = run_node(run, mode);
    ASSERT_EQ(r.status, 0) << describe(r);
    const Image expected = test::read_rgba(out);
    ASSERT_EQ(r.output.bounds(), expected.bounds());
    const test::Difference d = test::compare(r.output, expected, expected.bounds());
    EXPECT_LE(d.max, test::mode_tolerance(mode, 0, 4)) << d.differing << " samples differ";
    EXPECT_EQ(r.unreleased_images, 0u);
  }
}

}  // namespace
}  // namespace crease
