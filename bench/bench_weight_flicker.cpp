// SPDX-License-Identifier: Apache-2.0
// Temporal consistency on the synthetic face: a 120-frame noisy performance solved against the
// synthetic expression space for several λ, printing the flicker of the weights (mean
// |c_t − c_{t−1}|₁) and what steadiness costs in marker fit (Σ_t |G_t − A c_t|², mean residual).
//   bench_weight_flicker [FRAMES [MARKER_NOISE]]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "nodes/expression/expression_weights.h"
#include "tests/synthetic_expressions.h"

int main(int argc, char** argv) {
  const int frames = argc > 1 ? std::atoi(argv[1]) : 120;
  const double noise = argc > 2 ? std::atof(argv[2]) : 0.05;
  crease::test::SyntheticExpressionOptions options;
  options.examples = 12;
  const crease::test::SyntheticExpressionSet set =
      crease::test::make_synthetic_expressions(options);
  const crease::ExpressionSolver solver(set.space);
  const std::vector<crease::Markers> sequence = crease::test::synthetic_sequence(frames, noise, 43);

  std::printf("temporal: %d frames, %d examples + neutral, 60 markers, marker noise %g\n", frames,
              options.examples, noise);
  std::printf("%10s %10s %14s %14s %12s\n", "lambda", "flicker", "data cost", "mean residual",
              "us/frame");
  for (double lambda : {0.0, 0.01, 0.1, 1.0, 10.0, 100.0, 1000.0}) {
    const auto t0 = std::chrono::steady_clock::now();
    const crease::ExpressionSequence s = solver.solve_sequence(sequence, lambda);
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    const crease::WeightSequence& w = s.regions[0];
    std::printf("%10g %10.4f %14.5f %14.5f %12.2f\n", lambda, w.flicker, w.data_cost,
                w.mean_residual, us / frames);
  }
  return 0;
}
