// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nodes/mesh/mesh_shading.h"

struct RTCDeviceTy;
struct RTCSceneTy;

namespace crease::bench {

/// The reference the renderer's ray rates are measured against: Embree 3 called directly, on its
/// own device (the renderer's `isa=avx2`, so both run the same kernels) and scene of the same
/// triangles, with nothing of the renderer in the loop but the rays' arithmetic. Every rate is
/// rays per second over TBB's threads, the rays made in the loop as a renderer must.
class RawEmbree {
 public:
  explicit RawEmbree(const MeshShading& mesh);
  ~RawEmbree();
  RawEmbree(const RawEmbree&) = delete;
  RawEmbree& operator=(const RawEmbree&) = delete;

  /// How camera rays are handed to Embree.
  enum class Method {
    Single,       ///< rtcIntersect1 each
    RowStreams,   ///< rtcIntersect1M on 64 neighbours of a row, the coherent flag set
    TilePackets,  ///< rtcIntersect8 on 4 × 2 pixels
  };
  /// Closest hits of the pinhole rays through the centres of a width × height image (pixel
  /// (x, y) → origin + world_from_pixel · (x + ½, y + ½, 1), normalised); `hits` gets how many hit.
  double camera_rate(Method method, const Eigen::Matrix3f& world_from_pixel,
                     const Eigen::Vector3f& origin, int width, int height, long& hits) const;
  /// Closest hits of `count` rays from uniform points in the scene's bounds in uniform
  /// directions (rtcIntersect1 each: incoherent rays gain nothing from packets).
  double random_rate(int count) const;

 private:
  RTCDeviceTy* device_ = nullptr;
  RTCSceneTy* scene_ = nullptr;
  Eigen::AlignedBox3f bounds_;
};

}  // namespace crease::bench
