// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include "renderer/scene.h"

namespace crease::renderer {

/// What a render writes, one group of channels after another in one interleaved image.
enum class AovKind {
  Beauty,    ///< R, G, B: radiance (ACEScg); A: the share of the pixel's samples that hit a mesh
  Albedo,    ///< albedo.R/G/B: the first hit's diffuse albedo (maps applied), 0 on background
  Normal,    ///< N.x/y/z: the first hit's shading normal, world space, unit (0 on background)
  Depth,     ///< Z: the nearest first-hit depth along the camera's axis (camera-frame z, world
             ///< units) among the pixel's samples; +infinity where none hit
  Diffuse,   ///< diffuse.R/G/B: the beauty's paths whose first scattering was diffuse/subsurface
  Specular,  ///< specular.R/G/B: ... whose first scattering was specular (diffuse + specular +
             ///< directly seen emission = beauty)
  Light,     ///< <name>.R/G/B: the beauty's paths that end on light `light`
};

struct Aov {
  AovKind kind;
  int light = -1;
  std::vector<std::string> channels;
  int offset = 0;  ///< the group's first channel in the image
};

/// The channels a render writes: the beauty (always first), then the AOVs asked for by name:
/// "albedo", "N", "Z", "diffuse", "specular", "lights" (one group per light, named after it).
class AovLayout {
 public:
  /// Throws BadInput for an unknown or repeated name, listing the known ones.
  AovLayout(const std::vector<std::string>& names, const std::vector<Light>& lights);

  /// albedo, N, Z, diffuse, specular.
  static std::vector<std::string> default_names();

  const std::vector<Aov>& aovs() const { return aovs_; }
  int channels() const { return channels_; }
  std::vector<std::string> channel_names() const;
  /// The first channel of `kind` (for Light: of light `light`), or -1 when not written.
  int offset(AovKind kind, int light = -1) const;

 private:
  std::vector<Aov> aovs_;
  int channels_ = 0;
};

}  // namespace crease::renderer
