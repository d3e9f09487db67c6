// SPDX-License-Identifier: Apache-2.0
// What a host sees of the bundle's descriptors beyond the documented tables: labels a user can
// read, and the contexts each effect offers and what those require of its clips.
#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "plugin/abi/ofx_image_effect.h"
#include "tests/ofx_host/test_host.h"

namespace crease {
namespace {
using namespace test::ofx_host;

bool has(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

TEST(PluginDescriptors, LabelsAreWordsWithSpacesAndIdentifiersStayAsTheyWere) {
  const std::map<std::string, std::string> labels{
      {"org.crease.NormalDifference", "Normal Difference"},
      {"org.crease.ApplyDetail", "Apply Detail"},
      {"org.crease.ShapeFromShading", "Shape From Shading"},
      {"org.crease.PhotometricStereo", "Photometric Stereo"},
      {"org.crease.DetailBlend", "Detail Blend"},
      {"org.crease.Relight", "Relight"}};
  const std::vector<std::string> ids = bundle_plugins();
  EXPECT_EQ(ids.size(), labels.size());
  for (const auto& [id, label] : labels) {
    EXPECT_TRUE(has(ids, id)) << id;
    const PluginDeclaration d = declare_plugin(id);
    ASSERT_EQ(d.status, 0) << id << ": " << d.failed_action;
    EXPECT_EQ(d.label, label) << id;
  }
}

// The Filter context's contract (a clip named Source, the Output, every other clip optional),
// for each effect that offers it; ShapeFromShading, the one effect with a single main input,
// does.
TEST(PluginDescriptors, EffectsOfferingTheFilterContextDescribeItsClips) {
  EXPECT_TRUE(
      has(declare_plugin("org.crease.ShapeFromShading").contexts, kOfxImageEffectContextFilter));
  for (const std::string& id : bundle_plugins()) {
    const PluginDeclaration general = declare_plugin(id);
    ASSERT_EQ(general.status, 0) << id << ": " << general.failed_action;
    EXPECT_TRUE(has(general.contexts, kOfxImageEffectContextGeneral)) << id;
    if (!has(general.contexts, kOfxImageEffectContextFilter)) continue;
    const PluginDeclaration filter = declare_plugin(id, kOfxImageEffectContextFilter);
    ASSERT_EQ(filter.status, 0) << id << ": " << filter.failed_action;
    std::set<std::string> required;
    for (const DeclaredClip& c : filter.clips)
      if (!c.optional) required.insert(c.name);
    EXPECT_EQ(required, (std::set<std::string>{kOfxImageEffectSimpleSourceClipName,
                                               kOfxImageEffectOutputClipName}))
        << id;
  }
}

}  // namespace
}  // namespace crease
