// SPDX-License-Identifier: Apache-2.0
#include "nodes/image.h"

#include <cstddef>

namespace crease {

Image::Image(Rect bounds, int channels, float fill)
    : bounds_(bounds.empty() ? Rect{} : bounds), channels_(channels) {
  if (channels < 1) throw_processing("image: needs at least one channel");
  data_.assign(std::size_t(bounds_.area()) * std::size_t(channels), fill);
}

}  // namespace crease
