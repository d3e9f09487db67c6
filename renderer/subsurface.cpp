// SPDX-License-Identifier: Apache-2.0
#include "renderer/subsurface.h"

#include <algorithm>
#include <cmath>

namespace crease::renderer {
namespace {
constexpr int kMaxEvents = 256;
}

Rgb single_scattering_albedo(const Rgb& albedo) {
  const Rgb a = albedo.min(1.0f).max(0.0f);
  const Rgb root = (9.59217f + 41.6808f * a + 17.7126f * a * a).sqrt();
  const Rgb s = 4.09712f + 4.20863f * a - root;
  return (1.0f - s * s).min(1.0f).max(0.0f);
}

std::optional<Hit> subsurface_walk(const EmbreeScene& scene, Eigen::Vector3f origin,
                                   Eigen::Vector3f& direction, const Rgb& sigma_t, const Rgb& alpha,
                                   SampleStream& random, Rgb& throughput) {
  const bool grey = sigma_t[0] == sigma_t[1] && sigma_t[1] == sigma_t[2];
  for (int event = 0; event < kMaxEvents; ++event) {
    const int channel = grey ? 0 : std::min(2, int(3 * random.next()));
    // Free flight, pdf σt e^(−σt s) for the chosen channel.
    const float distance = -std::log1p(-random.next()) / sigma_t[channel];
    if (std::optional<Hit> hit = scene.intersect({origin, direction, 0.0f, distance})) {
      if (!grey) {
        const Rgb transmittance = (-sigma_t * hit->t).exp();
        throughput *= transmittance / transmittance.mean();
      }
      return hit;
    }
    origin += distance * direction;
    if (grey) {
      throughput *= alpha;
    } else {
      const Rgb density = sigma_t * (-sigma_t * distance).exp();
      throughput *= alpha * density / density.mean();
    }
    direction = uniform_sphere(random.next2());
  }
  return std::nullopt;
}

}  // namespace crease::renderer
