// SPDX-License-Identifier: Apache-2.0
#include "lookdev/paths.h"

#include <fmt/format.h>

namespace crease::lookdev::paths {

std::string render(const std::string& camera, const std::string& lighting,
                   const std::string& variant) {
  return fmt::format("renders/{}/{}/{}.exr", camera, lighting, variant);
}

std::string difference(const std::string& camera, const std::string& lighting,
                       const std::string& variant, const std::string& kind) {
  return fmt::format("differences/{}/{}/{}.{}.{}", camera, lighting, variant, kind,
                     kind == "flip" ? "png" : "exr");
}

}  // namespace crease::lookdev::paths
