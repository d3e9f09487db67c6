// SPDX-License-Identifier: Apache-2.0
#include "renderer/embree_scene.h"

#include <algorithm>
#include <string>

#include <embree3/rtcore.h>
#include <fmt/format.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include "nodes/error.h"

namespace crease::renderer {
namespace {

void check(RTCDevice device, const char* step) {
  const RTCError error = rtcGetDeviceError(device);
  if (error != RTC_ERROR_NONE)
    throw_processing(fmt::format("Embree: {} failed (error {})", step, int(error)));
}

RTCRay embree_ray(const Ray& ray) {
  RTCRay r;
  r.org_x = ray.origin.x();
  r.org_y = ray.origin.y();
  r.org_z = ray.origin.z();
  r.dir_x = ray.direction.x();
  r.dir_y = ray.direction.y();
  r.dir_z = ray.direction.z();
  r.tnear = ray.t_min;
  r.tfar = ray.t_max;
  r.time = 0;
  r.mask = ~0u;
  r.id = 0;
  r.flags = 0;
  return r;
}

RTCRayHit embree_ray_hit(const Ray& ray) {
  RTCRayHit rayhit;
  rayhit.ray = embree_ray(ray);
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rayhit;
}

/// What Embree reports for one ray (a single ray's fields or a packet's lane).
std::optional<Hit> hit_of(unsigned geometry, unsigned primitive, float t, float u, float v) {
  if (geometry == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  return Hit{t, int(geometry), int(primitive), u, v};
}

}  // namespace

EmbreeScene::EmbreeScene(const std::vector<const MeshShading*>& meshes) {
  DenormalsFlushed flushed;
  device_ = rtcNewDevice("isa=avx2");  // the same kernels on every machine (see the header)
  if (!device_) throw_processing("Embree: no device (rtcNewDevice failed)");
  scene_ = rtcNewScene(device_);
  check(device_, "rtcNewScene");
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const std::vector<MeshShading::Triangle>& triangles = meshes[m]->triangles();
    const std::vector<MeshShading::Corner>& corners = meshes[m]->corners();
    RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), corners.size()));
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), triangles.size()));
    check(device_, "allocating the triangle buffers");
    for (std::size_t c = 0; c < corners.size(); ++c) {
      const Eigen::Vector3f p = corners[c].position.cast<float>();
      for (int k = 0; k < 3; ++k) vertices[3 * c + std::size_t(k)] = p[k];
      bounds_.extend(p);
    }
    for (std::size_t t = 0; t < triangles.size(); ++t)
      for (std::size_t k = 0; k < 3; ++k) indices[3 * t + k] = unsigned(triangles[t].corners[k]);
    rtcCommitGeometry(geometry);
    rtcAttachGeometryByID(scene_, geometry, unsigned(m));
    rtcReleaseGeometry(geometry);
    check(device_, "adding a mesh");
  }
  rtcCommitScene(scene_);
  check(device_, "building the BVH");
}

EmbreeScene::~EmbreeScene() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

std::optional<Hit> EmbreeScene::intersect(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rayhit = embree_ray_hit(ray);
  rtcIntersect1(scene_, &context, &rayhit);
  return hit_of(rayhit.hit.geomID, rayhit.hit.primID, rayhit.ray.tfar, rayhit.hit.u, rayhit.hit.v);
}

namespace {

// Embree's packet layout (RTCRayHit8/RTCRay8) filled from groups of up to eight rays: lanes past
// `n` and rays with an empty interval are inactive, the rest take the rays' values lane by lane.
template <class Packet>
void fill_lanes(Packet& packet, const Ray* rays, int n, int* valid) {
  for (int i = 0; i < 8; ++i) {
    const bool active = i < n && rays[i].t_min <= rays[i].t_max;
    valid[i] = active ? -1 : 0;
    if (!active) continue;
    const Ray& r = rays[i];
    packet.org_x[i] = r.origin.x();
    packet.org_y[i] = r.origin.y();
    packet.org_z[i] = r.origin.z();
    packet.dir_x[i] = r.direction.x();
    packet.dir_y[i] = r.direction.y();
    packet.dir_z[i] = r.direction.z();
    packet.tnear[i] = r.t_min;
    packet.tfar[i] = r.t_max;
    packet.time[i] = 0;
    packet.mask[i] = ~0u;
    packet.id[i] = 0;
    packet.flags[i] = 0;
  }
}

RTCIntersectContext coherent_context() {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  return context;
}

}  // namespace

void EmbreeScene::intersect_coherent(const Ray* rays, std::optional<Hit>* hits, int count) const {
  RTCIntersectContext context = coherent_context();
  alignas(32) RTCRayHit8 packet;
  alignas(32) int valid[8];
  for (int start = 0; start < count; start += 8) {
    const int n = std::min(8, count - start);
    fill_lanes(packet.ray, rays + start, n, valid);
    for (int i = 0; i < 8; ++i)
      packet.hit.geomID[i] = packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect8(valid, scene_, &context, &packet);
    for (int i = 0; i < n; ++i)  // an inactive lane keeps the invalid geometry id set above
      hits[start + i] = hit_of(packet.hit.geomID[i], packet.hit.primID[i], packet.ray.tfar[i],
                               packet.hit.u[i], packet.hit.v[i]);
  }
}

void EmbreeScene::occluded_coherent(const Ray* rays, bool* occluded, int count) const {
  RTCIntersectContext context = coherent_context();
  alignas(32) RTCRay8 packet;
  alignas(32) int valid[8];
  for (int start = 0; start < count; start += 8) {
    const int n = std::min(8, count - start);
    fill_lanes(packet, rays + start, n, valid);
    rtcOccluded8(valid, scene_, &context, &packet);
    for (int i = 0; i < n; ++i) occluded[start + i] = valid[i] && packet.tfar[i] < 0;
  }
}

bool EmbreeScene::occluded(const Ray& ray) const {
  if (!(ray.t_min <= ray.t_max))
    return false;  // an empty interval (Embree would keep a negative tfar)
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r = embree_ray(ray);
  rtcOccluded1(scene_, &context, &r);
  return r.tfar < 0;  // Embree sets tfar to -inf when it finds a hit
}

DenormalsFlushed::DenormalsFlushed() : previous_(_mm_getcsr()) {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

DenormalsFlushed::~DenormalsFlushed() {
  _mm_setcsr(previous_);
}

}  // namespace crease::renderer
