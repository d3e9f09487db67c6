// SPDX-License-Identifier: Apache-2.0
// What a host sees of the bundle's descriptors beyond the documented tables: labels a user can
// read.
#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace crease
