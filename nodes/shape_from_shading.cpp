// SPDX-License-Identifier: Apache-2.0
#include "nodes/shape_from_shading.h"

#include <cmath>

#include <fmt/format.h>

#include "nodes/image.h"
#include "nodes/light_direction.h"
#include "nodes/parallel.h"

namespace crease {
namespace {

struct Sample {
  float shading = 0;  ///< I / albedo
  bool usable = false;
};

// The photo's intensity divided by the albedo, and whether the pixel carries the subject at all
// (inside the mask, finite, positive albedo). Shadow and clipping are judged later: they are data
// for the gradient, only not for C.
Sample sample(const ConstImageView& intensity, const ConstImageView& mask,
              const ConstImageView& albedo, int x, int y) {
  const float i = intensity.pixel(x, y)[0];
  const float a = albedo.empty() ? 1.0f : albedo.pixel(x, y)[0];
  const bool inside = mask.empty() || mask.pixel(x, y)[0] > 0.5f;
  const float s = i / a;
  return {s, inside && std::isfinite(i) && a > 0 && std::isfinite(s)};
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
  require_covers(normals, region, "shape_from_shading", "normals");
  require_covers(intensity, region, "shape_from_shading", "intensity");
  if (normals.channels() < 4)
    throw_processing("shape_from_shading: the normal map needs four channels");
  if (region.empty()) return;

  // Everything the gradient reads, within the intensity's bounds (where it is clamped).
  const Rect read =
      intersect(region.padded(shape_from_shading_footprint(options)), intensity.bounds());
  if (!mask.empty()) require_covers(mask, read, "shape_from_shading", "mask");
  if (!options.albedo.empty()) require_covers(options.albedo, read, "shape_from_shading", "albedo");

  Image shading(read, 1);
  parallel_rows(read, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = read.x0; x < read.x1; ++x) {
        const Sample p = sample(intensity, mask, options.albedo, x, y);
        shading.at(x, y, 0) = p.usable ? p.shading : options.imin;
      }
  });
  Image gradient(region, 2);
  image_gradient(gradient, shading, region, options.gradient);

  const float range = options.imax - options.imin;
  // The cone's point nearest the view, for flat pixels; zero when the light is frontal.
  const Eigen::Vector3f toward_view = Eigen::Vector3f(0, 0, 1) - s.z() * s;
  const float toward_view_norm = toward_view.norm();
  const Eigen::Vector3f prior = toward_view_norm > 1e-6f
                                    ? Eigen::Vector3f(toward_view / toward_view_norm)
                                    : Eigen::Vector3f::Zero();

  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        float* out = normals.pixel(x, y);
        out[0] = out[1] = out[2] = out[3] = 0.0f;
        const Sample p = sample(intensity, mask, options.albedo, x, y);
        if (!p.usable || !(intensity.pixel(x, y)[0] < options.saturation) ||
            !(p.shading > options.imin))
          continue;
        const float c = std::min((p.shading - options.imin) / range, 1.0f);
        Eigen::Vector3f n = s;
        if (c < 1.0f) {
          const float* g = gradient.pixel(x, y);
          const Eigen::Vector3f grad(g[0] / range, g[1] / range, 0.0f);
          const Eigen::Vector3f off_light = grad - grad.dot(s) * s;
          const float length = off_light.norm();
          const float sine = std::sqrt(1.0f - c * c);
          if (length > options.flat_gradient)
            n = c * s - (sine / length) * off_light;
          else if (toward_view_norm > 1e-6f)
            n = c * s + sine * prior;
          else
            continue;
          n.normalize();
        }
        out[0] = n.x();
        out[1] = n.y();
        out[2] = n.z();
        out[3] = 1.0f;
      }
  });
}

}  // namespace crease
