// SPDX-License-Identifier: Apache-2.0
// `crease render SCENE.json -o BEAUTY.exr [--spp N] [--frames SET] [--preview] [--png OUT.png]
// [--aov NAMES]`: path-traced relighting into one multi-channel EXR (scene-linear ACEScg).
#include <fmt/format.h>

#include "cli/runtime/command.h"
#include "cli/runtime/number_checks.h"
#include "cli/runtime/progress.h"
#include "io/colour.h"
#include "io/data_image_file.h"
#include "io/display_image.h"
#include "io/frame_set.h"
#include "io/image_file.h"
#include "io/text_list.h"
#include "method/setting_text.h"
#include "nodes/error.h"
#include "nodes/image/image.h"
#include "renderer/aov.h"
#include "renderer/integrator.h"
#include "renderer/render_output.h"
#include "renderer/render_scene.h"
#include "renderer/scene.h"
#include "renderer/scene_file.h"

namespace crease {
namespace {

struct RenderCommandOptions {
  std::string scene, output, png, frames, aovs;
  int samples = 0;
  bool preview = false;
};

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> names;
  for (const std::string_view name : split_list(text))
    if (!name.empty()) names.emplace_back(name);
  return names;
}

void render_frame(const RenderCommandOptions& o, std::optional<int> frame,
                  const CommandContext& context) {
  const std::string scene_path = frame ? expand_frame_path(o.scene, *frame) : o.scene;
  const std::string output = frame ? expand_frame_path(o.output, *frame) : o.output;
  const std::string png = frame && !o.png.empty() ? expand_frame_path(o.png, *frame) : o.png;
  const std::string label = frame ? fmt::format("frame {} ", *frame) : "";

  renderer::SceneFile file = renderer::read_scene_file(scene_path, frame);
  const renderer::AovLayout layout = [&] {
    try {
      return renderer::AovLayout(o.aovs.empty() ? file.aovs : split_names(o.aovs),
                                 file.scene.lights);
    } catch (const Error& e) {  // the library's words, which the OpenFX node shares
      throw Error(e.kind(), fmt::format("--aov: {}", e.what()));
    }
  }();
  // The EXR and the PNG appear together or not at all.
  AtomicOutput out(output, file.inputs);
  std::optional<AtomicOutput> png_out;
  if (!png.empty()) png_out.emplace(png, file.inputs);
  out.hold();
  if (png_out) png_out->hold();
  const int passes = o.preview ? 1 : (o.samples > 0 ? o.samples : file.scene.samples);
  Progress progress("render", passes + 3, context.quiet);
  progress.step(fmt::format("{}read {} ({} meshes, {} lights)", label, scene_path,
                            file.scene.meshes.size(), file.scene.lights.size()));
  const renderer::RenderScene scene(file.scene);
  std::string levels;  // the levels chosen for an edge length, which the user did not write
  for (const renderer::SceneMesh& m : file.scene.meshes)
    if (m.subdivision.edge_px > 0)
      levels += fmt::format("; {} at level {} for edges of {} px", m.name, m.subdivision.level,
                            m.subdivision.edge_px);
  progress.step(fmt::format("{}built the scene ({} triangles{})", label,
                            scene.geometry().triangle_count(), levels));

  renderer::RenderOptions options;
  options.frame = frame.value_or(0);
  options.samples = o.samples;
  options.preview = o.preview;
  const Image pixels = renderer::render_image(scene, layout, options, [&](int done, int total) {
    progress.step(fmt::format("{}sample pass {}/{}", label, done, total));
  });
  renderer::write_render(out, pixels, layout, context.command_line);
  if (png_out) write_display_image(*png_out, pixels, context.command_line);
  out.release();
  if (png_out) png_out->release();
  progress.step(fmt::format("{}wrote {}{}", label, output, png.empty() ? "" : " and " + png));
}

void run_render(const RenderCommandOptions& o, const CommandContext& context) {
  require_exr_output(o.output, "renders (beauty and AOVs)");
  const std::vector<int> frames = o.frames.empty() ? std::vector<int>{} : parse_frame_set(o.frames);
  if (!frames.empty() && !has_frame_token(o.output))
    throw_bad_input(fmt::format(
        "{}: --frames renders a sequence; the output needs a frame token (####, %04d, $F4, @)",
        o.output));
  if (frames.empty())
    render_frame(o, std::nullopt, context);
  else
    for (int frame : frames) render_frame(o, frame, context);
}

}  // namespace

void add_render_command(CLI::App& app, CommandContext& context) {
  auto o = std::make_shared<RenderCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "render",
      "Path-traced relighting of a scene (SCENE.json) into one multi-channel EXR: beauty RGBA "
      "and AOVs, scene-linear ACEScg");
  sub->add_option("scene", o->scene,
                  std::string(setting_text::kSceneFile) + "; frame tokens with --frames")
      ->required();
  sub->add_option("-o,--output", o->output, "EXR to write (beauty R,G,B,A and the AOVs)")
      ->required();
  sub->add_option("--spp", o->samples,
                  std::string(setting_text::kSamples) + " (default: the scene's \"samples\")")
      ->check(in_range(1, renderer::kMaxSamples));
  sub->add_option("--frames", o->frames,
                  "Frame set (1001-1100, 1-100x2, 1,5,10-20): frame tokens in the paths");
  sub->add_flag("--preview", o->preview, setting_text::kPreview);
  sub->add_option("--png", o->png,
                  "Also write the beauty through the OCIO config's default display view (8-bit)");
  sub->add_option("--aov", o->aovs,
                  "Comma-separated AOVs: albedo, N, Z, diffuse, specular, lights (default: the "
                  "scene's \"aovs\", else all but lights)");
  sub->callback([o, &context] { run_render(*o, context); });
}

}  // namespace crease
