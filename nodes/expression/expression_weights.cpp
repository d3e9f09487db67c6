// SPDX-License-Identifier: Apache-2.0
#include "nodes/expression/expression_weights.h"

#include <fmt/format.h>

#include "nodes/capture/rigid_alignment.h"
#include "nodes/error.h"

namespace crease {

Eigen::VectorXd marker_coordinates(const Markers& markers, const std::vector<std::string>& names,
                                   const std::string& what) {
  const Eigen::MatrixXd rows = positions_by_name(markers, names, what);
  // Row-major flattening: each marker's coordinates stay together.
  Eigen::VectorXd v(rows.size());
  Eigen::Map<Eigen::MatrixXd>(v.data(), rows.cols(), rows.rows()) = rows.transpose();
  return v;
}

ExpressionSolver::ExpressionSolver(const ExpressionMarkerSpace& space)
    : neutral_(space.neutral),
      rigid_(space.rigid),
      similarity_(space.similarity),
      region_names_(space.regions) {
  if (space.examples.empty()) throw_bad_input("expression space: no examples");
  if (!space.names.empty() && space.names.size() != space.examples.size())
    throw_processing("expression space: one name per example is needed");
  if (region_names_.empty()) region_names_.push_back(neutral_.names);
  for (std::size_t r = 0; r < region_names_.size(); ++r) {
    if (region_names_[r].empty())
      throw_bad_input(fmt::format("expression space: region {} names no marker", r + 1));
    positions_by_name(neutral_, region_names_[r],
                      fmt::format("expression space: the neutral, for region {}", r + 1));
  }

  std::vector<Eigen::MatrixXd> columns(region_names_.size());
  for (std::size_t i = 0; i < space.examples.size(); ++i) {
    const std::string what = space.names.empty() ? fmt::format("example {}", i + 1)
                                                 : fmt::format("example {}", space.names[i]);
    const Targets p = targets(space.examples[i], what);
    for (std::size_t r = 0; r < columns.size(); ++r) {
      if (i == 0) columns[r].resize(p.regions[r].size(), Eigen::Index(space.examples.size()));
      columns[r].col(Eigen::Index(i)) = p.regions[r];
    }
  }
  for (Eigen::MatrixXd& a : columns) solvers_.emplace_back(std::move(a));
}

ExpressionSolver::Targets ExpressionSolver::targets(const Markers& frame,
                                                    const std::string& what) const {
  Targets p;
  Markers stabilized;
  if (!rigid_.empty()) {
    Stabilized s = stabilize(frame, neutral_, rigid_, similarity_, what);
    stabilized = std::move(s.markers);
    p.rigid_rms = s.rms_residual;
  } else if (frame.dimensions() != neutral_.dimensions()) {
    throw_bad_input(fmt::format("{}: {}D markers, but the neutral's are {}D", what,
                                frame.dimensions(), neutral_.dimensions()));
  }
  const Markers& m = rigid_.empty() ? frame : stabilized;
  for (const auto& names : region_names_) p.regions.push_back(marker_coordinates(m, names, what));
  return p;
}

ExpressionWeights ExpressionSolver::solve(const Markers& frame, const std::string& what,
                                          double lambda, const ExpressionWeights* previous) const {
  if (previous && previous->regions.size() != solvers_.size())
    throw_processing("expression space: the previous weights have another number of regions");
  const Targets p = targets(frame, what);
  ExpressionWeights w;
  w.rigid_rms = p.rigid_rms;
  for (std::size_t r = 0; r < solvers_.size(); ++r) {
    TemporalOptions temporal;
    if (previous) temporal = {lambda, previous->regions[r].weights};
    w.regions.push_back(solvers_[r].solve(p.regions[r], previous ? &temporal : nullptr));
  }
  return w;
}

ExpressionSequence ExpressionSolver::solve_sequence(const std::vector<Markers>& frames,
                                                    double lambda) const {
  std::vector<std::vector<Eigen::VectorXd>> per_region(solvers_.size());
  ExpressionSequence s;
  for (std::size_t t = 0; t < frames.size(); ++t) {
    Targets p = targets(frames[t], fmt::format("frame {} of the sequence", t + 1));
    for (std::size_t r = 0; r < solvers_.size(); ++r)
      per_region[r].push_back(std::move(p.regions[r]));
    s.rigid_rms.push_back(p.rigid_rms);
  }
  for (std::size_t r = 0; r < solvers_.size(); ++r)
    s.regions.push_back(crease::solve_sequence(solvers_[r], per_region[r], lambda));
  return s;
}

}  // namespace crease
