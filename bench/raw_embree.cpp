// SPDX-License-Identifier: Apache-2.0
#include "bench/raw_embree.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>
#include <stdexcept>

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include "renderer/embree_scene.h"
#include "renderer/sampling.h"

namespace crease::bench {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();

template <class Rays>
void set_lane(Rays& r, int i, const Eigen::Vector3f& o, const Eigen::Vector3f& d) {
  r.org_x[i] = o.x();
  r.org_y[i] = o.y();
  r.org_z[i] = o.z();
  r.dir_x[i] = d.x();
  r.dir_y[i] = d.y();
  r.dir_z[i] = d.z();
  r.tnear[i] = 0;
  r.tfar[i] = kInfinity;
  r.time[i] = 0;
  r.mask[i] = ~0u;
  r.id[i] = 0;
  r.flags[i] = 0;
}

RTCRayHit ray_hit(const Eigen::Vector3f& o, const Eigen::Vector3f& d) {
  RTCRayHit rh;
  rh.ray = {o.x(), o.y(), o.z(), 0, d.x(), d.y(), d.z(), 0, kInfinity, ~0u, 0, 0};
  rh.hit.geomID = rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

RawEmbree::RawEmbree(const MeshShading& mesh) {
  const renderer::DenormalsFlushed flushed;
  device_ = rtcNewDevice("isa=avx2");
  scene_ = rtcNewScene(device_);
  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                               mesh.corners().size()));
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), mesh.triangles().size()));
  if (!vertices || !indices) throw std::runtime_error("raw Embree: no geometry buffers");
  for (std::size_t c = 0; c < mesh.corners().size(); ++c) {
    const Eigen::Vector3f p = mesh.corners()[c].position.cast<float>();
    std::copy(p.data(), p.data() + 3, vertices + 3 * c);
    bounds_.extend(p);
  }
  for (std::size_t t = 0; t < mesh.triangles().size(); ++t)
    for (std::size_t k = 0; k < 3; ++k)
      indices[3 * t + k] = unsigned(mesh.triangles()[t].corners[k]);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene_);
  if (rtcGetDeviceError(device_) != RTC_ERROR_NONE)
    throw std::runtime_error("raw Embree: building the scene failed");
}

RawEmbree::~RawEmbree() {
  rtcReleaseScene(scene_);
  rtcReleaseDevice(device_);
}

double RawEmbree::camera_rate(Method method, const Eigen::Matrix3f& world_from_pixel,
                              const Eigen::Vector3f& origin, int width, int height,
                              long& hits) const {
  std::atomic<long> found = 0;
  const auto direction = [&](int x, int y) {
    return (world_from_pixel * Eigen::Vector3f(float(x) + 0.5f, float(y) + 0.5f, 1)).normalized();
  };
  const auto start = std::chrono::steady_clock::now();
  // Row pairs, so that tile packets and the other methods split the work alike.
  tbb::parallel_for(tbb::blocked_range<int>(0, (height + 1) / 2), [&](const auto& pairs) {
    const renderer::DenormalsFlushed flushed;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    if (method != Method::Single) context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    long local = 0;
    for (int pair = pairs.begin(); pair < pairs.end(); ++pair) {
      const int y0 = 2 * pair, y1 = std::min(height, y0 + 2);
      if (method == Method::TilePackets) {
        alignas(32) RTCRayHit8 packet;
        alignas(32) int valid[8];
        for (int x0 = 0; x0 < width; x0 += 4) {
          for (int i = 0; i < 8; ++i) {
            const int x = x0 + i % 4, y = y0 + i / 4;
            valid[i] = x < width && y < y1 ? -1 : 0;
            if (valid[i]) set_lane(packet.ray, i, origin, direction(x, y));
            packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
          }
          rtcIntersect8(valid, scene_, &context, &packet);
          for (int i = 0; i < 8; ++i)
            local += valid[i] && packet.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
        }
        continue;
      }
      for (int y = y0; y < y1; ++y) {
        if (method == Method::Single) {
          for (int x = 0; x < width; ++x) {
            RTCRayHit rh = ray_hit(origin, direction(x, y));
            rtcIntersect1(scene_, &context, &rh);
            local += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
          }
          continue;
        }
        RTCRayHit batch[64];
        for (int x0 = 0; x0 < width; x0 += 64) {
          const int n = std::min(64, width - x0);
          for (int i = 0; i < n; ++i) batch[i] = ray_hit(origin, direction(x0 + i, y));
          rtcIntersect1M(scene_, &context, batch, unsigned(n), sizeof(RTCRayHit));
          for (int i = 0; i < n; ++i) local += batch[i].hit.geomID != RTC_INVALID_GEOMETRY_ID;
        }
      }
    }
    found += local;
  });
  const double seconds = seconds_since(start);
  hits = found;
  return double(width) * height / seconds;
}

double RawEmbree::random_rate(int count) const {
  constexpr int kBlock = 4096;
  const auto start = std::chrono::steady_clock::now();
  tbb::parallel_for(tbb::blocked_range<int>(0, (count + kBlock - 1) / kBlock), [&](const auto& r) {
    const renderer::DenormalsFlushed flushed;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (int block = r.begin(); block < r.end(); ++block)
      for (int i = block * kBlock; i < std::min(count, (block + 1) * kBlock); ++i) {
        renderer::SampleStream random(0, i, 0, 0);
        const Eigen::Vector2f a = random.next2(), b = random.next2();
        const Eigen::Vector3f o =
            bounds_.min() + bounds_.sizes().cwiseProduct(Eigen::Vector3f(a.x(), a.y(), b.x()));
        RTCRayHit rh = ray_hit(o, renderer::uniform_sphere(random.next2()));
        rtcIntersect1(scene_, &context, &rh);
      }
  });
  return count / seconds_since(start);
}

}  // namespace crease::bench
