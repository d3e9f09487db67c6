// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "nodes/capture/markers.h"
#include "nodes/expression/expression_weights.h"
#include "nodes/image/image.h"

namespace crease::test {

/// A synthetic face whose detail follows its marker motion: three latent expression parameters
/// z = (brow raise, smile, jaw open), each in [0, 1], drive both
/// - 60 markers (3D, world units ≈ cm): 6 rigid (forehead, nose bridge, ears) that only follow
///   the head, and 54 on the face that move by z_k times a smooth displacement field each; and
/// - a difference map D(z) = N(z) − N(0) of a height field Σ_k z_k^p W_k(x, y) (forehead lines,
///   smile folds, chin dimples). With p = 1 the wrinkles deepen as the markers move, and blending
///   D maps differs from the blended expression's detail only through the normalisation of N;
///   p > 1 makes them deepen faster than the markers move, which no blend reproduces exactly.
struct SyntheticExpressionOptions {
  int examples = 20;  ///< besides the neutral (z = 0), which comes first
  int size = 64;      ///< D maps are size × size pixels
  std::uint32_t seed = 1;
  double head_motion = 1.0;      ///< scale of the random head pose of each example (1: ~6°, ~1 cm)
  double marker_noise = 0.0;     ///< standard deviation of noise added to every marker coordinate
  double detail_exponent = 1.0;  ///< p: wrinkle depth grows as z_k^p
};

struct SyntheticExpressionSet {
  ExpressionMarkerSpace space;  ///< neutral (no head motion), examples (neutral first), rigid
  std::vector<Image> details;   ///< D_i: RGBA, A = 1 on the face (an ellipse), 0 outside
  std::vector<Eigen::Vector3d> latent;  ///< z_i
  Rect region;                          ///< the maps' bounds
};

SyntheticExpressionSet make_synthetic_expressions(const SyntheticExpressionOptions& options);

/// The synthetic face's markers for expression `z`, moved by the head pose `rotation` (proper,
/// 3 × 3) and `translation`.
Markers synthetic_markers(const Eigen::Vector3d& z, const Eigen::Matrix3d& rotation,
                          const Eigen::Vector3d& translation);

/// A random head pose: rotation about a random axis by up to `scale` × 6°, translation up to
/// `scale` × 1 unit per axis.
void random_head_pose(std::uint32_t seed, double scale, Eigen::Matrix3d& rotation,
                      Eigen::Vector3d& translation);

/// A slow performance on the synthetic face: `frames` marker sets along a smooth path in the
/// latent space, each with its own small head motion and Gaussian noise of deviation `noise` on
/// every coordinate (what makes independently solved weights flicker).
std::vector<Markers> synthetic_sequence(int frames, double noise, std::uint32_t seed);

/// The synthetic face's difference map D(z) over size × size pixels (RGBA), wrinkle depth z_k^p.
Image synthetic_detail(const Eigen::Vector3d& z, int size, double exponent);

}  // namespace crease::test
