// SPDX-License-Identifier: Apache-2.0
#include "lookdev/display_lut.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Imath/half.h>

#include "nodes/error.h"
#include "nodes/image/image.h"

namespace crease::lookdev {

namespace {

float g(float y) {
  return std::copysign(std::log2(1.0f + std::abs(y) / DisplayLut::kOffset), y);
}
float g_inverse(float v) {
  return std::copysign((std::exp2(std::abs(v)) - 1.0f) * DisplayLut::kOffset, v);
}

float half_rounded(float v) {
  return std::isfinite(v) ? float(Imath::half(std::clamp(v, -65504.0f, 65504.0f))) : 0.0f;
}

ColourTransformOptions view_transform(const ColourConfig& config, const DisplayLut& lut) {
  return {config.working_space(), lut.display, lut.view, -1};
}

/// The view applied to a list of colours.
std::vector<std::array<float, 3>> through_view(const ColourConfig& config, const DisplayLut& lut,
                                               const std::vector<std::array<float, 3>>& in) {
  Image image(Rect::from_size(int(in.size()), 1), 3);
  for (std::size_t i = 0; i < in.size(); ++i)
    for (int c = 0; c < 3; ++c) image.at(int(i), 0, c) = in[i][std::size_t(c)];
  convert_colour(config, image, image, image.bounds(), view_transform(config, lut));
  std::vector<std::array<float, 3>> out(in.size());
  for (std::size_t i = 0; i < in.size(); ++i)
    for (int c = 0; c < 3; ++c) out[i][std::size_t(c)] = image.at(int(i), 0, c);
  return out;
}

std::array<double, 9> inverse(const std::array<double, 9>& m, double& det) {
  det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
        m[2] * (m[3] * m[7] - m[4] * m[6]);
  const double d = 1.0 / det;
  return {(m[4] * m[8] - m[5] * m[7]) * d, (m[2] * m[7] - m[1] * m[8]) * d,
          (m[1] * m[5] - m[2] * m[4]) * d, (m[5] * m[6] - m[3] * m[8]) * d,
          (m[0] * m[8] - m[2] * m[6]) * d, (m[2] * m[3] - m[0] * m[5]) * d,
          (m[3] * m[7] - m[4] * m[6]) * d, (m[1] * m[6] - m[0] * m[7]) * d,
          (m[0] * m[4] - m[1] * m[3]) * d};
}

/// The view's linear primaries at mid grey: the Jacobian of n⁻¹ ∘ view there, n the neutral
/// response. Identity when the neutral response is not increasing or the matrix is singular.
std::array<float, 9> measured_axes(const ColourConfig& config, const DisplayLut& lut) {
  constexpr float kGrey = 0.18f, kDelta = 0.02f;
  std::vector<std::array<float, 3>> probes;
  std::vector<float> t;
  for (float e = -5.0f; e <= 2.0f; e += 1.0f / 256.0f) t.push_back(std::exp2(e));
  for (float v : t) probes.push_back({v, v, v});
  for (int k = 0; k < 3; ++k) {
    std::array<float, 3> p{kGrey, kGrey, kGrey};
    p[std::size_t(k)] += kDelta;
    probes.push_back(p);
  }
  probes.push_back({kGrey, kGrey, kGrey});
  const auto out = through_view(config, lut, probes);
  std::vector<float> n(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) n[i] = (out[i][0] + out[i][1] + out[i][2]) / 3.0f;
  const std::array<float, 9> identity{1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (std::size_t i = 1; i < n.size(); ++i)
    if (!(n[i] > n[i - 1])) return identity;
  const auto n_inverse = [&](float v) {
    const auto it = std::lower_bound(n.begin(), n.end(), v);
    if (it == n.begin() || it == n.end()) return std::numeric_limits<float>::quiet_NaN();
    const std::size_t i = std::size_t(it - n.begin());
    const float f = (v - n[i - 1]) / (n[i] - n[i - 1]);
    return std::exp2(std::log2(t[i - 1]) + f * (std::log2(t[i]) - std::log2(t[i - 1])));
  };
  const std::array<float, 3>& grey = out.back();
  std::array<double, 9> m{};
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c) {
      const float y1 = n_inverse(out[t.size() + std::size_t(k)][std::size_t(c)]);
      const float y0 = n_inverse(grey[std::size_t(c)]);
      m[std::size_t(c * 3 + k)] = (double(y1) - double(y0)) / double(kDelta);
    }
  double det = 0;
  inverse(m, det);
  if (!std::isfinite(det) || std::abs(det) < 1e-3) return identity;
  std::array<float, 9> axes{};
  for (std::size_t i = 0; i < 9; ++i) axes[i] = float(m[i]);
  return axes;
}

}  // namespace

float display_lut_shaper(float y) {
  static const float lo = g(-DisplayLut::kBottom), range = g(DisplayLut::kTop) - lo;
  const float v = std::clamp(y, -DisplayLut::kBottom, DisplayLut::kTop);
  return std::clamp((g(v) - lo) / range, 0.0f, 1.0f);
}

DisplayLut bake_display_lut(const ColourConfig& config, const std::string& display,
                            const std::string& view, int size) {
  if (size < 2) throw_processing("bake_display_lut: a lattice needs at least 2 points per axis");
  config.display_colourspace(display, view);  // throws for an unknown display or view
  DisplayLut lut;
  lut.display = display;
  lut.view = view;
  lut.size = size;
  // A copy is recognised by its output: equal to its input.
  {
    const std::vector<std::array<float, 3>> probe{{0.5f, 0.25f, 2.0f}, {0.01f, 0.7f, 0.0f}};
    lut.identity = through_view(config, lut, probe) == probe;
  }
  if (lut.identity) return lut;
  lut.axes = measured_axes(config, lut);
  std::array<double, 9> a{};
  for (std::size_t i = 0; i < 9; ++i) a[i] = lut.axes[i];
  double det = 0;
  const std::array<double, 9> to_rgb = inverse(a, det);

  const float lo = g(-DisplayLut::kBottom), range = g(DisplayLut::kTop) - lo;
  std::vector<double> axis(static_cast<std::size_t>(size));
  for (int i = 0; i < size; ++i)
    axis[std::size_t(i)] = g_inverse(lo + range * float(i) / float(size - 1));
  axis.front() = -DisplayLut::kBottom;
  axis.back() = DisplayLut::kTop;
  // One row per (i, j): k along the row.
  Image lattice(Rect::from_size(size, size * size), 3);
  for (int i = 0; i < size; ++i)
    for (int j = 0; j < size; ++j)
      for (int k = 0; k < size; ++k) {
        const double y[3] = {axis[std::size_t(i)], axis[std::size_t(j)], axis[std::size_t(k)]};
        float* p = lattice.pixel(k, i * size + j);
        for (int c = 0; c < 3; ++c)
          p[c] = float(to_rgb[std::size_t(c * 3)] * y[0] + to_rgb[std::size_t(c * 3 + 1)] * y[1] +
                       to_rgb[std::size_t(c * 3 + 2)] * y[2]);
      }
  convert_colour(config, lattice, lattice, lattice.bounds(), view_transform(config, lut));
  lut.values.assign(lattice.data(), lattice.data() + lattice.size());
  for (float& v : lut.values) v = half_rounded(v);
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
    const float* row = lut.axes.data() + 3 * c;
    const float y = row[0] * rgb[0] + row[1] * rgb[1] + row[2] * rgb[2];
    const float s = display_lut_shaper(y) * float(n - 1);
    i[c] = std::min(int(s), n - 2);
    f[c] = s - float(i[c]);
  }
  const auto at = [&](int di, int dj, int dk) {
    return lut.values.data() +
           ((std::size_t(i[0] + di) * std::size_t(n) + std::size_t(i[1] + dj)) * std::size_t(n) +
            std::size_t(i[2] + dk)) *
               3;
  };
  // The tetrahedron holding (f0, f1, f2): its corners walk from (0,0,0) to (1,1,1) one axis at a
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

int display_code(float v) {
  return int(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
}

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
      const std::array<float, 3> shown =
          apply_display_lut(lut, {half_rounded(in.at(x, y, 0)), half_rounded(in.at(x, y, 1)),
                                  half_rounded(in.at(x, y, 2))});
      for (int c = 0; c < 3; ++c)
        worst =
            std::max(worst, 255.0 * std::abs(double(std::clamp(shown[std::size_t(c)], 0.0f, 1.0f)) -
                                             double(std::clamp(exact.at(x, y, c), 0.0f, 1.0f))));
    }
  return worst;
}

}  // namespace crease::lookdev
