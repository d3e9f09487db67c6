// SPDX-License-Identifier: Apache-2.0
#pragma once

// Internal to nodes/sfs_formula_*.cpp: the row kernel of nodes/normals/shape_from_shading_formula.h
// as a template over the vector width, included once per instruction set. Internal linkage
// throughout (see nodes/image/simd.h): each object keeps its own copy, compiled for its own
// instructions.

#include <algorithm>
#include <cstring>

#include "nodes/image/simd.h"
#include "nodes/normals/shape_from_shading_formula.h"

namespace crease {
namespace {

template <class V>
struct ArrayGradient {  // the Gaussian derivative, as arrays
  const float *gx, *gy;
  void at(int x, V& ix, V& iy) const {
    ix = simd::load<V>(gx + x);
    iy = simd::load<V>(gy + x);
  }
};

template <class V>
struct CentralGradient {  // central differences, evaluated here (nodes/image/central_differences.h)
  static constexpr int kLanes = int(sizeof(V) / sizeof(float));
  const CentralDifferences& c;
  void at(int x, V& ix, V& iy) const {
    using namespace simd;
    ix = (load<V>(c.center + x + 1) - load<V>(c.center + x - 1)) * broadcast<V>(0.5f);
    if (unsigned(c.left - x) < unsigned(kLanes)) ix[c.left - x] = c.left_gx;
    if (unsigned(c.right - x) < unsigned(kLanes)) ix[c.right - x] = c.right_gx;
    iy = (load<V>(c.above + x) - load<V>(c.below + x)) * broadcast<V>(c.inverse_dy);
  }
};

// W pixels at a time, every value computed for every pixel and the invalid ones selected away:
// no branches. The four outputs are interleaved in registers (GCC's vectoriser neither fuses this
// with the arithmetic nor interleaves in fewer than sixteen cross-lane shuffles).
template <int W, class Gradient>
void normal_pixels(const SfsFormula& f, const float* shading, const float* lit,
                   const Gradient& gradient, int width, float* out, std::ptrdiff_t stride,
                   const SfsPrefetch& prefetch) {
  using namespace simd;
  using V = Floats<W>;
  using M = Masks<W>;
  const V imin = broadcast<V>(f.imin), inverse_range = broadcast<V>(f.inverse_range);
  const V sx = broadcast<V>(f.sx), sy = broadcast<V>(f.sy), sz = broadcast<V>(f.sz);
  const V px = broadcast<V>(f.px), py = broadcast<V>(f.py), pz = broadcast<V>(f.pz);
  const V flat_c_min = broadcast<V>(f.flat_c_min), flat_squared = broadcast<V>(f.flat_squared);
  const V one = broadcast<V>(1.0f), zero = broadcast<V>(0.0f);
  const V saturation = broadcast<V>(f.saturation);
  const SfsPrefetch ahead = prefetch;  // a copy the stores cannot alias
  for (int x = 0; x < width; x += W) {
    for (const float* row : ahead.rows)
      if (row) __builtin_prefetch(row + x);
    if (ahead.out)  // W RGBA pixels: W / 4 lines of 16 floats
      for (int k = 0; k < W / 4; ++k) __builtin_prefetch(ahead.out + 4 * x + 16 * k, 1);
    const V value = load<V>(shading + x);
    const M usable = lit ? load<V>(lit + x) > zero : (value > imin) & (value < saturation);
    const V unclamped = (value - imin) * inverse_range;
    const V c = min(unclamped, one);
    // The tilt t = −G·(Imax − Imin) = (∇I·S) S − ∇I, ∇I = (gx, gy, 0); or, where the image is
    // flat, the prior. One square root gives both the sine and t's normalisation:
    // N = C·S + sqrt((1 − C²) / |t|²)·t. (C = 1 gives N = S exactly.)
    V ix, iy;
    gradient.at(x, ix, iy);
    const V along = ix * sx + iy * sy;
    const V ox = along * sx - ix, oy = along * sy - iy, oz = along * sz;
    const V length_squared = ox * ox + oy * oy + oz * oz;
    const M tilted = length_squared > flat_squared;
    const V tx = select(tilted, ox, px), ty = select(tilted, oy, py), tz = select(tilted, oz, pz);
    const V scale = simd::sqrt((one - c * c) / select(tilted, length_squared, one));
    const M ok = usable & (tilted | (unclamped >= flat_c_min));
    const V nx = select(ok, c * sx + scale * tx, zero), ny = select(ok, c * sy + scale * ty, zero);
    const V nz = select(ok, c * sz + scale * tz, zero), a = select(ok, one, zero);
    // Plain stores: whole-line non-temporal ones (which skip the read a plain store makes of its
    // line) measured slower here once the source rows were prefetched (one core, 4096²: 22.7
    // against 17.3 ms).
    if (stride == 4 && x + W <= width) {
      store_interleaved4(out + 4 * x, nx, ny, nz, a);
    } else {
      float values[4 * W];
      store_interleaved4(values, nx, ny, nz, a);
      for (int i = 0; i < std::min(W, width - x); ++i)
        std::memcpy(out + std::ptrdiff_t(x + i) * stride, values + 4 * i, 4 * sizeof(float));
    }
  }
}

template <int W>
void sfs_normal_row_kernel(const SfsFormula& f, const GradientRow& row, float* out,
                           std::ptrdiff_t stride, const SfsPrefetch& prefetch) {
  using V = simd::Floats<W>;
  const float* shading = row.channels[0];
  const float* lit = f.lit_from_shading ? nullptr : row.channels[1];
  const int width = row.x1 - row.x0;
  if (row.gx)
    normal_pixels<W>(f, shading, lit, ArrayGradient<V>{row.gx, row.gy}, width, out, stride,
                     prefetch);
  else
    normal_pixels<W>(f, shading, lit, CentralGradient<V>{row.central}, width, out, stride,
                     prefetch);
}

}  // namespace
}  // namespace crease
