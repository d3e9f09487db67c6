// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "nodes/capture/camera.h"
#include "nodes/image/rect.h"
#include "renderer/embree_scene.h"
#include "renderer/materials.h"
#include "renderer/render_scene.h"
#include "renderer/sampling.h"

namespace crease::renderer {

/// The camera rays' closest hits of a render, kept for the next: a render of the same geometry
/// (the same SceneGeometry object) from the same camera, frame, sampler, pixel placement
/// (preview or not), region and samples finds its camera rays' hits here instead of tracing
/// them. Hits do not depend on lights or materials, so a light dragged in the Relight node, a
/// lookdev rig's lights and sweeps, and its variants' materials all reuse them; the image is
/// bit-identical to one traced from scratch (a ray's hit does not depend on how it was traced,
/// EmbreeScene::intersect_coherent). The shading points are evaluated again from the hits: an
/// interpolation of the hit triangle's records, a small part of a sample's cost.
///
/// Hits are stored row by row as render() traces them (a pass of adaptive sampling traces whole
/// rows while it stores, so that a later render with other converged pixels finds every hit).
/// A render whose hits would need more than `max_bytes` (24 bytes a sample) stores nothing and
/// traces as if there were no store. Not for concurrent renders.
class PrimaryHits {
 public:
  explicit PrimaryHits(std::size_t max_bytes = std::size_t(512) << 20) : max_bytes_(max_bytes) {}

  struct Key {
    std::weak_ptr<const SceneGeometry> geometry;
    Camera camera;
    int frame = 0;
    Sampler sampler = Sampler::sobol;
    bool centred = false;
    Rect region;
    int samples = 0;
  };
  /// Makes the store hold `key`'s hits: kept when it held them already, emptied otherwise.
  /// False when they would not fit in max_bytes (nothing is stored then).
  bool prepare(const Key& key);
  /// Row y (of the region) of sample s: its region.width() hits, or null when not stored yet.
  const std::optional<Hit>* row(int s, int y) const;
  /// Row y of sample s, to be written (by one thread; rows are disjoint), then stored().
  std::optional<Hit>* fill(int s, int y);
  void stored(int s, int y);

  /// Preview renders (one sample a pixel, direct light only) also keep each pixel's light from
  /// each light after its shadow ray, so that a light unchanged since the last render, with
  /// the same materials, is neither sampled nor traced again: each light's share of a preview
  /// pixel depends on that light alone (its own dimensions, weight 1), and replayed in the
  /// order it was added, the pixel is the same bits.
  struct LightRecord {
    Rgb diffuse = Rgb::Zero(), specular = Rgb::Zero();
  };
  /// Starts a preview render's records: which lights are unchanged since the last render (all
  /// changed when the materials or the number of lights differ), and whether the materials are.
  /// False, and nothing kept, when the records would not fit in max_bytes beside the hits
  /// (LightRecord a light and ShadingPoint a pixel).
  bool prepare_lights(const std::vector<Light>& lights, const std::vector<Material>& materials);
  /// Whether light i's records in row y are those of the last render's same light.
  bool reusable(int y, int i) const;
  /// Row y's records, light by light for each pixel: width × lights.
  LightRecord* light_row(int y);
  /// Each preview pixel's first shading point (none where the camera ray saw emission or
  /// nothing): it depends on the hit and the materials alone, so a light-only re-render neither
  /// interpolates the hit's shading records nor builds its BSDF again. Row y's, one per pixel.
  std::optional<ShadingPoint>* shading_row(int y);
  /// Whether row y's shading points are those of the last render with the same materials.
  bool shading_reusable(int y) const;
  /// Row y's records and shading points are this render's.
  void lights_recorded(int y);

 private:
  bool same(const Key& key) const;
  std::size_t max_bytes_;
  std::optional<Key> key_;
  std::vector<std::optional<Hit>> hits_;
  std::vector<std::uint8_t> stored_;  ///< per (sample, row)
  std::vector<Light> lights_;
  std::vector<Material> materials_;
  std::vector<std::uint8_t> unchanged_;  ///< per light, against the last render's
  bool same_materials_ = false;          ///< as the last render's
  std::vector<LightRecord> records_;
  std::vector<std::optional<ShadingPoint>> shading_;
  std::vector<long long> row_render_;  ///< per row: the render its records are from
  long long render_ = 0;               ///< this render's number
};

}  // namespace crease::renderer
