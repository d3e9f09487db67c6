// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "nodes/capture/camera.h"
#include "nodes/image/rect.h"
#include "renderer/embree_scene.h"
#include "renderer/sampling.h"

namespace crease::renderer {

/// One camera sample: its pixel (x right, y down, as nodes/capture/camera.h), its random numbers
/// (the pixel jitter already drawn), its ray in world space (unit direction) and the closest hit.
struct CameraSample {
  int x = 0, y = 0;
  SampleStream random;
  Ray ray;
  std::optional<Hit> hit;
};

/// Pixels of `region` that a sample pass leaves out: `done`, one flag per pixel row by row
/// (null: none).
struct PixelMask {
  const std::uint8_t* done = nullptr;
  Rect region;
  bool operator()(int x, int y) const {
    return done && done[std::size_t(y - region.y0) * std::size_t(region.width()) +
                        std::size_t(x - region.x0)];
  }
};

/// The renderer's primary visibility: pinhole camera rays (nodes/capture/camera.h's model: the
/// pixel position through K⁻¹ into the camera frame, then Rᵀ into the world) and their closest
/// hits.
class CameraRays {
 public:
  /// `centred`: every ray through its pixel's centre (the preview); otherwise each sample is
  /// placed within its pixel by dimension 0 of its SampleStream (`sampler`, `frame`, x, y,
  /// sample), a box filter.
  CameraRays(const Camera& camera, int frame, bool centred, Sampler sampler);

  /// The samples of sample index `sample` at pixels x0 ≤ x < x1 of rows y0 ≤ y < y1 (one or two
  /// rows), traced together: they come out tile by tile (4 × 2 pixels, each tile row by row; the
  /// last tile narrower when the width is not a multiple of 4), each tile one Embree packet, as
  /// compact tiles traverse faster than rows. A sample's hit does not depend on its tile
  /// (EmbreeScene::intersect_coherent), so the image does not depend on how rows are paired.
  /// Pixels `skip(x, y)` are left out (adaptive sampling's converged pixels), the rest keep
  /// their order.
  void trace(const EmbreeScene& scene, int sample, const Rect& rows, std::vector<CameraSample>& out,
             const PixelMask& skip = {}) const;
  /// As trace(), with each sample's hit taken from `hits` (the rows' hits row by row, as
  /// PrimaryHits stores what trace() found) instead of tracing it.
  void reuse(const std::optional<Hit>* const* hits, int sample, const Rect& rows,
             std::vector<CameraSample>& out, const PixelMask& skip = {}) const;

  static constexpr int kTileWidth = 4;  ///< a packet of eight rays covers 4 × 2 pixels

  const Eigen::Vector3f& origin() const { return origin_; }
  /// The optical axis in world space (camera-frame +z): depth is distance along it.
  const Eigen::Vector3f& axis() const { return axis_; }

 private:
  Eigen::Matrix3f world_from_pixel_;
  Eigen::Vector3f origin_, axis_;
  /// Pixel (x, y)'s camera ray, placed by `random`'s dimension 0 (read from it) or centred.
  Ray ray_at(int x, int y, SampleStream& random) const;

  int frame_;
  bool centred_;
  Sampler sampler_;
};

}  // namespace crease::renderer
