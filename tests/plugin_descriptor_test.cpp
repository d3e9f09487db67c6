// SPDX-License-Identifier: Apache-2.0
// What a host sees of the bundle's descriptors beyond the documented tables: labels a user can
// read, the contexts each effect offers and what those require of its clips, and parameters laid
// out on pages and in groups.
#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "plugin/abi/ofx_image_effect.h"
#include "plugin/abi/ofx_param.h"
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

// Every parameter is on exactly one page; a group's members name it as their parent and are on
// its page (hosts that show pages but not groups list them there).
void expect_laid_out(const PluginDeclaration& d) {
  std::map<std::string, const DeclaredParam*> by_name;
  for (const DeclaredParam& p : d.params) by_name[p.name] = &p;
  std::map<std::string, std::vector<std::string>> pages_of;
  for (const DeclaredParam& p : d.params) {
    if (p.type != kOfxParamTypePage) continue;
    for (const std::string& child : p.page_children) {
      EXPECT_TRUE(by_name.count(child)) << d.identifier << ": page " << p.name << " shows " << child
                                        << ", which is not a parameter";
      pages_of[child].push_back(p.name);
    }
  }
  for (const DeclaredParam& p : d.params) {
    if (p.type == kOfxParamTypePage) continue;
    EXPECT_EQ(pages_of[p.name].size(), 1u) << d.identifier << ": " << p.name << "'s pages";
    if (p.parent.empty()) continue;
    auto group = by_name.find(p.parent);
    ASSERT_NE(group, by_name.end()) << d.identifier << ": " << p.name << "'s parent";
    EXPECT_EQ(group->second->type, kOfxParamTypeGroup) << d.identifier << ": " << p.name;
    EXPECT_EQ(pages_of[p.name], pages_of[p.parent]) << d.identifier << ": " << p.name;
  }
}

TEST(PluginDescriptors, EveryParameterIsOnAPage) {
  for (const std::string& id : bundle_plugins()) {
    const PluginDeclaration d = declare_plugin(id);
    ASSERT_EQ(d.status, 0) << id << ": " << d.failed_action;
    expect_laid_out(d);
  }
}

// Each light's parameters are in a group of their own, labelled with the light.
void expect_grouped_per_light(const std::string& id, int lights,
                              const std::vector<std::string>& suffixes) {
  const PluginDeclaration d = declare_plugin(id);
  ASSERT_EQ(d.status, 0) << id << ": " << d.failed_action;
  std::map<std::string, const DeclaredParam*> by_name;
  for (const DeclaredParam& p : d.params) by_name[p.name] = &p;
  std::set<std::string> groups;
  for (int i = 1; i <= lights; ++i)
    for (const std::string& suffix : suffixes) {
      const std::string name = fmt::format("light{}{}", i, suffix);
      ASSERT_TRUE(by_name.count(name)) << id << ": " << name;
      const std::string& parent = by_name[name]->parent;
      ASSERT_TRUE(by_name.count(parent)) << id << ": " << name << " is in no group";
      EXPECT_EQ(by_name[parent]->label, fmt::format("Light {}", i)) << id << ": " << name;
      groups.insert(parent);
    }
  EXPECT_EQ(int(groups.size()), lights) << id;
}

TEST(PluginDescriptors, PerLightParametersAreGroupedByLight) {
  expect_grouped_per_light("org.crease.PhotometricStereo", 8, {"_direction", "_intensity"});
  expect_grouped_per_light(
      "org.crease.Relight", 3,
      {"", "_type", "_direction", "_position", "_radius", "_color", "_intensity"});
}

}  // namespace
}  // namespace crease
