// SPDX-License-Identifier: Apache-2.0
#pragma once

// Internal to nodes/: the per-pixel arithmetic of shape_from_shading
// (nodes/normals/shape_from_shading.h, equations 1–2), one row at a time, compiled for two
// instruction sets that give the same bits.

#include <cstddef>

#include "nodes/image/central_differences.h"

namespace crease {

/// The formula's constants, in the form the row kernels use.
struct SfsFormula {
  float imin, inverse_range, saturation;
  float sx, sy, sz;  // S
  // The tilt direction of flat pixels: the view's, off the light (unit). When the light is
  // frontal there is none: any unit vector stands in, and only flat pixels facing S (C = 1) are
  // valid. flat_c_min is the C from which a flat pixel is valid: −∞, or 1 without a prior.
  float px, py, pz;
  float flat_c_min;
  // flat_gradient on |G|·(Imax − Imin), squared: the kernels work on the unscaled gradient.
  float flat_squared;
  // Whether a pixel is usable follows from its shading alone (imin < shading < saturation) and
  // the rows have no channel 1: so without an albedo map (nodes/normals/shape_from_shading.cpp).
  bool lit_from_shading;
};

/// The normals of a gradient row's pixels (nodes/image/gradient_stream.h), stored as RGBA pixels
/// `stride` floats apart from `out` (the row's first pixel), from its channels: 0, the intensity
/// over the albedo; 1 (unless SfsFormula::lit_from_shading), 1 where a pixel is usable, else 0. The
/// rows are read in whole vectors past their end (GradientRow allows it); those lanes are computed
/// and not stored.
///
/// `prefetch`: rows requested while this row is computed, a cache line per vector of pixels.
/// `rows`: the source rows the engine reads next (packed floats from the row's first column; null:
/// none). Its next fill would otherwise wait on memory: it reads a row in one burst after a long
/// gap, so the hardware prefetcher picks each row up late (one core, 4096²: 8–10 % faster).
/// `out`: the next row's normals (packed RGBA; null: none), for writing: a plain store first
/// reads its line, and the stores behind one waiting for that stall the kernel (10 %).
struct SfsPrefetch {
  const float* rows[3];
  float* out;
};
using SfsNormalRow = void (*)(const SfsFormula& f, const GradientRow& row, float* out,
                              std::ptrdiff_t stride, const SfsPrefetch& prefetch);

/// The kernels: AVX2 (8 lanes, any x86-64-v3 machine) and AVX-512 (16 lanes, x86-64-v4). Every
/// lane runs the same IEEE operations in the same order, so both write the same bits.
enum class SfsIsa { avx2, avx512 };
SfsNormalRow sfs_normal_row(SfsIsa isa);

/// The widest kernel this CPU runs (checked once).
SfsIsa sfs_fastest_isa();

}  // namespace crease
