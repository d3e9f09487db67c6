// SPDX-License-Identifier: Apache-2.0
#pragma once

// Internal to nodes/: a vector of floats as one value, for the few per-pixel loops whose shape
// GCC's vectoriser does not find on its own (several outputs interleaved into pixels, selects
// between them). GCC/Clang vector extensions, not intrinsics: the arithmetic is plain IEEE single
// precision lane by lane (no FMA contraction, -ffp-contract=off; no approximate reciprocals), so
// the results are the bits the scalar expressions give, on every machine and at every width.
// Floats<8> is one AVX register; Floats<16> one AVX-512 register, used only in code compiled for
// x86-64-v4 (GCC splits wider vectors into pieces elsewhere).
//
// Everything here has internal linkage on purpose (the anonymous namespace): kernels that use it
// are compiled once per instruction set (nodes/normals/shape_from_shading_kernel.h), and an inline
// function with external linkage compiled for AVX-512 in one object could be the copy the linker
// keeps for all.

#include <cstring>

#include <immintrin.h>

namespace crease::simd {
namespace {

// W lanes of floats, and of the masks their comparisons give (lanes all ones: true, or zero).
// (GCC drops a vector_size that depends on a template parameter of an alias: one per width.)
template <int W>
struct Vectors;
template <>
struct Vectors<8> {
  using Floats = float __attribute__((vector_size(32)));
  using Masks = int __attribute__((vector_size(32)));
};
template <>
struct Vectors<16> {
  using Floats = float __attribute__((vector_size(64)));
  using Masks = int __attribute__((vector_size(64)));
};
template <int W>
using Floats = typename Vectors<W>::Floats;
template <int W>
using Masks = typename Vectors<W>::Masks;

template <class V>
inline V broadcast(float v) {
  return V{} + v;
}
template <class V>
inline V load(const float* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class V>
inline void store(float* p, V v) {
  std::memcpy(p, &v, sizeof v);
}
template <class M, class V>
inline V select(M m, V a, V b) {
  return m ? a : b;
}
template <class V>
inline V min(V a, V b) {
  return a < b ? a : b;
}
template <class V>
inline V sqrt(V v) {
  V r;  // one vsqrtps: exact, as std::sqrt is (IEEE 754 correctly rounded)
  for (int i = 0; i < int(sizeof v / sizeof(float)); ++i) r[i] = __builtin_sqrtf(v[i]);
  return r;
}

/// Stores four planes of eight values (x, y, z, w of eight pixels) at `out` as eight interleaved
/// pixels x0 y0 z0 w0 x1 ... w7 (unaligned): the two-step unpack leaves one pixel in each 128-bit
/// half, and the halves are stored as they are. Exchanging the halves in registers first (four
/// more cross-lane shuffles, for four 32-byte stores instead of eight 16-byte ones) measured 4-5 %
/// slower on AMD Zen 3, whose shuffle pipe also divides and takes square roots.
inline void store_interleaved4(float* out, Floats<8> x, Floats<8> y, Floats<8> z, Floats<8> w) {
  const Floats<8> xy_lo = __builtin_shufflevector(x, y, 0, 8, 1, 9, 4, 12, 5, 13);
  const Floats<8> xy_hi = __builtin_shufflevector(x, y, 2, 10, 3, 11, 6, 14, 7, 15);
  const Floats<8> zw_lo = __builtin_shufflevector(z, w, 0, 8, 1, 9, 4, 12, 5, 13);
  const Floats<8> zw_hi = __builtin_shufflevector(z, w, 2, 10, 3, 11, 6, 14, 7, 15);
  // Each 128-bit half now one pixel: p0 | p4, p1 | p5, p2 | p6, p3 | p7.
  const Floats<8> pixels[4] = {__builtin_shufflevector(xy_lo, zw_lo, 0, 1, 8, 9, 4, 5, 12, 13),
                               __builtin_shufflevector(xy_lo, zw_lo, 2, 3, 10, 11, 6, 7, 14, 15),
                               __builtin_shufflevector(xy_hi, zw_hi, 0, 1, 8, 9, 4, 5, 12, 13),
                               __builtin_shufflevector(xy_hi, zw_hi, 2, 3, 10, 11, 6, 7, 14, 15)};
  // Intrinsics, not memcpy of halves: GCC 12 merges adjacent halves back into 32-byte stores
  // with the very exchanges this avoids.
  for (int k = 0; k < 4; ++k) {
    _mm_storeu_ps(out + 4 * k, _mm256_castps256_ps128(__m256(pixels[k])));
    _mm_storeu_ps(out + 16 + 4 * k, _mm256_extractf128_ps(__m256(pixels[k]), 1));
  }
}

/// The same for sixteen pixels: x and y zipped into pairs, z and w likewise, then pairs of pairs;
/// with AVX-512 each step is one two-source permute (vpermt2ps), eight in all, then four 64-byte
/// stores.
inline void store_interleaved4(float* out, Floats<16> x, Floats<16> y, Floats<16> z, Floats<16> w) {
  const Floats<16> xy0 =
      __builtin_shufflevector(x, y, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23);
  const Floats<16> xy1 =
      __builtin_shufflevector(x, y, 8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31);
  const Floats<16> zw0 =
      __builtin_shufflevector(z, w, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23);
  const Floats<16> zw1 =
      __builtin_shufflevector(z, w, 8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29, 14, 30, 15, 31);
  store(out,
        __builtin_shufflevector(xy0, zw0, 0, 1, 16, 17, 2, 3, 18, 19, 4, 5, 20, 21, 6, 7, 22, 23));
  store(out + 16, __builtin_shufflevector(xy0, zw0, 8, 9, 24, 25, 10, 11, 26, 27, 12, 13, 28, 29,
                                          14, 15, 30, 31));
  store(out + 32,
        __builtin_shufflevector(xy1, zw1, 0, 1, 16, 17, 2, 3, 18, 19, 4, 5, 20, 21, 6, 7, 22, 23));
  store(out + 48, __builtin_shufflevector(xy1, zw1, 8, 9, 24, 25, 10, 11, 26, 27, 12, 13, 28, 29,
                                          14, 15, 30, 31));
}

}  // namespace
}  // namespace crease::simd
