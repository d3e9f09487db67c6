// SPDX-License-Identifier: Apache-2.0
#pragma once

// Internal to nodes/: eight floats as one value, for the few per-pixel loops whose shape GCC's
// vectoriser does not find on its own (several outputs interleaved into pixels, selects between
// them). GCC/Clang vector extensions, not intrinsics: the arithmetic is plain IEEE single
// precision lane by lane (no FMA contraction, -ffp-contract=off; no approximate reciprocals), so
// the results are the bits the scalar expressions give, on every machine. With -march=x86-64-v3
// a Float8 is one AVX register.

#include <cmath>
#include <cstring>

namespace crease::simd {

using Float8 = float __attribute__((vector_size(32)));
using Mask8 = int __attribute__((vector_size(32)));  ///< lanes all ones (true) or zero (false)

inline Float8 broadcast(float v) {
  return Float8{} + v;
}
inline Float8 load(const float* p) {
  Float8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store(float* p, Float8 v) {
  std::memcpy(p, &v, sizeof v);
}
inline Float8 select(Mask8 m, Float8 a, Float8 b) {
  return m ? a : b;
}
inline Float8 min(Float8 a, Float8 b) {
  return a < b ? a : b;
}
inline Float8 sqrt(Float8 v) {
  Float8 r;  // one vsqrtps: exact, as std::sqrt is (IEEE 754 correctly rounded)
  for (int i = 0; i < 8; ++i) r[i] = std::sqrt(v[i]);
  return r;
}

/// Four planes of eight values (x, y, z, w of eight pixels) as eight interleaved pixels
/// x0 y0 z0 w0 x1 ... w7, in four vectors: a 4×8 transpose in twelve in-lane shuffles and
/// 128-bit moves (the two-step unpack, then halves exchanged).
inline void interleave4(Float8 x, Float8 y, Float8 z, Float8 w, Float8 out[4]) {
  const Float8 xy_lo = __builtin_shufflevector(x, y, 0, 8, 1, 9, 4, 12, 5, 13);
  const Float8 xy_hi = __builtin_shufflevector(x, y, 2, 10, 3, 11, 6, 14, 7, 15);
  const Float8 zw_lo = __builtin_shufflevector(z, w, 0, 8, 1, 9, 4, 12, 5, 13);
  const Float8 zw_hi = __builtin_shufflevector(z, w, 2, 10, 3, 11, 6, 14, 7, 15);
  // Each 128-bit half now one pixel: p0 | p4, p1 | p5, p2 | p6, p3 | p7.
  const Float8 p04 = __builtin_shufflevector(xy_lo, zw_lo, 0, 1, 8, 9, 4, 5, 12, 13);
  const Float8 p15 = __builtin_shufflevector(xy_lo, zw_lo, 2, 3, 10, 11, 6, 7, 14, 15);
  const Float8 p26 = __builtin_shufflevector(xy_hi, zw_hi, 0, 1, 8, 9, 4, 5, 12, 13);
  const Float8 p37 = __builtin_shufflevector(xy_hi, zw_hi, 2, 3, 10, 11, 6, 7, 14, 15);
  out[0] = __builtin_shufflevector(p04, p15, 0, 1, 2, 3, 8, 9, 10, 11);
  out[1] = __builtin_shufflevector(p26, p37, 0, 1, 2, 3, 8, 9, 10, 11);
  out[2] = __builtin_shufflevector(p04, p15, 4, 5, 6, 7, 12, 13, 14, 15);
  out[3] = __builtin_shufflevector(p26, p37, 4, 5, 6, 7, 12, 13, 14, 15);
}

}  // namespace crease::simd
