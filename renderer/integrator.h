// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>
#include <optional>

#include "nodes/image/image_view.h"
#include "renderer/aov.h"
#include "renderer/render_scene.h"
#include "renderer/sampling.h"

namespace crease::renderer {

/// How direct light is found at each shading point. Mis is the renderer's; the other two exist
/// so that tests can check that all three agree in expectation.
enum class LightSampling {
  Mis,        ///< next-event estimation and BSDF sampling, power heuristic (Veach 1997, §9.2)
  LightOnly,  ///< next-event estimation only (BSDF-sampled rays that reach a light add nothing)
  BsdfOnly,   ///< BSDF sampling only (delta lights, which no BSDF sample can reach, still NEE)
};

struct RenderOptions {
  int frame = 0;      ///< part of every sample's random-number key
  int samples = 0;    ///< per pixel; 0: the scene's
  int max_depth = 0;  ///< scattering events per path; 0: the scene's
  /// Direct lighting only (next-event estimation alone: one shadow ray per light), one sample
  /// at each pixel's centre, no subsurface scattering; `sampling` is ignored.
  bool preview = false;
  LightSampling sampling = LightSampling::Mis;
  std::optional<Sampler> sampler;  ///< nullopt: the scene's
};

/// Renders `region` of the scene's camera image into `out` (which covers it and has
/// layout.channels() channels, in the layout's order): unidirectional path tracing with
/// next-event estimation toward every light at every vertex and multiple importance sampling
/// (power heuristic), Russian roulette
/// after three bounces (survival probability min(0.95, max throughput)), box-filtered pixels
/// (each sample placed within its pixel by the sampler's dimension 0).
///
/// Each sample's random numbers come from (sampler, options.frame, x, y, sample) alone
/// (renderer/sampling.h; renderer/README.md lists which dimension serves what), and the samples
/// of a pixel are summed in order, so the result is the same bits for any region split, tile
/// order or thread count. Every worker thread runs with
/// flush-to-zero and denormals-are-zero (renderer/embree_scene.h).
///
/// `on_pass(done, total)` is called after each pass of one sample per pixel (from the calling
/// thread): the CLI prints its progress line there. No file is read or written here.
void render(const RenderScene& scene, const AovLayout& layout, const RenderOptions& options,
            const Rect& region, const ImageView& out,
            const std::function<void(int done, int total)>& on_pass = {});

}  // namespace crease::renderer
