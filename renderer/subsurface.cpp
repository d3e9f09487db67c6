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
  // One channel's medium steers the whole walk; log_density[j] sums the log of each flight's
  // density under channel j's medium, for the path's balance-heuristic weight at the exit.
  const int channel = grey ? 0 : std::min(2, int(3 * random.next()));
  const Rgb log_sigma = sigma_t.log();
  Rgb log_density = Rgb::Zero();
  for (int event = 0; event < kMaxEvents; ++event) {
    // Free flight, pdf σt e^(−σt s) for the walk's channel.
    const float distance = -std::log1p(-random.next()) / sigma_t[channel];
    if (std::optional<Hit> hit = scene.intersect({origin, direction, 0.0f, distance})) {
      if (!grey) {
        // Transmittance e^(−σt t) to the surface; the weight f_k / mean_j p_j of the path,
        // computed from the largest log density so that long walks neither overflow nor vanish.
        log_density -= sigma_t * hit->t;
        const Rgb density = (log_density - log_density.maxCoeff()).exp();
        throughput *= density / density.mean();
      }
      return hit;
    }
    origin += distance * direction;
    throughput *= alpha;
    if (!grey) log_density += log_sigma - sigma_t * distance;
    direction = uniform_sphere(random.next2());
  }
  return std::nullopt;
}

}  // namespace crease::renderer
