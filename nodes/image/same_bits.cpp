// SPDX-License-Identifier: Apache-2.0
#include "nodes/image/same_bits.h"

#include <cstring>

namespace crease {

bool same_bits(const Image& a, const Image& b) {
  if (a.empty() && b.empty()) return true;
  // An empty image's data() is null, which memcmp must not be given even for zero bytes.
  return a.bounds() == b.bounds() && a.channels() == b.channels() &&
         std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

}  // namespace crease
