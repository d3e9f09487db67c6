// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>
#include <optional>

#include "nodes/image/image_view.h"
#include "renderer/aov.h"
#include "renderer/primary_hits.h"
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
  std::optional<Sampler> sampler;    ///< nullopt: the scene's; preview: independent numbers
  std::optional<Adaptive> adaptive;  ///< nullopt: the scene's; ignored in preview
  /// Where the camera rays' hits are kept between renders of the same geometry and camera
  /// (renderer/primary_hits.h); null: traced every time.
  PrimaryHits* primary_hits = nullptr;
};

/// What a render did.
struct RenderStats {
  long long samples = 0;  ///< camera samples traced over the region (adaptive: fewer)
  long long reused = 0;   ///< of those, the ones whose hits came from primary_hits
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
/// Adaptive sampling (the scene's Adaptive, or options.adaptive): after each pass, every pixel
/// that has taken at least min_samples and whose error estimate is within the threshold stops;
/// its sums become means by its own count, so all its AOVs stay consistent with its beauty. The
/// decision looks at the pixel's own samples alone, so the image does not depend on the region
/// split or the thread count either. Needs the beauty in the layout (it always is).
///
/// `on_pass(done, total)` is called after each pass of one sample per pixel (from the calling
/// thread): the CLI prints its progress line there. No file is read or written here.
RenderStats render(const RenderScene& scene, const AovLayout& layout, const RenderOptions& options,
                   const Rect& region, const ImageView& out,
                   const std::function<void(int done, int total)>& on_pass = {});

}  // namespace crease::renderer
