// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>

#include "nodes/image/image_view.h"

namespace crease {

/// How a difference map is put onto a base normal map.
enum class DetailMode {
  /// N = normalize(N_base + w·D): the method's own. Linear in D, so at large angles or strengths
  /// above 1 it bends less than the detail did (the chord, not the arc: a 40° deflection at
  /// strength 2 gives 67.5°, not 80°).
  Add,
  /// N = R(N_neutral → N_expression)^w · N_base, N_expression = normalize(N_neutral + D): the
  /// shortest-arc rotation that carries the neutral normal onto the expression normal (the
  /// reorientation of Barré-Brisebois & Hill, "Blending in Detail", 2012), its angle scaled by w,
  /// applied to the base. Angle-correct: the base turns by exactly w times the detail's angle.
  Rnm,
};

struct ApplyDetailOptions {
  /// s: 1 puts the detail on as measured, 0 leaves the base, other values scale it.
  float strength = 1.0f;
  DetailMode mode = DetailMode::Add;
};

/// The per-vector formula apply_detail() runs at every pixel, and the renderer at every shading
/// point (in tangent space): the unit normal that detail `d` at weight `w` gives the unit base
/// normal `n_base`, with `n_neutral` the unit neutral normal (Rnm; pass n_base when there is
/// none). Add: normalize(n_base + w·d); Rnm: n_base rotated by w times the shortest arc from
/// n_neutral to normalize(n_neutral + d) (details below). Zero when the result has no direction
/// (or is not finite); n_base unchanged when w = 0 in Rnm mode.
Eigen::Vector3f detail_normal(const Eigen::Vector3f& n_base, const Eigen::Vector3f& n_neutral,
                              const Eigen::Vector3f& d, float w, DetailMode mode);

/// Puts a difference map onto a base normal map over `region`.
///
/// - `base`: normal map, RGB = xyz (camera space: x right, y up, z toward the camera, or a
///   tangent space: the formulas are frame-free as long as every input shares the frame),
///   optional A = validity (1 when absent). Normalised before use.
/// - `detail`: difference map, RGB = D, A = validity (soft; 1 when absent).
/// - `neutral` (optional, Rnm only): the neutral normals D was measured against. Empty: the base
///   itself stands in for the neutral, i.e. N_expression = normalize(N_base + D). That is what D
///   means: a deflection measured at the neutral's normal, and the base is the surface the detail
///   goes onto (in the pipeline the neutral or a mesh whose normals follow it), so at s = 1 the
///   result is normalize(N_base + D), the same as Add, and only strengths other than 1 differ
///   (angle-scaled rather than chord-scaled). (0, 0, 1) would be the neutral only for a tangent-
///   space map of a flat neutral; in camera space it would rotate by the wrong angle wherever the
///   face turns away from the camera. With an expression map instead of D, pass
///   D = N_expression − N_neutral (normal_difference): normalize(N_neutral + D) recovers it.
///
/// The weight is w = s·A_detail (× A_neutral when given): a soft detail validity fades the detail
/// in, and where the detail is invalid the base is kept. `dst` (≥ 4 channels, four written):
/// RGB = the unit result, A = A_base; RGBA = 0 where the base is invalid (A ≤ 0) or the result
/// has no direction (Add: N_base + w·D = 0). Rnm's rotation by angle φ = w·θ,
/// θ = atan2(|n0 × n1|, n0·n1), about k = (n0 × n1)/|n0 × n1|, is Rodrigues' formula
/// v' = v cos φ + (k × v) sin φ + k (k·v)(1 − cos φ). For antiparallel n0, n1 (|n0 × n1| ≈ 0,
/// n0·n1 < 0) every axis perpendicular to n0 is a shortest arc; the one used is n0 × e,
/// e the coordinate axis of n0's smallest component, so the choice is deterministic.
/// Per-pixel: tiles and thread counts give the same bits. `dst` may be `base`.
void apply_detail(const ImageView& dst, const ConstImageView& base, const ConstImageView& detail,
                  const ConstImageView& neutral, const Rect& region,
                  const ApplyDetailOptions& options = {});

}  // namespace crease
