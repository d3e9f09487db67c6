// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <initializer_list>
#include <optional>

#include "nodes/capture/camera.h"
#include "nodes/image/image.h"
#include "plugin/support/clip.h"
#include "plugin/support/coordinates.h"
#include "plugin/support/effect.h"
#include "plugin/support/pixel_views.h"

namespace crease::ofx {

// What several nodes do the same way with their clips.

/// The image of `clip` covering `pixels` (at the render scale, in the clip's pixel aspect
/// ratio; nullopt: the whole image), or an
/// empty one when an optional clip is not connected. Throws BadInput naming a required clip
/// that is not connected.
ClipImage fetch_image(const Effect& effect, const char* clip, const RenderArgs& args,
                      const std::optional<OfxRectI>& pixels, bool required);

/// The width of `clip`'s pixels over their height, as the host says (1 when it does not): a
/// pixel is that many canonical units wide. The output's says how wide a frame of the node's
/// own (a camera's pixels, a file's) is in canonical coordinates.
double pixel_aspect_ratio(const Effect& effect, const char* clip);

/// Throws BadInput naming the clip unless it holds vectors (RGB or RGBA).
void require_vectors(const InputPixels& pixels, const char* clip);

/// Throws BadInput naming the clip unless its pixels are square: a node whose filter has a
/// radius in pixels would otherwise stretch it.
void require_square_pixels(const ClipImage& image);

/// `window` within the bounds of every non-empty view: where a node has data to work on.
Rect covered_region(const Rect& window, std::initializer_list<const ConstImageView*> views);

/// A spatial parameter in full-resolution pixels, at the render scale (rounded).
int scaled_pixels(double pixels, RenderScale scale);

/// `camera` as a proxy render sees it: its image and intrinsics scaled by the render scale
/// (pixel centres stay centres).
Camera scaled_camera(Camera camera, RenderScale scale);

/// The integer factor k of a render scale 1/k (0.5 → 2): effects that compute at full resolution
/// (from files) reduce by it (nodes/image/box_reduce.h). Throws BadInput for a scale that is not
/// 1/k.
int reduction_factor(RenderScale scale);

/// mask × mix over `region` (mask channel 0 clamped to [0, 1]; 1 where there is no mask, 0
/// where the mask image does not reach), or nothing when there is neither a mask nor a mix
/// below 1: the per-pixel weight a node's mask input and mix parameter give.
std::optional<Image> mask_times_mix(const ConstImageView& mask, double mix, const Rect& region);

/// The canonical region of definition of a connected clip, or nullopt.
std::optional<OfxRectD> connected_rod(const Effect& effect, const char* clip, OfxTime time);

}  // namespace crease::ofx
