// SPDX-License-Identifier: Apache-2.0
// The bundle as hosts see it: what it exports and declares, the action sequence, and failures
// (a host lacking a suite, unsupported components or depths, a missing input) that must come
// back as an error status and a message, never a crash.
#include <algorithm>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "tests/plugin_test_support.h"
#include "tests/synthetic_normals.h"

namespace crease {
namespace {
using namespace test::ofx_host;

constexpr Rect kData{-6, 4, 58, 44};
constexpr int kTop = 50;

NodeRun difference_run(const RenderMode& mode, ImageLayout layout = {}) {
  NodeRun run;
  run.plugin = "org.crease.NormalDifference";
  run.inputs["Expression"] = test::at_scale(test::wavy_normals(0.4, kData), kTop, mode, layout);
  run.inputs["Neutral"] = test::at_scale(test::wavy_normals(2.1, kData), kTop, mode, layout);
  run.output_top = test::top_at_scale(kTop, mode);
  return run;
}

bool has_message(const RunResult& r, const std::string& needle) {
  return std::any_of(r.messages.begin(), r.messages.end(),
                     [&](const std::string& m) { return m.find(needle) != std::string::npos; });
}

TEST(PluginBundle, ExportsEveryNodeUnderOrgCrease) {
  const std::vector<std::string> ids = bundle_plugins();
  for (const char* id :
       {"org.crease.NormalDifference", "org.crease.ApplyDetail", "org.crease.ShapeFromShading",
        "org.crease.PhotometricStereo", "org.crease.DetailBlend"})
    EXPECT_NE(std::find(ids.begin(), ids.end(), id), ids.end()) << id;
  for (const std::string& id : ids) EXPECT_EQ(id.rfind("org.crease.", 0), 0u) << id;
}

TEST(PluginBundle, IsFoundOnOfxPluginPathLikeAHostFindsIt) {
  const char* path = std::getenv("OFX_PLUGIN_PATH");
  if (!path || !*path) GTEST_SKIP() << "OFX_PLUGIN_PATH is not set: the build's bundle is used";
  // tests/install_bundle_test.cmake installs the bundle and runs these tests from there.
  // (the first folder there does not exist, as a host's search path may hold such)
  EXPECT_NE(bundle_binary().find("/OFX/Plugins/Crease.ofx.bundle/Contents/Linux-x86-64/Crease.ofx"),
            std::string::npos)
      << bundle_binary();
  EXPECT_EQ(bundle_plugins().size(), 6u);
}

TEST(PluginBundle, SendsTheActionsInTheSpecificationsOrder) {
  const RenderMode mode = standard_modes()[0];
  const RunResult r = run_node(difference_run(mode), mode);
  ASSERT_EQ(r.status, 0) << describe(r);
  std::vector<std::string> names;
  for (const std::string& a : r.actions) names.push_back(a.substr(0, a.find('=')));
  const std::vector<std::string> start{"OfxActionLoad",
                                       "OfxActionDescribe",
                                       "OfxImageEffectActionDescribeInContext",
                                       "OfxActionCreateInstance",
                                       "OfxImageEffectActionGetClipPreferences",
                                       "OfxImageEffectActionGetRegionOfDefinition",
                                       "OfxImageEffectActionGetRegionsOfInterest",
                                       "OfxImageEffectActionIsIdentity"};
  ASSERT_GE(names.size(), start.size() + 4);
  EXPECT_TRUE(std::equal(start.begin(), start.end(), names.begin())) << describe(r);
  const std::vector<std::string> end{"OfxImageEffectActionEndSequenceRender",
                                     "OfxActionDestroyInstance", "OfxActionUnload"};
  EXPECT_TRUE(std::equal(end.begin(), end.end(), names.end() - 3)) << describe(r);
  EXPECT_EQ(std::count(names.begin(), names.end(), "OfxImageEffectActionRender"), 6);
  EXPECT_EQ(r.unreleased_images, 0u);
  EXPECT_EQ(r.thread_safety, "OfxImageEffectRenderFullySafe");
}

TEST(PluginBundle, AHostWithoutARequiredSuiteGetsAnErrorAndAMessage) {
  const RenderMode mode = standard_modes()[0];
  for (const char* suite : {"OfxParameterSuite", "OfxImageEffectSuite"}) {
    NodeRun run = difference_run(mode);
    run.missing_suites = {suite};
    const RunResult r = run_node(run, mode);
    EXPECT_EQ(r.status, 4) << describe(r);  // kOfxStatErrMissingHostFeature
    EXPECT_EQ(r.failed_action, "OfxActionLoad");
    EXPECT_TRUE(has_message(r, suite)) << describe(r);
  }
  // Without a message suite the error still comes back as a status (the text goes to stderr).
  NodeRun run = difference_run(mode);
  run.missing_suites = {"OfxPropertySuite", "OfxMessageSuite"};
  EXPECT_EQ(run_node(run, mode).status, 4);
}

TEST(PluginBundle, OptionalSuitesMayBeMissing) {
  // No multithread suite: the nodes thread themselves; no message suite: nothing to say.
  const RenderMode mode = standard_modes()[0];
  NodeRun run = difference_run(mode);
  run.missing_suites = {"OfxMultiThreadSuite", "OfxMessageSuite", "OfxMemorySuite"};
  const RunResult r = run_node(run, mode);
  EXPECT_EQ(r.status, 0) << describe(r);
}

TEST(PluginBundle, UnsupportedComponentsAreAnErrorWithAMessage) {
  for (const RenderMode& mode : standard_modes()) {
    SCOPED_TRACE(mode.name);
    ImageLayout alpha;
    alpha.components = "OfxImageComponentAlpha";
    NodeRun run = difference_run(mode, alpha);
    const RunResult r = run_node(run, mode);
    EXPECT_EQ(r.status, 1) << describe(r);  // kOfxStatFailed
    EXPECT_EQ(r.failed_action, "OfxImageEffectActionRender");
    EXPECT_TRUE(has_message(r, "Expression input holds one channel")) << describe(r);
    EXPECT_EQ(r.unreleased_images, 0u);
  }
}

TEST(PluginBundle, UnsupportedDepthIsAnErrorWithAMessage) {
  RenderMode mode = standard_modes()[2];
  mode.sloppy_depth = "OfxBitDepthNone";  // a host delivering what nobody declared
  const RunResult r = run_node(difference_run(mode), mode);
  EXPECT_EQ(r.status, 1) << describe(r);
  EXPECT_TRUE(has_message(r, "pixel depth 'OfxBitDepthNone' is not supported")) << describe(r);
  EXPECT_EQ(r.unreleased_images, 0u);
}

TEST(PluginBundle, AMissingRequiredInputIsAnErrorWithAMessage) {
  for (const RenderMode& mode : standard_modes()) {
    SCOPED_TRACE(mode.name);
    NodeRun run = difference_run(mode);
    run.inputs.erase("Neutral");
    const RunResult r = run_node(run, mode);
    EXPECT_EQ(r.status, 1) << describe(r);
    EXPECT_TRUE(has_message(r, "the Neutral input is not connected")) << describe(r);
  }
}

}  // namespace
}  // namespace crease
