// SPDX-License-Identifier: Apache-2.0
#include "renderer/aov.h"

#include <algorithm>

#include <fmt/format.h>

#include "nodes/error.h"

namespace crease::renderer {
namespace {

std::vector<std::string> colour_channels(const std::string& layer) {
  return {layer + ".R", layer + ".G", layer + ".B"};
}

}  // namespace

std::vector<std::string> AovLayout::default_names() {
  return {"albedo", "N", "Z", "diffuse", "specular"};
}

AovLayout::AovLayout(const std::vector<std::string>& names, const std::vector<Light>& lights) {
  auto add = [&](AovKind kind, std::vector<std::string> channels, int light = -1) {
    aovs_.push_back({kind, light, channels, channels_});
    channels_ += int(channels.size());
  };
  add(AovKind::Beauty, {"R", "G", "B", "A"});
  std::vector<std::string> seen;
  for (const std::string& name : names) {
    if (std::find(seen.begin(), seen.end(), name) != seen.end())
      throw_bad_input(fmt::format("AOV \"{}\" is asked for twice", name));
    seen.push_back(name);
    if (name == "albedo")
      add(AovKind::Albedo, colour_channels("albedo"));
    else if (name == "N")
      add(AovKind::Normal, {"N.x", "N.y", "N.z"});
    else if (name == "Z")
      add(AovKind::Depth, {"Z"});
    else if (name == "diffuse")
      add(AovKind::Diffuse, colour_channels("diffuse"));
    else if (name == "specular")
      add(AovKind::Specular, colour_channels("specular"));
    else if (name == "lights")
      for (std::size_t i = 0; i < lights.size(); ++i)
        add(AovKind::Light, colour_channels(lights[i].name), int(i));
    else
      throw_bad_input(fmt::format(
          "unknown AOV \"{}\"; the renderer writes albedo, N, Z, diffuse, specular and lights",
          name));
  }
}

std::vector<std::string> AovLayout::channel_names() const {
  std::vector<std::string> names;
  for (const Aov& a : aovs_) names.insert(names.end(), a.channels.begin(), a.channels.end());
  return names;
}

int AovLayout::offset(AovKind kind, int light) const {
  for (const Aov& a : aovs_)
    if (a.kind == kind && a.light == light) return a.offset;
  return -1;
}

}  // namespace crease::renderer
