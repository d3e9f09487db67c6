// SPDX-License-Identifier: Apache-2.0
#include "sample/camera_noise.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "nodes/error.h"
#include "renderer/sampling.h"

namespace crease::sample {

void validate_camera_noise(const CameraNoise& n) {
  const auto bad = [](const char* name, double v, const char* want) {
    throw_bad_input(fmt::format("camera noise: {} {} is not {}", name, v, want));
  };
  if (!(n.full_well > 0) || !std::isfinite(n.full_well))
    bad("full_well", n.full_well, "positive and finite");
  if (!(n.white > 0) || !std::isfinite(n.white)) bad("white", n.white, "positive and finite");
  if (!(n.read_noise >= 0) || !std::isfinite(n.read_noise))
    bad("read_noise", n.read_noise, "finite and at least 0");
  if (n.bits != 0 && n.bits != 8 && n.bits != 12 && n.bits != 16)
    bad("bits", n.bits, "0, 8, 12 or 16");
}

Image photo_of(const Image& render, int photo, const CameraNoise& noise) {
  validate_camera_noise(noise);
  const double per_electron = noise.white / noise.full_well;
  const double codes = noise.bits > 0 ? std::ldexp(1.0, noise.bits) - 1 : 0.0;
  Image rgb(render.bounds(), 3);
  for (int y = rgb.bounds().y0; y < rgb.bounds().y1; ++y)
    for (int x = rgb.bounds().x0; x < rgb.bounds().x1; ++x) {
      renderer::SampleStream random(photo, x, y, 0);
      for (int c = 0; c < 3; ++c) {
        // Two standard normals by Box–Muller.
        const double u1 = 1.0 - random.next(), u2 = random.next();
        const double r = std::sqrt(-2 * std::log(u1)), a = 2 * std::numbers::pi * u2;
        const double electrons = std::max(0.0, double(render.at(x, y, c))) / per_electron;
        double v = (electrons + std::sqrt(electrons) * r * std::cos(a) +
                    noise.read_noise * r * std::sin(a)) *
                   per_electron;
        if (codes > 0)
          v = std::round(std::clamp(v / noise.white, 0.0, 1.0) * codes) / codes * noise.white;
        rgb.at(x, y, c) = float(v);
      }
    }
  return rgb;
}

}  // namespace crease::sample
