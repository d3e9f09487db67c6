// SPDX-License-Identifier: Apache-2.0
#include "nodes/expression/weight_sequence.h"

namespace crease {

WeightSequence solve_sequence(const SimplexLeastSquares& solver,
                              const std::vector<Eigen::VectorXd>& targets, double lambda) {
  WeightSequence s;
  s.frames.reserve(targets.size());
  TemporalOptions temporal{lambda, {}};
  std::vector<Eigen::VectorXd> weights;
  for (const Eigen::VectorXd& target : targets) {
    s.frames.push_back(solver.solve(target, s.frames.empty() ? nullptr : &temporal));
    const SimplexLeastSquaresResult& r = s.frames.back();
    temporal.previous = r.weights;
    weights.push_back(r.weights);
    s.data_cost += r.residual * r.residual;
    s.mean_residual += r.residual;
  }
  if (!targets.empty()) s.mean_residual /= double(targets.size());
  s.flicker = weight_flicker(weights);
  return s;
}

double weight_flicker(const std::vector<Eigen::VectorXd>& weights) {
  if (weights.size() < 2) return 0;
  double sum = 0;
  for (std::size_t t = 1; t < weights.size(); ++t) sum += (weights[t] - weights[t - 1]).lpNorm<1>();
  return sum / double(weights.size() - 1);
}

}  // namespace crease
