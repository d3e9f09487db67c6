// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "nodes/mesh/mesh_shading.h"

// Embree's handles, declared here so that only embree_scene.cpp includes Embree's headers.
struct RTCDeviceTy;
struct RTCSceneTy;

namespace crease::renderer {

/// A ray in world space: points origin + t · direction for t in [t_min, t_max]. `direction`
/// need not be unit; t is in units of its length.
struct Ray {
  Eigen::Vector3f origin = Eigen::Vector3f::Zero();
  Eigen::Vector3f direction = Eigen::Vector3f::UnitZ();
  float t_min = 0;
  float t_max = std::numeric_limits<float>::infinity();
};

/// The closest surface a ray met: triangle `triangle` of mesh `mesh` (indices into the meshes the
/// scene was built from and their MeshShading::triangles()), at barycentric coordinates
/// (1 − u − v, u, v) of its corners 0, 1, 2 (Embree's).
struct Hit {
  float t = 0;
  int mesh = 0;
  int triangle = 0;
  float u = 0, v = 0;
  Eigen::Vector3d barycentric() const { return {1.0 - u - v, double(u), double(v)}; }
};

/// The triangles of the render meshes in an Embree 3 BVH (one device, one scene, one triangle
/// geometry per mesh, geometry id = mesh index), for closest-hit (rtcIntersect1) and any-hit
/// (rtcOccluded1) queries from any thread. Embree builds the BVH with TBB, in the caller's TBB
/// arena, so --threads limits it too.
///
/// The device runs Embree's AVX2 kernels on every machine (device config "isa=avx2", the
/// instruction set Crease itself is built for, CREASE_ARCH x86-64-v3): Embree otherwise picks the
/// widest the processor has, and its AVX-512 kernels round hit distances and barycentrics
/// differently (measured: pixels 1.5e-6 apart on a skin render), so an AVX-512 farm machine would
/// not match an AVX2 one. (Within one instruction set, processors of other vendors may still
/// differ in the last bits where Embree uses approximate reciprocals.)
class EmbreeScene {
 public:
  /// Builds the BVH of `meshes` (positions rounded to float). Throws Processing with Embree's
  /// message when Embree fails.
  explicit EmbreeScene(const std::vector<const MeshShading*>& meshes);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  std::optional<Hit> intersect(const Ray& ray) const;
  /// intersect() for `count` rays that start near each other and point alike (camera rays of
  /// neighbouring pixels), eight at a time as one packet (rtcIntersect8): the caller orders them
  /// so that each group of eight covers a compact tile (4 × 2 pixels traverse faster than 8 × 1).
  /// hits[i] is exactly what intersect(rays[i]) gives; a ray with t_max < t_min hits nothing.
  void intersect_coherent(const Ray* rays, std::optional<Hit>* hits, int count) const;
  /// True when anything lies on the ray between t_min and t_max (false when t_max < t_min).
  bool occluded(const Ray& ray) const;
  /// occluded() for `count` coherent rays (shadow rays from neighbouring points toward one small
  /// or distant light), eight at a time as one packet; occluded[i] is exactly occluded(rays[i]).
  /// Incoherent rays (toward an environment) are faster one at a time.
  void occluded_coherent(const Ray* rays, bool* occluded, int count) const;

  /// The bounds of every triangle, for ray offsets and the environment's reach.
  const Eigen::AlignedBox3f& bounds() const { return bounds_; }

 private:
  RTCDeviceTy* device_ = nullptr;
  RTCSceneTy* scene_ = nullptr;
  Eigen::AlignedBox3f bounds_;
};

/// Sets flush-to-zero and denormals-are-zero (MXCSR) on the calling thread for its lifetime and
/// restores the previous mode after: Embree's traversal wants them (denormal arithmetic is ~100×
/// slower), and every render thread sets them, so results do not depend on which thread ran.
class DenormalsFlushed {
 public:
  DenormalsFlushed();
  ~DenormalsFlushed();
  DenormalsFlushed(const DenormalsFlushed&) = delete;
  DenormalsFlushed& operator=(const DenormalsFlushed&) = delete;

 private:
  unsigned previous_;
};

}  // namespace crease::renderer
