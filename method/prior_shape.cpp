// SPDX-License-Identifier: Apache-2.0
#include "method/prior_shape.h"

#include <fmt/format.h>

#include "nodes/error.h"

namespace crease {

void refine_prior_shape(const ImageView& normals, const ImageView& depth,
                        const ConstImageView& luminance, const ConstImageView& prior_depth,
                        const ConstImageView& mask, const Camera& camera,
                        const Eigen::Vector3f& light, const IntensityRange& range,
                        const PriorShape& settings, const std::string& what) {
  const Rect frame = luminance.bounds();
  if (Rect::from_size(camera.width, camera.height) != frame)
    throw_bad_input(
        fmt::format("{}: the camera's {}x{} image is not the photo's pixels "
                    "[{},{})x[{},{})",
                    what, camera.width, camera.height, frame.x0, frame.x1, frame.y0, frame.y1));
  if (!prior_depth.bounds().contains(frame))
    throw_bad_input(fmt::format("{}: the prior depth does not cover the photo", what));
  PriorRefinementOptions o;
  o.light = light.cast<double>();
  o.ambient = range.imin;
  o.albedo = range.imax - range.imin;
  o.albedo_sigma = settings.albedo_sigma;
  o.iterations = settings.iterations;
  o.progress = settings.progress;
  try {
    refine_against_prior(normals, depth, luminance, prior_depth, mask, frame, camera.K, o);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::BadInput) throw;
    throw_bad_input(fmt::format("{}: {}", what, e.what()));
  }
}

}  // namespace crease
