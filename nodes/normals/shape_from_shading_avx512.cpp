// SPDX-License-Identifier: Apache-2.0
// Compiled for x86-64-v4 (nodes/CMakeLists.txt); called only where the CPU has it.
#include "nodes/normals/shape_from_shading_kernel.h"

namespace crease {

extern const SfsNormalRow sfs_normal_row_avx512;
const SfsNormalRow sfs_normal_row_avx512 = sfs_normal_row_kernel<16>;

}  // namespace crease
