// SPDX-License-Identifier: Apache-2.0
#include "nodes/normals/shape_from_shading_kernel.h"

namespace crease {

extern const SfsNormalRow sfs_normal_row_avx512;  // nodes/normals/shape_from_shading_avx512.cpp

SfsNormalRow sfs_normal_row(SfsIsa isa) {
  return isa == SfsIsa::avx512 ? sfs_normal_row_avx512 : sfs_normal_row_kernel<8>;
}

SfsIsa sfs_fastest_isa() {
  // x86-64-v4 is these five AVX-512 subsets (spelled out: clang 14 knows no level names here).
  static const SfsIsa isa =
      __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
              __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
              __builtin_cpu_supports("avx512vl")
          ? SfsIsa::avx512
          : SfsIsa::avx2;
  return isa;
}

}  // namespace crease
