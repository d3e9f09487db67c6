// SPDX-License-Identifier: Apache-2.0
#include "lookdev/display_lut.h"

#include <algorithm>
#include <cmath>

#include <Imath/half.h>

#include "nodes/error.h"
#include "nodes/image/image.h"

namespace crease::lookdev {

float display_lut_shaper(float x) {
  static const float lo = std::log2(DisplayLut::kOffset);
  static const float range = std::log2(DisplayLut::kTop + DisplayLut::kOffset) - lo;
  const float v = std::min(std::max(x, 0.0f), DisplayLut::kTop);
  return std::clamp((std::log2(v + DisplayLut::kOffset) - lo) / range, 0.0f, 1.0f);
}

namespace {

/// The linear value at lattice coordinate s: the shaper's inverse.
float unshaped(float s) {
  const float lo = std::log2(DisplayLut::kOffset);
  const float range = std::log2(DisplayLut::kTop + DisplayLut::kOffset) - lo;
  return std::max(std::exp2(lo + s * range) - DisplayLut::kOffset, 0.0f);
}

float half_rounded(float v) {
  return std::isfinite(v) ? float(Imath::half(std::clamp(v, -65504.0f, 65504.0f))) : 0.0f;
}

ColourTransformOptions view_transform(const ColourConfig& config, const DisplayLut& lut) {
  return {config.working_space(), lut.display, lut.view, -1};
}

}  // namespace

DisplayLut bake_display_lut(const ColourConfig& config, const std::string& display,
                            const std::string& view, int size) {
  if (size < 2) throw_processing("bake_display_lut: a lattice needs at least 2 points per axis");
  config.display_colourspace(display, view);  // throws for an unknown display or view
  DisplayLut lut;
  lut.display = display;
  lut.view = view;
  lut.size = size;
  std::vector<float> axis(static_cast<std::size_t>(size));
  for (int i = 0; i < size; ++i) axis[std::size_t(i)] = unshaped(float(i) / float(size - 1));
  axis.back() = DisplayLut::kTop;
  axis.front() = 0.0f;
  // One row per (r, g): b along the row.
  Image lattice(Rect::from_size(size, size * size), 3);
  for (int r = 0; r < size; ++r)
    for (int g = 0; g < size; ++g)
      for (int b = 0; b < size; ++b) {
        float* p = lattice.pixel(b, r * size + g);
        p[0] = axis[std::size_t(r)];
        p[1] = axis[std::size_t(g)];
        p[2] = axis[std::size_t(b)];
      }
  const Image in = lattice;
  convert_colour(config, lattice, in, lattice.bounds(), view_transform(config, lut));
  lut.identity = std::equal(lattice.data(), lattice.data() + lattice.size(), in.data());
  if (!lut.identity) {
    lut.values.assign(lattice.data(), lattice.data() + lattice.size());
    for (float& v : lut.values) v = half_rounded(v);
  }
  return lut;
}

std::array<float, 3> apply_display_lut(const DisplayLut& lut, const std::array<float, 3>& rgb) {
  if (lut.identity)
    return {std::clamp(rgb[0], 0.0f, 1.0f), std::clamp(rgb[1], 0.0f, 1.0f),
            std::clamp(rgb[2], 0.0f, 1.0f)};
  const int n = lut.size;
  int i[3];
  float f[3];
  for (int c = 0; c < 3; ++c) {
    const float s = display_lut_shaper(rgb[std::size_t(c)]) * float(n - 1);
    i[c] = std::min(int(s), n - 2);
    f[c] = s - float(i[c]);
  }
  const auto at = [&](int dr, int dg, int db) {
    return lut.values.data() + ((std::size_t(i[0] + dr) * std::size_t(n) + std::size_t(i[1] + dg)) *
                                    std::size_t(n) +
                                std::size_t(i[2] + db)) *
                                   3;
  };
  // The tetrahedron holding (fr, fg, fb): its corners walk from (0,0,0) to (1,1,1) one axis at a
  // time, the axes in decreasing order of their fraction.
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int a, int b) { return f[a] > f[b]; });
  int step[3] = {0, 0, 0};
  const float* last = at(0, 0, 0);
  std::array<float, 3> out{last[0], last[1], last[2]};
  // out = v0 + Σ_k f_(k) · (v_k − v_(k−1)), v_k the corner after k steps.
  for (int k = 0; k < 3; ++k) {
    step[order[k]] = 1;
    const float* next = at(step[0], step[1], step[2]);
    for (int c = 0; c < 3; ++c) out[std::size_t(c)] += f[order[k]] * (next[c] - last[c]);
    last = next;
  }
  return out;
}

int display_code(float v) { return int(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); }

double display_lut_error(const ColourConfig& config, const DisplayLut& lut,
                         const ConstImageView& pixels, int step, float scale) {
  if (step < 1) throw_processing("display_lut_error: the step must be at least 1");
  const Rect& b = pixels.bounds();
  const int w = (b.width() + step - 1) / step, h = (b.height() + step - 1) / step;
  if (w <= 0 || h <= 0) return 0;
  Image in(Rect::from_size(w, h), 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        in.at(x, y, c) = pixels.pixel(b.x0 + x * step, b.y0 + y * step)[c] * scale;
  Image exact(in.bounds(), 3);
  convert_colour(config, exact, in, in.bounds(), view_transform(config, lut));
  double worst = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::array<float, 3> shown = apply_display_lut(
          lut, {half_rounded(in.at(x, y, 0)), half_rounded(in.at(x, y, 1)),
                half_rounded(in.at(x, y, 2))});
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, 255.0 * std::abs(double(std::clamp(shown[std::size_t(c)], 0.0f, 1.0f)) -
                                                 double(std::clamp(exact.at(x, y, c), 0.0f, 1.0f))));
    }
  return worst;
}

}  // namespace crease::lookdev
