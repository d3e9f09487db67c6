// SPDX-License-Identifier: Apache-2.0
#include "nodes/detail/apply_detail.h"

#include <cmath>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "nodes/image/parallel.h"

namespace crease {

namespace {

constexpr const char* kOp = "apply_detail";
// Below this |n0 × n1| the axis is undefined at float precision (cross products of unit vectors
// carry ~1e-7 of rounding).
constexpr float kParallel = 1e-6f;

float unit_clamp(float v) {
  return v > 0 ? (v < 1 ? v : 1.0f) : 0.0f;  // NaN gives 0
}

float alpha(const ConstImageView& view, const float* p) {
  return view.channels() < 4 ? 1.0f : p[3];
}

Eigen::Vector3f rgb(const float* p) {
  return {p[0], p[1], p[2]};
}

/// An axis perpendicular to `n`: n × e, e the axis of n's smallest component.
Eigen::Vector3f perpendicular(const Eigen::Vector3f& n) {
  Eigen::Index smallest = 0;
  n.cwiseAbs().minCoeff(&smallest);
  return n.cross(Eigen::Vector3f::Unit(smallest)).normalized();
}

/// R(n0 → n1)^w v, Rodrigues' formula; n0, n1 unit.
Eigen::Vector3f rotate(const Eigen::Vector3f& n0, const Eigen::Vector3f& n1, float w,
                       const Eigen::Vector3f& v) {
  const Eigen::Vector3f cross = n0.cross(n1);
  const float sine = cross.norm(), cosine = n0.dot(n1);
  Eigen::Vector3f axis;
  if (sine > kParallel)
    axis = cross / sine;
  else if (cosine > 0)
    return v;
  else
    axis = perpendicular(n0);
  float c = 0, s = 0;
  if (w == 1) {
    // The detail as measured (the common case): cos θ and sin θ are at hand, no trigonometry.
    const float length = std::sqrt(sine * sine + cosine * cosine);
    c = cosine / length;
    s = sine / length;
  } else {
    const float phi = w * std::atan2(sine, cosine);
    c = std::cos(phi);
    s = std::sin(phi);
  }
  return v * c + axis.cross(v) * s + axis * (axis.dot(v) * (1 - c));
}

}  // namespace

Eigen::Vector3f detail_normal(const Eigen::Vector3f& n_base, const Eigen::Vector3f& n_neutral,
                              const Eigen::Vector3f& d, float w, DetailMode mode) {
  Eigen::Vector3f result = Eigen::Vector3f::Zero();
  if (mode == DetailMode::Add) {
    result = n_base + w * d;
  } else if (w == 0) {
    result = n_base;
  } else {
    const Eigen::Vector3f expression = n_neutral + d;
    // No expression direction (D = −N_neutral) or no neutral: nothing to rotate by.
    result = expression.squaredNorm() > 0 && n_neutral.squaredNorm() > 0
                 ? rotate(n_neutral, expression.normalized(), w, n_base)
                 : n_base;
  }
  const float length = result.norm();
  if (!(length > 0) || !std::isfinite(length)) return Eigen::Vector3f::Zero();
  return result / length;
}

void apply_detail(const ImageView& dst, const ConstImageView& base, const ConstImageView& detail,
                  const ConstImageView& neutral, const Rect& region,
                  const ApplyDetailOptions& options) {
  require_covers(dst, region, kOp, "destination");
  require_covers(base, region, kOp, "base");
  require_covers(detail, region, kOp, "detail");
  if (!neutral.empty()) require_covers(neutral, region, kOp, "neutral");
  if (dst.channels() < 4)
    throw_processing(fmt::format("{}: the destination needs 4 channels", kOp));
  if (base.channels() < 3 || detail.channels() < 3 || (!neutral.empty() && neutral.channels() < 3))
    throw_processing(fmt::format("{}: normal and difference maps need 3 channels (xyz)", kOp));
  if (!std::isfinite(options.strength))
    throw_bad_input(
        fmt::format("{}: the strength {} is not a finite number", kOp, options.strength));

  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        const float* b = base.pixel(x, y);
        const float* d = detail.pixel(x, y);
        const float a = alpha(base, b);
        const Eigen::Vector3f n_base = rgb(b).normalized();  // zero stays zero
        float w = options.strength * unit_clamp(alpha(detail, d));
        Eigen::Vector3f n0 = n_base;
        if (!neutral.empty()) {
          const float* n = neutral.pixel(x, y);
          w *= unit_clamp(alpha(neutral, n));
          n0 = rgb(n).normalized();
        }

        const Eigen::Vector3f result = detail_normal(n_base, n0, rgb(d), w, options.mode);
        float* out = dst.pixel(x, y);
        const bool valid = a > 0 && result.squaredNorm() > 0;
        for (int c = 0; c < 3; ++c) out[c] = valid ? result[c] : 0.0f;
        out[3] = valid ? a : 0.0f;
      }
  });
}

}  // namespace crease
