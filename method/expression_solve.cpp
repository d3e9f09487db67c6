// SPDX-License-Identifier: Apache-2.0
#include "method/expression_solve.h"

namespace crease {
namespace {

ExpressionMarkerSpace marker_space(const ExampleSet& set, bool similarity, bool regions) {
  ExpressionMarkerSpace space;
  space.neutral = set.neutral;
  space.names = set.weight_names();
  space.examples.push_back(set.neutral);
  for (const Example& e : set.examples) space.examples.push_back(e.markers);
  space.rigid = set.rigid;
  space.similarity = similarity;
  if (regions)
    for (const ExampleRegion& r : set.regions) space.regions.push_back(r.markers);
  return space;
}

WeightVector weight_vector(const SimplexLeastSquaresResult& r, std::string mask = {}) {
  WeightVector v;
  v.values.assign(r.weights.data(), r.weights.data() + r.weights.size());
  v.residual = r.residual;
  v.mask = std::move(mask);
  return v;
}

}  // namespace

ExampleSolver::ExampleSolver(const ExampleSet& set, bool similarity)
    : set_(set), weight_names_(set.weight_names()), whole_(marker_space(set, similarity, false)) {
  if (!set.regions.empty()) regional_.emplace(marker_space(set, similarity, true));
}

ExampleSolver::Solved ExampleSolver::solve(const Markers& frame, const std::string& what,
                                           double lambda, const Solved* previous) const {
  Solved s;
  s.whole = whole_.solve(frame, what, lambda, previous ? &previous->whole : nullptr);
  s.weights.names = weight_names_;
  s.weights.global = weight_vector(s.whole.regions.front());
  if (regional_) {
    s.regional = regional_->solve(frame, what, lambda, previous ? &previous->regional : nullptr);
    for (std::size_t r = 0; r < set_.regions.size(); ++r)
      s.weights.regions.push_back(weight_vector(s.regional.regions[r], set_.regions[r].mask));
  }
  return s;
}

}  // namespace crease
