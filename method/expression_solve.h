// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "io/examples_file.h"
#include "io/weights_file.h"
#include "nodes/expression/expression_weights.h"

namespace crease {

/// An EXAMPLES.json's expression space, ready to turn marker frames into WEIGHTS.json contents:
/// the whole-face weights, and one weight vector per region when the file has regions. The
/// neutral (zero detail) is one of the examples, as WEIGHTS.json names it. Shared by
/// `crease solve`, `crease blend --markers` and the DetailBlend node, so all give the same
/// weights.
class ExampleSolver {
 public:
  /// `similarity`: stabilize with rigid + uniform scale instead of rigid motion alone.
  ExampleSolver(const ExampleSet& set, bool similarity);

  /// The weights for `frame` (its file named by `what`). With `previous` and λ > 0, the temporal
  /// term λ|c − c_prev|² keeps them near the previous frame's (nodes/expression/simplex_qp.h).
  struct Solved {
    Weights weights;
    ExpressionWeights whole, regional;  ///< what the next frame's temporal term starts from
  };
  Solved solve(const Markers& frame, const std::string& what, double lambda = 0,
               const Solved* previous = nullptr) const;

 private:
  const ExampleSet& set_;
  std::vector<std::string> weight_names_;  // set_.weight_names(), made once
  ExpressionSolver whole_;
  std::optional<ExpressionSolver> regional_;
};

}  // namespace crease
