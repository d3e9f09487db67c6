// SPDX-License-Identifier: Apache-2.0
#include "io/colour_program.h"

#include <algorithm>
#include <cmath>

#include "io/colour_processor.h"
#include "nodes/error.h"

namespace OCIO = OCIO_NAMESPACE;

namespace crease {

namespace {

using Kind = ColourStep::Kind;

bool inverse_direction(const OCIO::Transform& t) {
  return t.getDirection() == OCIO::TRANSFORM_DIR_INVERSE;
}

/// The 3 × 4 matrix of out = M⁻¹ · (x − offset), from M and offset as a 3 × 4 matrix; false
/// when M is singular.
bool invert(std::array<double, 12>& m) {
  const auto a = [&](int r, int c) { return m[std::size_t(r * 4 + c)]; };
  const double det = a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) -
                     a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
                     a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
  if (!std::isfinite(det) || det == 0) return false;
  std::array<double, 12> inv{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      // The cofactor of (c, r), as the adjugate's (r, c).
      const int r0 = (c + 1) % 3, r1 = (c + 2) % 3, c0 = (r + 1) % 3, c1 = (r + 2) % 3;
      inv[std::size_t(r * 4 + c)] = (a(r0, c0) * a(r1, c1) - a(r0, c1) * a(r1, c0)) / det;
    }
  for (int r = 0; r < 3; ++r)
    inv[std::size_t(r * 4 + 3)] =
        -(inv[std::size_t(r * 4)] * a(0, 3) + inv[std::size_t(r * 4 + 1)] * a(1, 3) +
          inv[std::size_t(r * 4 + 2)] * a(2, 3));
  m = inv;
  return true;
}

/// b after a, both 3 × 4.
std::array<double, 12> compose(const std::array<double, 12>& a, const std::array<double, 12>& b) {
  std::array<double, 12> m{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      double v = c == 3 ? b[std::size_t(r * 4 + 3)] : 0.0;
      for (int k = 0; k < 3; ++k) v += b[std::size_t(r * 4 + k)] * a[std::size_t(k * 4 + c)];
      m[std::size_t(r * 4 + c)] = v;
    }
  }
  return m;
}

std::optional<ColourStep> matrix_step(const OCIO::MatrixTransform& t) {
  double m44[16], offset[4];
  t.getMatrix(m44);
  t.getOffset(offset);
  // Alpha must pass through untouched: RGB may not read it, and it may not read RGB.
  for (int r = 0; r < 3; ++r)
    if (m44[r * 4 + 3] != 0.0) return std::nullopt;
  ColourStep s;
  s.kind = Kind::matrix;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) s.matrix[std::size_t(r * 4 + c)] = m44[r * 4 + c];
    s.matrix[std::size_t(r * 4 + 3)] = offset[r];
  }
  if (inverse_direction(t) && !invert(s.matrix)) return std::nullopt;
  return s;
}

ColourStep range_step(const OCIO::RangeTransform& t) {
  const bool inverse = inverse_direction(t);
  const bool has_min = t.hasMinInValue() && t.hasMinOutValue();
  const bool has_max = t.hasMaxInValue() && t.hasMaxOutValue();
  double min_in = t.getMinInValue(), min_out = t.getMinOutValue();
  double max_in = t.getMaxInValue(), max_out = t.getMaxOutValue();
  if (inverse) {
    std::swap(min_in, min_out);
    std::swap(max_in, max_out);
  }
  ColourStep s;
  s.kind = Kind::clamp;
  if (has_min && has_max) {
    s.scale = (max_out - min_out) / (max_in - min_in);
    s.offset = min_out - s.scale * min_in;
  } else if (has_min) {
    s.offset = min_out - min_in;
  } else if (has_max) {
    s.offset = max_out - max_in;
  }
  if (t.getStyle() == OCIO::RANGE_CLAMP) {
    if (has_min) s.lo = min_out;
    if (has_max) s.hi = max_out;
  }
  return s;
}

std::optional<ColourStep> exponent_step(const OCIO::ExponentTransform& t) {
  double v[4];
  t.getValue(v);
  ColourStep s;
  s.kind = Kind::power;
  for (int c = 0; c < 3; ++c) s.gamma[std::size_t(c)] = inverse_direction(t) ? 1.0 / v[c] : v[c];
  switch (t.getNegativeStyle()) {
    case OCIO::NEGATIVE_CLAMP:
      s.negative = ColourStep::Negative::clamp;
      break;
    case OCIO::NEGATIVE_MIRROR:
      s.negative = ColourStep::Negative::mirror;
      break;
    case OCIO::NEGATIVE_PASS_THRU:
      s.negative = ColourStep::Negative::pass;
      break;
    default:
      return std::nullopt;
  }
  return s;
}

std::optional<ColourStep> mon_curve_step(const OCIO::ExponentWithLinearTransform& t) {
  double gamma[4], offset[4];
  t.getGamma(gamma);
  t.getOffset(offset);
  ColourStep s;
  s.kind = inverse_direction(t) ? Kind::mon_curve_to_encoded : Kind::mon_curve_to_linear;
  for (int c = 0; c < 3; ++c) {
    s.gamma[std::size_t(c)] = gamma[c];
    s.curve_offset[std::size_t(c)] = offset[c];
  }
  switch (t.getNegativeStyle()) {
    case OCIO::NEGATIVE_LINEAR:
      s.negative = ColourStep::Negative::linear;
      break;
    case OCIO::NEGATIVE_MIRROR:
      s.negative = ColourStep::Negative::mirror;
      break;
    default:
      return std::nullopt;
  }
  return s;
}

std::optional<ColourStep> fixed_function_step(const OCIO::FixedFunctionTransform& t) {
  if (inverse_direction(t)) return std::nullopt;
  ColourStep s;
  switch (t.getStyle()) {
    case OCIO::FIXED_FUNCTION_ACES_GLOW_10:
      s.kind = Kind::aces_glow_10;
      break;
    case OCIO::FIXED_FUNCTION_ACES_RED_MOD_10:
      s.kind = Kind::aces_red_mod_10;
      break;
    case OCIO::FIXED_FUNCTION_ACES_DARK_TO_DIM_10:
      s.kind = Kind::aces_dark_to_dim_10;
      break;
    default:
      return std::nullopt;
  }
  return s;
}

/// A step written in closed form, or nothing when `t` has none here.
std::optional<ColourStep> closed_form(const OCIO::ConstTransformRcPtr& t) {
  if (auto m = std::dynamic_pointer_cast<const OCIO::MatrixTransform>(t)) return matrix_step(*m);
  if (auto r = std::dynamic_pointer_cast<const OCIO::RangeTransform>(t)) return range_step(*r);
  if (auto l = std::dynamic_pointer_cast<const OCIO::LogTransform>(t)) {
    ColourStep s;
    s.kind = inverse_direction(*l) ? Kind::exp : Kind::log;
    s.base = l->getBase();
    return s;
  }
  if (auto e = std::dynamic_pointer_cast<const OCIO::ExponentTransform>(t))
    return exponent_step(*e);
  if (auto e = std::dynamic_pointer_cast<const OCIO::ExponentWithLinearTransform>(t))
    return mon_curve_step(*e);
  if (auto f = std::dynamic_pointer_cast<const OCIO::FixedFunctionTransform>(t))
    return fixed_function_step(*f);
  return std::nullopt;
}

/// True for an operation that OCIO applies to each channel on its own.
bool per_channel(const OCIO::ConstTransformRcPtr& t) {
  if (std::dynamic_pointer_cast<const OCIO::GradingRGBCurveTransform>(t) ||
      std::dynamic_pointer_cast<const OCIO::LogAffineTransform>(t) ||
      std::dynamic_pointer_cast<const OCIO::LogCameraTransform>(t))
    return true;
  if (auto lut = std::dynamic_pointer_cast<const OCIO::Lut1DTransform>(t))
    return lut->getHueAdjust() == OCIO::HUE_NONE;
  return false;
}

OCIO::ConstCPUProcessorRcPtr cpu_of(const ColourConfig& config,
                                    const OCIO::ConstGroupTransformRcPtr& group, int begin,
                                    int end) {
  OCIO::GroupTransformRcPtr part = OCIO::GroupTransform::Create();
  for (int i = begin; i < end; ++i)
    part->appendTransform(group->getTransform(i)->createEditableCopy());
  return config.impl().config->getProcessor(part)->getDefaultCPUProcessor();
}

/// The smallest and largest value any channel takes after `group`'s transforms [0, end) over a
/// lattice of working-space colours within ±limit: 0 and ±2^k, k from −24 to log2(limit).
std::pair<double, double> input_range(const ColourConfig& config,
                                      const OCIO::ConstGroupTransformRcPtr& group, int end,
                                      double limit) {
  std::vector<float> axis{0.0f};
  for (int k = -24; std::ldexp(1.0, k) <= limit; ++k) {
    axis.push_back(float(std::ldexp(1.0, k)));
    axis.push_back(-float(std::ldexp(1.0, k)));
  }
  axis.push_back(float(limit));
  axis.push_back(-float(limit));
  std::vector<float> rgb;
  rgb.reserve(axis.size() * axis.size() * axis.size() * 3);
  for (float r : axis)
    for (float g : axis)
      for (float b : axis) rgb.insert(rgb.end(), {r, g, b});
  const long n = long(rgb.size() / 3);
  OCIO::PackedImageDesc image(rgb.data(), n, 1, 3);
  cpu_of(config, group, 0, end)->apply(image);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (float v : rgb)
    if (std::isfinite(v)) {
      lo = std::min(lo, double(v));
      hi = std::max(hi, double(v));
    }
  if (!(lo < hi)) return {0.0, 1.0};
  return {lo, hi};
}

ColourStep table_step(const ColourConfig& config, const OCIO::ConstGroupTransformRcPtr& group,
                      int begin, int end, double limit) {
  ColourStep s;
  s.kind = Kind::table;
  s.count = kColourTableSize;
  std::tie(s.x0, s.x1) = input_range(config, group, begin, limit);
  std::vector<float> rgb(std::size_t(s.count) * 3);
  for (int i = 0; i < s.count; ++i) {
    const float x = float(s.x0 + (s.x1 - s.x0) * double(i) / double(s.count - 1));
    rgb[std::size_t(i) * 3] = rgb[std::size_t(i) * 3 + 1] = rgb[std::size_t(i) * 3 + 2] = x;
  }
  OCIO::PackedImageDesc image(rgb.data(), s.count, 1, 3);
  cpu_of(config, group, begin, end)->apply(image);
  s.table.resize(rgb.size());
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < s.count; ++i)
      s.table[std::size_t(c * s.count + i)] = rgb[std::size_t(i) * 3 + std::size_t(c)];
  return s;
}

}  // namespace

std::optional<std::vector<ColourStep>> colour_program(const ColourConfig& config,
                                                      const ColourTransformOptions& options,
                                                      double input_limit) {
  const OCIO::ConstProcessorRcPtr processor = colour_processor(config, options);
  std::vector<ColourStep> steps;
  if (!processor) return steps;
  try {
    const OCIO::ConstGroupTransformRcPtr group = processor->createGroupTransform();
    const int n = group->getNumTransforms();
    for (int i = 0; i < n;) {
      const OCIO::ConstTransformRcPtr t = group->getTransform(i);
      if (std::optional<ColourStep> s = closed_form(t)) {
        if (s->kind == Kind::matrix && !steps.empty() && steps.back().kind == Kind::matrix)
          steps.back().matrix = compose(steps.back().matrix, s->matrix);
        else
          steps.push_back(std::move(*s));
        ++i;
        continue;
      }
      if (!per_channel(t)) return std::nullopt;
      int end = i + 1;
      while (end < n && per_channel(group->getTransform(end))) ++end;
      steps.push_back(table_step(config, group, i, end, input_limit));
      i = end;
    }
  } catch (const OCIO::Exception& e) {
    throw_colour_transform_error(options, e);
  }
  return steps;
}

}  // namespace crease
