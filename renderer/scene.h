// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nodes/capture/camera.h"
#include "nodes/detail/apply_detail.h"
#include "nodes/image/image.h"
#include "nodes/mesh/mesh.h"
#include "renderer/rgb.h"
#include "renderer/sampling.h"

namespace crease::renderer {

/// The scene the renderer draws, as plain data: what SCENE.json describes (renderer/scene_file.h
/// reads one) and what a host such as the OpenFX Relight node builds from its own inputs.
///
/// World space is the meshes' (after their transforms), in their units; directions are world
/// directions. The camera is nodes/capture/camera.h's pinhole model. Colours are ACEScg
/// (renderer/rgb.h).

/// OpenSubdiv's schemes: Catmull-Clark (any polygons), Loop (triangles only), or none (the
/// polygons as they are, fan-triangulated, shaded with their smoothed corner normals).
enum class SubdivScheme { None, Catmark, Loop };

/// An edge made sharper than the scheme's smooth rule (OpenSubdiv's semi-sharp creases: 0 smooth,
/// 10 and above infinitely sharp), between two position indices of the mesh.
struct CreaseEdge {
  int v0 = 0, v1 = 0;
  float sharpness = 0;
};

struct Subdivision {
  SubdivScheme scheme = SubdivScheme::None;
  int level = 0;  ///< uniform refinement levels (catmark, loop: 1 or more)
  std::vector<CreaseEdge> creases;
  /// > 0 when the scene asked for a projected edge length (pixels of its camera) instead of a
  /// level: `level` was then chosen for it (subdivision_level.h). Kept for messages.
  double edge_px = 0;
};

struct SceneMesh {
  std::string name;  ///< for messages: the OBJ file, or what the host calls it
  Mesh mesh;         ///< world positions and normals (the transform already applied)
  Subdivision subdivision;
  int material = 0;  ///< index into Scene::materials
};

/// An image read for lookup by UV (nodes/mesh/uv_layout.h's convention, v up, any size, bilinear
/// between texel centres): always 4 channels, RGB and A = validity (1 where the file had no
/// alpha). Colour maps hold ACEScg; data maps (normals, roughness, detail) hold their numbers.
struct TextureMap {
  std::shared_ptr<const Image> image;  ///< null: no map
  explicit operator bool() const { return image != nullptr; }
};

/// The detail difference map of the bake: UV space, RGB = D in tangent space
/// (nodes/mesh/tangent_frame.h), A = validity, put onto the shading normal by nodes'
/// detail_normal() with weight strength · A.
struct DetailMap {
  TextureMap map;
  float strength = 1;
  DetailMode mode = DetailMode::Add;
};

enum class MaterialType {
  Lambert,  ///< albedo / π
  /// Skin: a diffuse base (subsurface random walk, or Lambert in preview) under two GGX
  /// specular lobes; the parameters are in renderer/materials.h.
  Skin,
};

struct Material {
  std::string name;
  MaterialType type = MaterialType::Lambert;
  Rgb albedo = Rgb::Constant(0.8f);  ///< diffuse reflectance (× albedo_map's RGB)
  float roughness = 1;               ///< skin: scales both lobes' GGX α (× roughness_map's R)
  float specular = 1;  ///< skin: scales the specular reflectance (× specular_map's R)
  /// Skin: the subsurface mean free path per channel (R, G, B), world units: how far light of
  /// each colour goes between scatterings (skin's red goes about three to five times as far as
  /// its blue). Zero: no subsurface scattering.
  Rgb mean_free_path = Rgb::Zero();
  TextureMap albedo_map, specular_map, roughness_map;
  TextureMap normal_map;  ///< tangent space, RGB = signed unit xyz (not 0..1 encoded)
  DetailMap detail;
  bool needs_uvs() const {
    return albedo_map || specular_map || roughness_map || normal_map || detail.map;
  }
};

enum class LightType {
  Directional,  ///< from `direction` (toward the light), `irradiance` on a surface facing it
  Sphere,       ///< `centre`, `radius`, uniform `radiance` leaving its surface
  Rect,  ///< parallelogram `centre` ± edge_u/2 ± edge_v/2, `radiance` toward edge_u × edge_v
  Environment,  ///< at infinity: `radiance` × `map` (lat-long, 2:1) when there is one
};

struct Light {
  LightType type = LightType::Directional;
  std::string name;  ///< names its AOV; "light<i>" when the scene gives none
  Eigen::Vector3f direction = Eigen::Vector3f::UnitZ();  ///< unit
  Rgb irradiance = Rgb::Ones();
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  float radius = 1;
  Eigen::Vector3f edge_u = Eigen::Vector3f::UnitX(), edge_v = Eigen::Vector3f::UnitY();
  Rgb radiance = Rgb::Ones();  ///< sphere, rect; environment: the colour (multiplies the map)
  /// Environment map: RGB radiance in ACEScg, lat-long over the sphere of directions (see
  /// renderer/lights.h for the axes), width = 2 × height.
  std::shared_ptr<const Image> map;
  /// Environment: world-from-map rotation. The radiance seen along world direction d is the
  /// map's along orientation⁻¹ d, so turning the environment turns its map, not the subject.
  Eigen::Matrix3f orientation = Eigen::Matrix3f::Identity();
};

/// Adaptive sampling (SCENE.json `"adaptive"`): a pixel stops taking samples once the standard
/// error of its mean luminance, seen through a square root (close to a display's encoding),
/// σ_Y / √n / √(Y + 10⁻⁴), is at most `threshold`, after at least `min_samples`. Off at
/// threshold 0.
struct Adaptive {
  float threshold = 0;
  int min_samples = 16;
};

/// The most samples per pixel a render takes (SCENE.json, --spp, the Relight node): 2^20, far
/// past where a pixel's noise stops mattering, and a bound on a typo's cost.
inline constexpr int kMaxSamples = 1 << 20;

struct Scene {
  Camera camera;
  std::vector<SceneMesh> meshes;
  std::vector<Material> materials;
  std::vector<Light> lights;
  int samples = 16;                  ///< samples per pixel, 1 to kMaxSamples
  int max_depth = 8;                 ///< scattering events per path (1: direct lighting only)
  Sampler sampler = Sampler::sobol;  ///< how a pixel's samples draw their numbers
  Adaptive adaptive;                 ///< off unless its threshold is set
};

}  // namespace crease::renderer
