// SPDX-License-Identifier: Apache-2.0
#include "method/formula_refinement.h"

namespace crease {

void refine_formula_normals(const ImageView& normals, const ConstImageView& formula,
                            const ConstImageView& luminance, const ConstImageView& mask,
                            const Eigen::Vector3f& light, const IntensityRange& range,
                            const FormulaRefinement& settings) {
  SfsRefinementOptions o;
  o.light = light.cast<double>();
  o.ambient = range.imin;
  o.albedo = range.imax - range.imin;
  o.iterations = settings.iterations;
  o.contour = settings.silhouette ? kSilhouetteContourWeight : 0.0;
  o.progress = settings.progress;
  refine_shape_from_shading(normals, formula, luminance, mask, luminance.bounds(), o);
}

}  // namespace crease
