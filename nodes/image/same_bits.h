// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "nodes/image/image.h"

namespace crease {

/// Whether `a` and `b` cover the same bounds with the same channels and the same bits in every
/// value (so +0 and -0 differ and a NaN equals itself): what a cache keyed on pixels needs.
/// Two empty images are the same whatever their channels.
bool same_bits(const Image& a, const Image& b);

}  // namespace crease
