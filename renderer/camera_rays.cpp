// SPDX-License-Identifier: Apache-2.0
#include "renderer/camera_rays.h"

#include <algorithm>
#include <cassert>
#include <limits>

#include <Eigen/LU>

namespace crease::renderer {

CameraRays::CameraRays(const Camera& camera, int frame, bool centred, Sampler sampler)
    : world_from_pixel_((camera.R.transpose() * camera.K.inverse()).cast<float>()),
      origin_(camera.centre().cast<float>()),
      axis_(camera.R.row(2).transpose().cast<float>()),
      frame_(frame),
      centred_(centred),
      sampler_(sampler) {}

Ray CameraRays::ray_at(int x, int y, SampleStream& random) const {
  const Eigen::Vector2f jitter = centred_ ? Eigen::Vector2f(0.5f, 0.5f) : random.next2();
  const Eigen::Vector3f d =
      world_from_pixel_ * Eigen::Vector3f(float(x) + jitter.x(), float(y) + jitter.y(), 1);
  return {origin_, d.normalized(), 0, std::numeric_limits<float>::infinity()};
}

void CameraRays::trace(const EmbreeScene& scene, int sample, const Rect& rows,
                       std::vector<CameraSample>& out, const PixelMask& skip) const {
  assert(rows.height() == 1 || rows.height() == 2);
  out.clear();
  constexpr int kPacket = 2 * kTileWidth;
  Ray rays[kPacket];
  std::optional<Hit> hits[kPacket];
  for (int tx = rows.x0; tx < rows.x1; tx += kTileWidth) {
    const std::size_t first = out.size();
    int n = 0;
    for (int y = rows.y0; y < rows.y1; ++y)
      for (int x = tx; x < std::min(tx + kTileWidth, rows.x1); ++x) {
        if (skip(x, y)) continue;
        SampleStream random(frame_, x, y, sample, sampler_);
        rays[n] = ray_at(x, y, random);
        out.push_back({x, y, random, rays[n], std::nullopt});
        ++n;
      }
    scene.intersect_coherent(rays, hits, n);
    for (int i = 0; i < n; ++i) out[first + std::size_t(i)].hit = hits[i];
  }
}

void CameraRays::reuse(const std::optional<Hit>* const* hits, int sample, const Rect& rows,
                       std::vector<CameraSample>& out, const PixelMask& skip) const {
  assert(rows.height() == 1 || rows.height() == 2);
  out.clear();
  for (int tx = rows.x0; tx < rows.x1; tx += kTileWidth)
    for (int y = rows.y0; y < rows.y1; ++y)
      for (int x = tx; x < std::min(tx + kTileWidth, rows.x1); ++x) {
        if (skip(x, y)) continue;
        SampleStream random(frame_, x, y, sample, sampler_);
        const Ray ray = ray_at(x, y, random);
        out.push_back({x, y, random, ray, hits[y - rows.y0][x - rows.x0]});
      }
}

}  // namespace crease::renderer
