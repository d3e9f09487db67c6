// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <vector>

#include <Eigen/Core>

#include "nodes/expression/simplex_qp.h"

namespace crease {

/// The weights of a frame sequence and how steady and how faithful they are.
struct WeightSequence {
  std::vector<SimplexLeastSquaresResult> frames;
  /// Mean over t ≥ 1 of |c_t − c_{t−1}|₁ (0 for fewer than two frames): how much the weights, and
  /// so the synthesized detail, flicker from frame to frame.
  double flicker = 0;
  double data_cost = 0;  ///< Σ_t |G_t − A c_t|², squared marker units: the price of steadiness
  double mean_residual = 0;  ///< mean over t of |G_t − A c_t|, marker units
};

/// Solves the frames in order, frame t with the temporal term λ|c − c_{t−1}|² on the weights just
/// found for frame t − 1 (frame 0 has none): a causal filter, so frames can be solved as they
/// arrive. λ = 0 solves every frame independently.
WeightSequence solve_sequence(const SimplexLeastSquares& solver,
                              const std::vector<Eigen::VectorXd>& targets, double lambda);

/// Mean over t ≥ 1 of |c_t − c_{t−1}|₁; 0 for fewer than two weight vectors.
double weight_flicker(const std::vector<Eigen::VectorXd>& weights);

}  // namespace crease
