// SPDX-License-Identifier: Apache-2.0
#include "nodes/shape_from_shading.h"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <type_traits>

#include <fmt/format.h>

#include "nodes/float8.h"
#include "nodes/gradient_rows.h"
#include "nodes/light_direction.h"

namespace crease {
namespace {

bool finite(float v) {
  return std::abs(v) <= std::numeric_limits<float>::max();
}

// The formula's constants, in the form the row loops use.
struct Formula {
  float imin, inverse_range, saturation;
  float sx, sy, sz;  // S
  // The tilt direction of flat pixels: the view's, off the light (unit). When the light is
  // frontal there is none: any unit vector stands in, and only flat pixels facing S (C = 1) are
  // valid. flat_c_min is the C from which a flat pixel is valid: −∞, or 1 without a prior.
  float px, py, pz;
  float flat_c_min;
  // flat_gradient on |G|·(Imax − Imin), squared: the loops work on the unscaled gradient.
  float flat_squared;
};

// Channel 0 of the gradient's rows: the intensity divided by the albedo, or Imin where the pixel
// carries no subject (masked out, not finite, albedo not positive). Channel 1: 1 where the pixel
// gets a normal, also not in shadow (I/albedo ≤ Imin) or clipped (I ≥ saturation); else 0.
// Strides in floats; kPacked: all are 1, which makes the loads vector loads.
template <bool kMask, bool kAlbedo, bool kPacked>
void shade_row(const Formula& formula, const float* intensity, std::ptrdiff_t intensity_stride,
               const float* mask, std::ptrdiff_t mask_stride, const float* albedo,
               std::ptrdiff_t albedo_stride, int width, float* shading, float* lit) {
  const Formula f = formula;  // a copy, which the stores cannot alias: held in registers
  const std::ptrdiff_t is = kPacked ? 1 : intensity_stride, ms = kPacked ? 1 : mask_stride,
                       as = kPacked ? 1 : albedo_stride;
  for (int x = 0; x < width; ++x) {
    const float i = intensity[x * is];
    const float a = kAlbedo ? albedo[x * as] : 1.0f;
    const float s = kAlbedo ? i / a : i;
    const bool inside = !kMask || mask[x * ms] > 0.5f;
    const bool usable = inside & finite(i) & (a > 0) & finite(s);
    shading[x] = usable ? s : f.imin;
    lit[x] = usable & (i < f.saturation) & (s > f.imin) ? 1.0f : 0.0f;
  }
}

// The normals of a row's pixels [0, width), stored as RGBA pixels `stride` floats apart. Eight
// pixels at a time, every value computed for every pixel and the invalid ones selected away: no
// branches. The four outputs are interleaved in registers (GCC's vectoriser neither fuses this
// with the arithmetic nor interleaves in fewer than sixteen cross-lane shuffles). The inputs are
// read in whole vectors, up to seven floats past `width`: GradientRows' rows are that long (see
// its header); those lanes are computed and not stored.
void normal_pixels(const Formula& f, const float* shading, const float* lit, const float* gx,
                   const float* gy, int width, float* out, std::ptrdiff_t stride) {
  using namespace simd;
  const Float8 imin = broadcast(f.imin), inverse_range = broadcast(f.inverse_range);
  const Float8 sx = broadcast(f.sx), sy = broadcast(f.sy), sz = broadcast(f.sz);
  const Float8 px = broadcast(f.px), py = broadcast(f.py), pz = broadcast(f.pz);
  const Float8 flat_c_min = broadcast(f.flat_c_min), flat_squared = broadcast(f.flat_squared);
  const Float8 one = broadcast(1.0f), zero = broadcast(0.0f);
  for (int x = 0; x < width; x += 8) {
    const Float8 unclamped = (load(shading + x) - imin) * inverse_range;
    const Float8 c = min(unclamped, one);
    // The tilt t = −G·(Imax − Imin) = (∇I·S) S − ∇I, ∇I = (gx, gy, 0); or, where the image is
    // flat, the prior. One square root gives both the sine and t's normalisation:
    // N = C·S + sqrt((1 − C²) / |t|²)·t. (C = 1 gives N = S exactly.)
    const Float8 ix = load(gx + x), iy = load(gy + x);
    const Float8 along = ix * sx + iy * sy;
    const Float8 ox = along * sx - ix, oy = along * sy - iy, oz = along * sz;
    const Float8 length_squared = ox * ox + oy * oy + oz * oz;
    const Mask8 tilted = length_squared > flat_squared;
    const Float8 tx = select(tilted, ox, px), ty = select(tilted, oy, py),
                 tz = select(tilted, oz, pz);
    const Float8 scale = simd::sqrt((one - c * c) / select(tilted, length_squared, one));
    const Mask8 ok = (load(lit + x) > zero) & (tilted | (unclamped >= flat_c_min));
    Float8 pixels[4];
    interleave4(select(ok, c * sx + scale * tx, zero), select(ok, c * sy + scale * ty, zero),
                select(ok, c * sz + scale * tz, zero), select(ok, one, zero), pixels);
    if (stride == 4 && x + 8 <= width) {
      for (int k = 0; k < 4; ++k) store(out + 4 * x + 8 * k, pixels[k]);
    } else {
      float values[32];
      std::memcpy(values, pixels, sizeof values);
      for (int i = 0; i < std::min(8, width - x); ++i)
        std::memcpy(out + std::ptrdiff_t(x + i) * stride, values + 4 * i, 4 * sizeof(float));
    }
  }
}

}  // namespace

int shape_from_shading_footprint(const ShapeFromShadingOptions& options) {
  return image_gradient_footprint(options.gradient);
}

void shape_from_shading(const ImageView& normals, const ConstImageView& intensity,
                        const ConstImageView& mask, const Rect& region,
                        const ShapeFromShadingOptions& options) {
  const Eigen::Vector3f s = unit_light(options.light, "shape_from_shading light");
  if (!(s.z() > 0))
    throw_bad_input(fmt::format(
        "shape_from_shading light: ({}, {}, {}) is behind the subject (z ≤ 0); a single-light "
        "photo needs the light on the camera's side",
        s.x(), s.y(), s.z()));
  if (!std::isfinite(options.imin) || !std::isfinite(options.imax) ||
      !(options.imax > options.imin))
    throw_bad_input(fmt::format("shape_from_shading: Imax ({}) must exceed Imin ({})", options.imax,
                                options.imin));
  if (!(options.gradient.sigma >= 0) || !std::isfinite(options.gradient.sigma))
    throw_bad_input(
        "shape_from_shading: the gradient's Gaussian sigma must be a finite number ≥ 0");
  require_covers(normals, region, "shape_from_shading", "normals");
  require_covers(intensity, region, "shape_from_shading", "intensity");
  if (normals.channels() < 4)
    throw_processing("shape_from_shading: the normal map needs four channels");
  if (region.empty()) return;

  // Everything the gradient reads, within the intensity's bounds (where it is clamped).
  const Rect read =
      intersect(region.padded(shape_from_shading_footprint(options)), intensity.bounds());
  const ConstImageView& albedo = options.albedo;
  if (!mask.empty()) require_covers(mask, read, "shape_from_shading", "mask");
  if (!albedo.empty()) require_covers(albedo, read, "shape_from_shading", "albedo");

  Formula f{};
  f.imin = options.imin;
  const float range = options.imax - options.imin;
  f.inverse_range = 1.0f / range;
  f.saturation = options.saturation;
  f.sx = s.x(), f.sy = s.y(), f.sz = s.z();
  const Eigen::Vector3f toward_view = Eigen::Vector3f(0, 0, 1) - s.z() * s;
  const bool has_prior = toward_view.norm() > 1e-6f;
  const Eigen::Vector3f prior =
      has_prior ? Eigen::Vector3f(toward_view.normalized()) : Eigen::Vector3f(1, 0, 0);
  f.flat_c_min = has_prior ? -std::numeric_limits<float>::infinity() : 1.0f;
  f.px = prior.x(), f.py = prior.y(), f.pz = prior.z();
  const double flat = double(options.flat_gradient) * range;
  f.flat_squared = options.flat_gradient > 0 ? float(flat * flat) : options.flat_gradient;

  // Strides in floats: a float view's strides are whole floats.
  const auto stride = [](const ConstImageView& v) {
    return v.pixel_stride() / std::ptrdiff_t(sizeof(float));
  };
  const std::ptrdiff_t out_stride = stride(normals);
  stream_gradient(
      options.gradient, intensity.bounds(), region, 2,
      [&](int y, int x0, int x1, float* const* rows) {
        const float* i = intensity.pixel(x0, y);
        const float* m = mask.empty() ? nullptr : mask.pixel(x0, y);
        const float* a = albedo.empty() ? nullptr : albedo.pixel(x0, y);
        const std::ptrdiff_t is = stride(intensity), ms = m ? stride(mask) : 1,
                             as = a ? stride(albedo) : 1;
        const auto run = [&](auto with_mask, auto with_albedo) {
          if (is == 1 && ms == 1 && as == 1)
            shade_row<with_mask(), with_albedo(), true>(f, i, is, m, ms, a, as, x1 - x0, rows[0],
                                                        rows[1]);
          else
            shade_row<with_mask(), with_albedo(), false>(f, i, is, m, ms, a, as, x1 - x0, rows[0],
                                                         rows[1]);
        };
        using Yes = std::true_type;
        using No = std::false_type;
        if (m && a)
          run(Yes{}, Yes{});
        else if (m)
          run(Yes{}, No{});
        else if (a)
          run(No{}, Yes{});
        else
          run(No{}, No{});
      },
      [&](const GradientRow& row) {
        normal_pixels(f, row.channels[0], row.channels[1], row.gx, row.gy, row.x1 - row.x0,
                      normals.pixel(row.x0, row.y), out_stride);
      });
}

}  // namespace crease
