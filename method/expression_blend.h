// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "io/examples_file.h"
#include "io/weights_file.h"
#include "nodes/image/image_view.h"

namespace crease {

/// What a blend of an expression space with a set of weights reads and how it weights it:
/// shared by `crease blend` and the DetailBlend node, so both blend the same maps the same way.
struct BlendPlan {
  /// The examples some weight vector weights, in the set's order: only their maps are read.
  std::vector<std::size_t> used;
  /// Per region weights (one vector per region of the set), else the whole-face vector alone.
  bool regional = false;
  /// Each vector's weights of the `used` maps (Weights' [0] is the neutral's and has no map).
  std::vector<std::vector<float>> weights;
};

/// The plan for `weights` over `set`. Throws BadInput naming `weights_file` and `set.file` when
/// regional weights do not match the set's regions (their count, or a region's mask).
BlendPlan plan_blend(const ExampleSet& set, const Weights& weights,
                     const std::string& weights_file);

/// Throws BadInput naming `examples_file` unless the region masks sum to 1 over `window`
/// (within 0.01, the quantization of 8-bit soft masks) where they are non-zero.
void check_region_masks(std::span<const ConstImageView> masks, const Rect& window,
                        const std::string& examples_file);

/// The files a plan blends, read: the difference maps of `plan.used` (read_detail, in that order)
/// and, for a regional plan, the set's region masks, checked by check_region_masks over the set's
/// data window. The views point into the images, which stay where they are when this is moved.
struct BlendInputs {
  std::vector<ImageFile> maps;
  std::vector<Image> masks;
  std::vector<ConstImageView> map_views, mask_views;
};

/// Reads what `plan` blends from `set` (whose file is `examples_file`, for messages); calls
/// `on_read(file)` after each file, for progress. Throws what read_detail and read_region_mask
/// throw, and BadInput when the masks do not sum to 1.
BlendInputs read_blend_inputs(const ExampleSet& set, const BlendPlan& plan,
                              const std::string& examples_file,
                              const std::function<void(const std::string& file)>& on_read = {});

/// The blend over `region` (nodes/detail/blend_detail.h): `maps[k]` is example `plan.used[k]`'s
/// difference map; `masks` the set's region masks (regional plans only).
void blend_examples(const ImageView& dst, const BlendPlan& plan,
                    std::span<const ConstImageView> maps, std::span<const ConstImageView> masks,
                    const Rect& region);

}  // namespace crease
