// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>
#include <string>

#include "io/atomic_output.h"
#include "nodes/image/image.h"
#include "renderer/aov.h"
#include "renderer/integrator.h"
#include "renderer/render_scene.h"

namespace crease::renderer {

/// The whole camera image of `scene` (from (0, 0), camera width × height pixels) with
/// `layout.channels()` channels in the layout's order: beauty R, G, B, A, then the AOVs,
/// scene-linear in the working space (ACEScg). `on_pass` is called after each sample pass.
/// Throws as render() does.
Image render_image(const RenderScene& scene, const AovLayout& layout, const RenderOptions& options,
                   const std::function<void(int done, int total)>& on_pass = {});

/// Writes `pixels` (render_image's) as `crease render` writes its EXR: float channels named by
/// `layout.channel_names()`, ZIP compression, the working space as the colour space and
/// `command` as the command line. Throws as write_image() does.
void write_render(AtomicOutput& out, const ConstImageView& pixels, const AovLayout& layout,
                  const std::string& command);

}  // namespace crease::renderer
