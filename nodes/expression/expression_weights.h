// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "nodes/capture/markers.h"
#include "nodes/expression/simplex_qp.h"
#include "nodes/expression/weight_sequence.h"

namespace crease {

/// The marker side of an expression space (what EXAMPLES.json says about markers; the D maps
/// stay with the image side). Every marker set is matched to the neutral by name.
struct ExpressionMarkerSpace {
  Markers neutral;  ///< the reference that every marker set is stabilized onto
  /// G_i, in the order of their D maps. The neutral example (zero detail) is one of them when
  /// it should carry a weight, as in WEIGHTS.json.
  std::vector<Markers> examples;
  std::vector<std::string> names;  ///< the examples' names, for messages; empty: "example i"
  /// Markers that move only with the head (nose bridge, forehead, ears...): each marker set is
  /// moved onto the neutral by the rigid (or, with `similarity`, rigid + uniform scale) transform
  /// fitted on them (stabilize()) before any solve. Empty: no stabilization.
  std::vector<std::string> rigid;
  bool similarity = false;
  /// The markers driving each region, one weight vector per region. Empty: a single region of
  /// all the neutral's markers.
  std::vector<std::vector<std::string>> regions;
};

/// The weights of one frame: one result per region, in the space's region order.
struct ExpressionWeights {
  std::vector<SimplexLeastSquaresResult> regions;
  /// stabilize()'s RMS residual on the rigid markers (0 without stabilization), marker units.
  double rigid_rms = 0;
};

/// The weights of a frame sequence: per region, the sequence and its flicker and cost.
struct ExpressionSequence {
  std::vector<WeightSequence> regions;
  std::vector<double> rigid_rms;  ///< per frame
};

/// The expression space's solver: stabilizes the examples once and keeps one SimplexLeastSquares
/// per region (its Gram matrix precomputed), then, per frame, stabilizes the frame's markers and
/// solves every region on its own markers. The image side blends
/// D_new = Σ_r mask_r Σ_i c_{r,i} D_i.
class ExpressionSolver {
 public:
  /// Throws BadInput when there are no examples, a marker set lacks a marker the neutral, the
  /// rigid list or a region names (listing them), a region names no marker, or the rigid markers
  /// cannot fix a transform.
  explicit ExpressionSolver(const ExpressionMarkerSpace& space);

  int examples() const { return solvers_.front().examples(); }
  int regions() const { return int(solvers_.size()); }
  /// The marker names of region r, whose coordinates are x, y(, z) of each in turn.
  const std::vector<std::string>& region_markers(int r) const { return region_names_[r]; }

  /// The weights for `frame` (its markers, named; extra markers are ignored). With `previous`
  /// (the last frame's weights) and λ > 0, each region gets the temporal term λ|c − c_prev|².
  /// `what` names the frame in messages.
  ExpressionWeights solve(const Markers& frame, const std::string& what, double lambda = 0,
                          const ExpressionWeights* previous = nullptr) const;

  /// Every frame in order, each region filtered as solve_sequence() does.
  ExpressionSequence solve_sequence(const std::vector<Markers>& frames, double lambda) const;

  /// What solve() hands region r's solver: the frame's markers stabilized, then region r's
  /// coordinates (marker_coordinates()), one vector per region; and the rigid RMS residual.
  struct Targets {
    std::vector<Eigen::VectorXd> regions;
    double rigid_rms = 0;
  };
  Targets targets(const Markers& frame, const std::string& what) const;

 private:
  Markers neutral_;
  std::vector<std::string> rigid_;
  bool similarity_ = false;
  std::vector<std::vector<std::string>> region_names_;
  std::vector<SimplexLeastSquares> solvers_;
};

/// The positions of `names` in `markers` as one vector x0 y0 (z0) x1 y1 (z1) ..., the layout of
/// SimplexLeastSquares's rows. Throws BadInput (prefixed by `what`) listing missing names.
Eigen::VectorXd marker_coordinates(const Markers& markers, const std::vector<std::string>& names,
                                   const std::string& what);

}  // namespace crease
