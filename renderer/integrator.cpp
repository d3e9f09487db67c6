// SPDX-License-Identifier: Apache-2.0
#include "renderer/integrator.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <fmt/format.h>

#include "nodes/error.h"
#include "nodes/image/parallel.h"
#include "renderer/camera_rays.h"
#include "renderer/materials.h"
#include "renderer/sampling.h"
#include "renderer/subsurface.h"

namespace crease::renderer {
namespace {

constexpr float kInfinity = std::numeric_limits<float>::infinity();
constexpr int kRouletteDepth = 3;
constexpr std::size_t kPrefetchTiles = 12;  ///< how far ahead shading records are fetched

/// The channel offsets of the AOVs a sample adds to (−1: not written).
struct Offsets {
  int beauty, albedo, normal, depth, diffuse, specular;
  std::vector<int> lights;
  Offsets(const AovLayout& layout, int light_count)
      : beauty(layout.offset(AovKind::Beauty)),
        albedo(layout.offset(AovKind::Albedo)),
        normal(layout.offset(AovKind::Normal)),
        depth(layout.offset(AovKind::Depth)),
        diffuse(layout.offset(AovKind::Diffuse)),
        specular(layout.offset(AovKind::Specular)) {
    for (int i = 0; i < light_count; ++i) lights.push_back(layout.offset(AovKind::Light, i));
  }
};

void add(float* pixel, int offset, const Rgb& c) {
  if (offset < 0) return;
  for (int k = 0; k < 3; ++k) pixel[offset + k] += c[k];
}

/// One path's contributions, split among the AOVs: after the first scattering event the path's
/// throughput is the sum of a diffuse and a specular part, both scaled alike by later events.
class Path {
 public:
  Path(float* pixel, const Offsets& o) : pixel_(pixel), o_(o) {}
  float* pixel() const { return pixel_; }

  /// Adds radiance `l` arriving at the current vertex with weight already in it (for the first
  /// vertex: `diffuse` and `specular` say how it splits; later they are ignored).
  void add_first(int light, const Rgb& diffuse, const Rgb& specular) {
    const Rgb total = diffuse + specular;
    add(pixel_, o_.beauty, total);
    add(pixel_, o_.diffuse, diffuse);
    add(pixel_, o_.specular, specular);
    if (light >= 0) add(pixel_, o_.lights[std::size_t(light)], total);
  }
  void add_later(int light, const Rgb& l) {
    add_first(light, beta_diffuse_ * l, beta_specular_ * l);
  }
  /// Emission seen directly from the camera: the beauty (and its light) only.
  void add_direct(int light, const Rgb& l) {
    add(pixel_, o_.beauty, l);
    if (light >= 0) add(pixel_, o_.lights[std::size_t(light)], l);
  }

  void start(const Rgb& diffuse, const Rgb& specular) {
    beta_diffuse_ = diffuse;
    beta_specular_ = specular;
  }
  void scale(const Rgb& factor) {
    beta_diffuse_ *= factor;
    beta_specular_ *= factor;
  }
  Rgb beta() const { return beta_diffuse_ + beta_specular_; }

 private:
  float* pixel_;
  const Offsets& o_;
  Rgb beta_diffuse_ = Rgb::Zero(), beta_specular_ = Rgb::Zero();
};

/// Direct light found at a camera ray's hit whose shadow ray is traced later, with those of the
/// tile's other pixels toward the same light (a packet): what it adds to the pixel if nothing is
/// in the way. A first vertex's direct light goes to the pixel's sums alone, not to the path's
/// throughput, so it can wait.
struct DeferredLight {
  Ray shadow;
  float* pixel;
  int light;
  Rgb diffuse, specular;
  /// Preview with light records: where this light's share of the pixel is recorded, and
  /// whether it is already known (replayed from the last render: no shadow ray).
  PrimaryHits::LightRecord* record = nullptr;
  bool known = false;
};

/// A preview pixel's records (PrimaryHits): null when there are none.
struct LightRecords {
  PrimaryHits::LightRecord* records = nullptr;  ///< one per light
  const PrimaryHits* store = nullptr;
  std::optional<ShadingPoint>* shading = nullptr;  ///< the pixel's first shading point
  bool shading_known = false;                      ///< *shading is the last render's, to reuse
  /// Light i's record is the last render's: that render shaded the pixel (where the camera saw
  /// a light instead, it recorded nothing) and the light is unchanged.
  bool reusable(int y, int i) const { return shading_known && store->reusable(y, i); }
};

/// The render's sampler: with one sample a pixel in preview there is nothing to stratify across
/// samples, so the cheaper independent numbers.
Sampler sampler_of(const RenderScene& scene, const RenderOptions& o) {
  return o.preview ? Sampler::independent : o.sampler.value_or(scene.sampler());
}

/// Preview finds direct light by next-event estimation only (weight 1), saving the BSDF ray.
RenderOptions preview_options(RenderOptions o) {
  if (o.preview) o.sampling = LightSampling::LightOnly;
  return o;
}

class Integrator {
 public:
  Integrator(const RenderScene& scene, const AovLayout& layout, const RenderOptions& options)
      : scene_(scene),
        lights_(scene.lights()),
        camera_(scene.camera(), options.frame, options.preview, sampler_of(scene, options)),
        offsets_(layout, scene.lights().count()),
        options_(preview_options(options)),
        max_depth_(
            options.preview ? 1 : (options.max_depth > 0 ? options.max_depth : scene.max_depth())),
        epsilon_(scene.geometry().ray_epsilon()) {}

  const CameraRays& camera() const { return camera_; }
  const EmbreeScene& embree() const { return scene_.geometry().embree(); }

  /// Brings the shading records of samples [begin, end) toward the cache: their triangles, or
  /// (`corners`) the corners those index, which reads the triangles: fetch those first.
  void prefetch(const std::vector<CameraSample>& samples, std::size_t begin, std::size_t end,
                bool corners) const;
  /// Traces one camera sample's path into `pixel`'s sums. The direct light of its first vertex
  /// from lights with coherent shadow rays is appended to `deferred`, for shade_deferred().
  void sample(const CameraSample& camera, float* pixel, std::vector<DeferredLight>& deferred,
              const LightRecords& records = {}) const;
  /// Traces the deferred shadow rays, a packet per light (they come from one tile's pixels), and
  /// adds the light of those that reach it; empties `deferred`.
  void shade_deferred(std::vector<DeferredLight>& deferred) const;

 private:
  /// The shading point of `hit`, seen along -`wo`; `from_walk`: the exit of a subsurface walk
  /// whose last step is -`wo`.
  ShadingPoint shade(const Hit& hit, const Material& material, const Eigen::Vector3f& wo,
                     bool from_walk) const {
    const MeshShading& mesh = scene_.geometry().mesh(hit.mesh);
    const MeshShading::Point point = mesh.evaluate(hit.triangle, hit.barycentric());
    Eigen::Vector3f ng = mesh.triangles()[std::size_t(hit.triangle)].face_normal;
    // After a walk, the ray's direction is its last step, leaving the surface: ng turns to face
    // it, and the exit's BSDF is seen from ng.
    if ((from_walk ? -1.0f : 1.0f) * ng.dot(wo) < 0) ng = -ng;
    return {from_walk ? Bsdf::subsurface_exit(shading_normal(material, point), ng)
                      : Bsdf(material, point, wo, ng, !options_.preview),
            point.position.cast<float>(), ng};
  }

  /// The MIS weight of a BSDF-sampled ray that reached a light whose sampler has `light_pdf`.
  float emission_weight(float bsdf_pdf, float light_pdf) const {
    switch (options_.sampling) {
      case LightSampling::LightOnly:
        return 0;
      case LightSampling::BsdfOnly:
        return 1;
      default:
        return power_heuristic(bsdf_pdf, light_pdf);
    }
  }

  /// Next-event estimation at a vertex: one direction toward every light (a scene has a few;
  /// choosing one of them at random would add its own noise, worst in one-sample previews).
  /// `deferred` is given at the first vertex only.
  void direct_light(const Bsdf& bsdf, const Eigen::Vector3f& p, const Eigen::Vector3f& ng,
                    SampleStream& random, Path& path, std::vector<DeferredLight>* deferred,
                    const LightRecords& records = {}, int y = 0) const;

  const RenderScene& scene_;
  const SceneLights& lights_;
  CameraRays camera_;
  Offsets offsets_;
  RenderOptions options_;
  int max_depth_;
  float epsilon_;
};

void Integrator::direct_light(const Bsdf& bsdf, const Eigen::Vector3f& p, const Eigen::Vector3f& ng,
                              SampleStream& random, Path& path,
                              std::vector<DeferredLight>* deferred, const LightRecords& records,
                              int y) const {
  for (int i = 0; i < lights_.count(); ++i) {
    const Eigen::Vector2f u = random.next2();  // drawn for every light, used or not
    PrimaryHits::LightRecord* record = records.records ? records.records + i : nullptr;
    if (record && records.reusable(y, i)) {
      // The last render's share of this light, added where it was added then.
      if (deferred && lights_.coherent_shadows(i))
        deferred->push_back({{}, path.pixel(), i, record->diffuse, record->specular, record, true});
      else
        path.add_first(i, record->diffuse, record->specular);
      continue;
    }
    if (record) *record = {};  // no light unless it gets through below
    const LightSample ls = lights_.sample(i, p, u);
    if (!(ls.pdf > 0) || (ls.radiance <= 0).all()) continue;
    if (!ls.delta && options_.sampling == LightSampling::BsdfOnly) continue;
    if (ls.wi.dot(ng) <= 0) continue;  // below the geometric surface: no light leaks through
    const Bsdf::Value f = bsdf.eval(ls.wi);
    const float cosine = std::abs(ls.wi.dot(bsdf.frame().n));
    if (((f.diffuse + f.specular) <= 0).all() || cosine <= 0) continue;
    const float t_max = std::isinf(ls.distance) ? kInfinity : ls.distance * (1 - 1e-4f);
    const Ray shadow{p + epsilon_ * ng, ls.wi, 0.0f, t_max};
    const float w = ls.delta || options_.sampling == LightSampling::LightOnly
                        ? 1.0f
                        : power_heuristic(ls.pdf, f.pdf);
    const Rgb l = ls.radiance * (w * cosine / ls.pdf);
    if (deferred && lights_.coherent_shadows(i)) {
      deferred->push_back({shadow, path.pixel(), i, f.diffuse * l, f.specular * l, record});
      continue;
    }
    if (embree().occluded(shadow)) continue;
    if (record) *record = {f.diffuse * l, f.specular * l};
    if (deferred)
      path.add_first(i, f.diffuse * l, f.specular * l);
    else
      path.add_later(i, (f.diffuse + f.specular) * l);
  }
}

void Integrator::prefetch(const std::vector<CameraSample>& samples, std::size_t begin,
                          std::size_t end, bool corners) const {
  for (std::size_t i = begin; i < std::min(end, samples.size()); ++i) {
    const std::optional<Hit>& hit = samples[i].hit;
    if (!hit) continue;
    const MeshShading& mesh = scene_.geometry().mesh(hit->mesh);
    if (corners)
      mesh.prefetch_corners(hit->triangle);
    else
      mesh.prefetch_triangle(hit->triangle);
  }
}

void Integrator::shade_deferred(std::vector<DeferredLight>& deferred) const {
  Ray rays[2 * CameraRays::kTileWidth];
  bool occluded[2 * CameraRays::kTileWidth];
  for (int i = 0; i < lights_.count() && !deferred.empty(); ++i) {
    int n = 0;
    bool any = false;
    for (const DeferredLight& d : deferred) {
      if (d.light != i) continue;
      any = true;
      if (!d.known) rays[n++] = d.shadow;  // one per pixel: at most a tile's
    }
    if (!any) continue;
    if (n > 0) embree().occluded_coherent(rays, occluded, n);
    int k = 0;
    for (const DeferredLight& d : deferred) {
      if (d.light != i) continue;
      if (d.known) {
        Path(d.pixel, offsets_).add_first(i, d.diffuse, d.specular);
      } else if (!occluded[k++]) {
        Path(d.pixel, offsets_).add_first(i, d.diffuse, d.specular);
        if (d.record) *d.record = {d.diffuse, d.specular};
      }
    }
  }
  deferred.clear();
}

void Integrator::sample(const CameraSample& camera, float* pixel,
                        std::vector<DeferredLight>& deferred, const LightRecords& records) const {
  SampleStream random = camera.random;
  // Dimension 0 is the pixel position; each bounce then has its own block of dimensions (a pair
  // per light, the BSDF's lobe, its direction, roulette), so that with the Sobol sampler a
  // bounce's numbers are stratified across the pixel's samples whatever paths did before.
  const int dimensions_per_bounce = lights_.count() + 3;
  Ray ray = camera.ray;
  Path path(pixel, offsets_);
  float bsdf_pdf = 0;  // of the last BSDF sample, for MIS at the light it reaches
  // A subsurface walk's exit, or the camera ray's hit: the next vertex, already found.
  std::optional<Hit> exit;
  for (int depth = 0;; ++depth) {
    std::optional<Hit> hit = depth == 0 ? camera.hit : (exit ? exit : embree().intersect(ray));
    if (!exit) {
      Ray to_light = ray;
      to_light.t_max = hit ? hit->t : kInfinity;
      std::optional<LightHit> light = lights_.hit_area_light(to_light);
      if (!light && !hit) light = lights_.environment(ray.direction);
      if (light) {
        if (depth == 0)
          path.add_direct(light->light, light->radiance);
        else
          path.add_later(light->light, light->radiance * emission_weight(bsdf_pdf, light->pdf));
        break;
      }
    }
    if (!hit || depth >= max_depth_) break;

    const Material& material =
        scene_.materials()[std::size_t(scene_.geometry().material_of(hit->mesh))];
    const bool from_walk = exit.has_value();
    exit.reset();
    const bool recorded = depth == 0 && records.shading;
    std::optional<ShadingPoint> fresh;
    if (!recorded || !records.shading_known) {
      fresh.emplace(shade(*hit, material, -ray.direction, from_walk));
      if (recorded) *records.shading = fresh;
    }
    const ShadingPoint& shading = fresh ? *fresh : **records.shading;
    const Bsdf& bsdf = shading.bsdf;
    const Eigen::Vector3f &p = shading.p, &ng = shading.ng;
    if (depth == 0) {
      if (offsets_.beauty >= 0) pixel[offsets_.beauty + 3] += 1;
      add(pixel, offsets_.albedo, bsdf.albedo());
      if (offsets_.normal >= 0)
        for (int k = 0; k < 3; ++k) pixel[offsets_.normal + k] += bsdf.frame().n[k];
      if (offsets_.depth >= 0) {
        const float z = (p - camera_.origin()).dot(camera_.axis());
        pixel[offsets_.depth] = std::min(pixel[offsets_.depth], z);
      }
    }

    random.set_dimension(1 + depth * dimensions_per_bounce);
    direct_light(bsdf, p, ng, random, path, depth == 0 ? &deferred : nullptr,
                 depth == 0 ? records : LightRecords{}, camera.y);
    if (options_.preview) break;  // direct light by next-event estimation alone: one shadow ray
    // The path's last ray could only find emission at its end: not cast where none can be.
    if (depth + 1 >= max_depth_ && !lights_.emission_on_rays()) break;

    const float u_lobe = random.next();
    const std::optional<Bsdf::Sample> bs = bsdf.sample(u_lobe, random.next2());
    if (!bs) break;
    if (bs->subsurface) {
      const Rgb entry = Rgb::Constant(bs->entry_weight);
      if (depth == 0)
        path.start(entry, Rgb::Zero());
      else
        path.scale(entry);
      Rgb throughput = Rgb::Ones();
      Eigen::Vector3f direction = bs->wi;
      // A walk takes as many numbers as it has steps: independent ones, so that the bounce's
      // roulette keeps its dimension.
      SampleStream walk = random.independent();
      exit = subsurface_walk(scene_.geometry().embree(), p - epsilon_ * ng, direction,
                             material.mean_free_path.inverse(),
                             single_scattering_albedo(bsdf.albedo()), walk, throughput);
      if (!exit) break;
      path.scale(throughput);
      ray = {p, direction, 0.0f, kInfinity};
    } else {
      if (bs->wi.dot(ng) <= 0) break;
      const float cosine = std::abs(bs->wi.dot(bsdf.frame().n));
      const Rgb weight_diffuse = bs->value.diffuse * (cosine / bs->value.pdf);
      const Rgb weight_specular = bs->value.specular * (cosine / bs->value.pdf);
      if (depth == 0)
        path.start(weight_diffuse, weight_specular);
      else
        path.scale(weight_diffuse + weight_specular);
      bsdf_pdf = bs->value.pdf;
      ray = {p + epsilon_ * ng, bs->wi, 0.0f, kInfinity};
    }
    if (depth + 1 >= kRouletteDepth) {
      const float survive = std::min(0.95f, path.beta().maxCoeff());
      if (!(random.next() < survive)) break;
      path.scale(Rgb::Constant(1 / survive));
    }
  }
}

}  // namespace

RenderStats render(const RenderScene& scene, const AovLayout& layout, const RenderOptions& options,
                   const Rect& region, const ImageView& out,
                   const std::function<void(int done, int total)>& on_pass) {
  require_covers(out, region, "render", "output");
  if (out.channels() != layout.channels())
    throw_processing(fmt::format("render: the output has {} channels; the AOVs need {}",
                                 out.channels(), layout.channels()));
  const int samples =
      options.preview ? 1 : (options.samples > 0 ? options.samples : scene.samples());
  const Integrator integrator(scene, layout, options);
  const int depth = layout.offset(AovKind::Depth), normal = layout.offset(AovKind::Normal);
  const int beauty = layout.offset(AovKind::Beauty);
  const int channels = layout.channels();
  const Adaptive adaptive = options.adaptive.value_or(scene.adaptive());
  const bool adapt = !options.preview && adaptive.threshold > 0 && beauty >= 0;
  const int min_samples = std::max(1, adaptive.min_samples);
  // Per pixel of the region, row by row: converged (left out of later passes), and the running
  // sums of its samples' luminance and its square, for the error estimate.
  const std::size_t area = std::size_t(region.area());
  std::vector<std::uint8_t> done(adapt ? area : 0, 0);
  std::vector<double> sum_y(adapt ? area : 0, 0.0), sum_y2(adapt ? area : 0, 0.0);
  const PixelMask skip{adapt ? done.data() : nullptr, region};
  PrimaryHits* const store = options.primary_hits;
  const bool stored =
      store && store->prepare({scene.shared_geometry(), scene.camera(), options.frame,
                               sampler_of(scene, options), options.preview, region, samples});
  // Preview: each pixel's light by light and its first shading point, kept in the store.
  const int light_count = scene.lights().count();
  const bool light_records =
      stored && options.preview && store->prepare_lights(scene.lights().all(), scene.materials());
  std::atomic<long long> traced{0}, reused{0};
  const auto index = [&](int x, int y) {
    return std::size_t(y - region.y0) * std::size_t(region.width()) + std::size_t(x - region.x0);
  };
  // Sums become means by the pixel's count (Z is a minimum; N is made unit again).
  const auto finish = [&](float* p, int n) {
    if (n > 1)
      for (int c = 0; c < channels; ++c)
        if (c != depth) p[c] /= float(n);
    if (normal >= 0) {
      Eigen::Map<Eigen::Vector3f> v(p + normal);
      if (v.norm() > 0) v.normalize();
    }
  };
  for (int s = 0; s < samples; ++s) {
    // The work is split in pairs of rows counted from the region's top, so every pair (but a
    // last single row) fills whole 4 × 2 packets whatever the thread count.
    const Rect pairs{region.x0, 0, region.x1, (region.height() + 1) / 2};
    parallel_rows(pairs, [&](int p0, int p1) {
      const DenormalsFlushed flushed;
      // Two rows' camera rays are traced before any is shaded, as packets of 4 × 2 pixels;
      // their hits' shading records are then fetched ahead of their shading, so the misses
      // overlap (a shading point is otherwise one cache miss after another, which cost as much
      // as the ray casts themselves).
      std::vector<CameraSample> tiles;
      tiles.reserve(2 * std::size_t(region.width()));
      std::vector<DeferredLight> deferred;
      constexpr std::size_t kTile = 2 * CameraRays::kTileWidth;
      for (int y = region.y0 + 2 * p0; y < std::min(region.y1, region.y0 + 2 * p1); y += 2) {
        const Rect rows{region.x0, y, region.x1, std::min(y + 2, region.y1)};
        const std::optional<Hit>* hits[2] = {nullptr, nullptr};
        if (stored)
          for (int r = rows.y0; r < rows.y1; ++r) hits[r - rows.y0] = store->row(s, r);
        if (stored && hits[0] && (rows.height() == 1 || hits[1])) {
          integrator.camera().reuse(hits, s, rows, tiles, skip);
          reused += (long long)tiles.size();
        } else if (stored) {
          // Every pixel traced while storing, converged or not: a later render may need them.
          integrator.camera().trace(integrator.embree(), s, rows, tiles);
          for (const CameraSample& c : tiles) store->fill(s, c.y)[c.x - region.x0] = c.hit;
          for (int r = rows.y0; r < rows.y1; ++r) store->stored(s, r);
          if (adapt)
            tiles.erase(std::remove_if(tiles.begin(), tiles.end(),
                                       [&](const CameraSample& c) { return skip(c.x, c.y); }),
                        tiles.end());
        } else {
          integrator.camera().trace(integrator.embree(), s, rows, tiles, skip);
        }
        traced += (long long)tiles.size();
        // A window ahead of the tile being shaded, triangles twice as far as corners: fetched
        // for two rows at once, the records were evicted again by the sky's incoherent shadow
        // rays before their turn (measured: preview 176.3 → 173.6 ms on one core).
        // Rows whose shading points are kept read no shading records.
        const bool fetch = !light_records || !store->shading_reusable(rows.y0) ||
                           !store->shading_reusable(rows.y1 - 1);
        constexpr std::size_t kAhead = kPrefetchTiles * kTile;
        if (fetch) {
          integrator.prefetch(tiles, 0, 2 * kAhead, false);
          integrator.prefetch(tiles, 0, kAhead, true);
        }
        for (std::size_t t = 0; t < tiles.size(); t += kTile) {
          const std::size_t end = std::min(tiles.size(), t + kTile);
          if (fetch) {
            integrator.prefetch(tiles, t + 2 * kAhead, end + 2 * kAhead, false);
            integrator.prefetch(tiles, t + kAhead, end + kAhead, true);
          }
          for (std::size_t k = t; k < end; ++k) {
            float* p = out.pixel(tiles[k].x, tiles[k].y);
            if (s == 0) {  // the sums start here: no separate pass over the image
              for (int c = 0; c < channels; ++c) p[c] = 0;
              if (depth >= 0) p[depth] = kInfinity;
            }
            LightRecords records;
            if (light_records) {
              const std::size_t x = std::size_t(tiles[k].x - region.x0);
              records.records = store->light_row(tiles[k].y) + x * std::size_t(light_count);
              records.store = store;
              records.shading = store->shading_row(tiles[k].y) + x;
              records.shading_known =
                  records.shading->has_value() && store->shading_reusable(tiles[k].y);
              // A point kept from an older render is not known to be this one's.
              if (!records.shading_known) records.shading->reset();
            }
            integrator.sample(tiles[k], p, deferred, records);
          }
          integrator.shade_deferred(deferred);
          for (std::size_t k = t; k < end; ++k) {
            float* p = out.pixel(tiles[k].x, tiles[k].y);
            if (adapt) {
              // This sample's luminance: the change of the pixel's sum (its deferred light is in).
              const std::size_t i = index(tiles[k].x, tiles[k].y);
              const double total = luminance(Rgb(p[beauty], p[beauty + 1], p[beauty + 2]));
              const double y_sample = total - sum_y[i];
              sum_y[i] = total;
              sum_y2[i] += y_sample * y_sample;
              const int n = s + 1;
              if (n >= std::max(2, min_samples) && n < samples) {
                const double mean = total / n;
                const double variance = std::max(0.0, sum_y2[i] / n - mean * mean) * n / (n - 1);
                if (std::sqrt(variance / n) <= adaptive.threshold * std::sqrt(mean + 1e-4)) {
                  done[i] = 1;
                  finish(p, n);
                  continue;
                }
              }
            }
            if (s + 1 == samples) finish(p, samples);
          }
        }
        if (light_records)
          for (int r = rows.y0; r < rows.y1; ++r) store->lights_recorded(r);
      }
    });
    if (on_pass) on_pass(s + 1, samples);
  }
  return {traced.load(), reused.load()};
}

}  // namespace crease::renderer
