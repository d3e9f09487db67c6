// SPDX-License-Identifier: Apache-2.0
#include "lookdev/lookdev.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/atomic_directory.h"
#include "io/atomic_output.h"
#include "io/colour.h"
#include "io/display_image.h"
#include "io/image_file.h"
#include "io/json_file.h"
#include "lookdev/report.h"
#include "nodes/error.h"
#include "nodes/image/contact_sheet.h"
#include "nodes/image/flip.h"
#include "nodes/image/image.h"
#include "nodes/image/image_error.h"
#include "renderer/render_output.h"
#include "renderer/render_scene.h"

namespace crease::lookdev {
namespace fs = std::filesystem;

std::string paths::render(const std::string& lighting, const std::string& variant) {
  return fmt::format("renders/{}/{}.exr", lighting, variant);
}

namespace {

int passes(const renderer::LookdevFile& file, const LookdevOptions& options) {
  return options.preview ? 1 : (options.samples > 0 ? options.samples : file.scene.scene.samples);
}

/// The display-referred RGB of `pixels` over `region`, clamped to [0, 1]: what a monitor is sent.
Image clamped_display(const ConstImageView& pixels, const Rect& region) {
  Image display = display_image(pixels.cropped(region));
  for (int y = region.y0; y < region.y1; ++y)
    for (int x = region.x0; x < region.x1; ++x)
      for (int c = 0; c < 3; ++c) display.at(x, y, c) = std::clamp(display.at(x, y, c), 0.0f, 1.0f);
  return display;
}

/// A number for JSON: +inf (a PSNR of identical images) as the string "inf".
nlohmann::ordered_json number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

/// What index.html shows of a run: one camera, the rig's entries as lightings (no sweeps), the
/// variants, each render's beauty RGB and, with a reference, its measures against it.
ReportInput report_input(const renderer::LookdevFile& file, const LookdevOptions& options,
                         const std::vector<Image>& renders) {
  ReportInput in;
  in.title = file.inputs.empty() ? "lookdev" : file.inputs.front().filename().string();
  in.command = options.command;
  in.cameras = {"camera"};
  for (const renderer::LookdevVariant& v : file.variants) in.variants.push_back(v.name);
  for (const renderer::LookdevLighting& l : file.rig) in.lightings.push_back({l.name, "", 0});
  in.reference = file.reference;
  if (file.reference) in.reference_label = "variant " + in.variants[std::size_t(*file.reference)];
  const std::size_t columns = file.variants.size();
  for (std::size_t l = 0; l < file.rig.size(); ++l) {
    std::optional<LookdevReference> against;
    if (file.reference) against.emplace(renders[l * columns + std::size_t(*file.reference)]);
    for (std::size_t v = 0; v < columns; ++v) {
      const Image& render = renders[l * columns + v];
      ReportCell cell;
      cell.lighting = int(l);
      cell.variant = int(v);
      cell.exr = paths::render(file.rig[l].name, file.variants[v].name);
      cell.beauty = Image(render.bounds(), 3);
      for (int y = render.bounds().y0; y < render.bounds().y1; ++y)
        for (int x = render.bounds().x0; x < render.bounds().x1; ++x)
          for (int c = 0; c < 3; ++c) cell.beauty.at(x, y, c) = render.at(x, y, c);
      if (against && int(v) != *file.reference) {
        const LookdevDifference d = against->compare(render);
        cell.metrics = ReportMetrics{d.relative_rmse, d.psnr_db, d.flip_mean};
      }
      in.cells.push_back(std::move(cell));
    }
  }
  return in;
}

}  // namespace

LookdevReference::LookdevReference(const ConstImageView& beauty)
    : beauty_(beauty), display_(clamped_display(beauty, beauty.bounds())) {}

LookdevDifference LookdevReference::compare(const ConstImageView& test) const {
  const Rect region = intersect(beauty_.bounds(), test.bounds());
  if (region.empty()) throw_processing("lookdev: the two renders cover no common pixel");
  LookdevDifference d;
  d.relative_rmse = relative_rmse(beauty_, test, region);
  const ConstImageView r = ConstImageView(display_).cropped(region);
  const Image t = clamped_display(test, region);
  d.psnr_db = psnr(r, t, region);
  Image map(region, 1);
  flip(map, r, t, region);
  d.flip_mean = flip_mean(map, region);
  return d;
}

int lookdev_steps(const renderer::LookdevFile& file, const LookdevOptions& options) {
  const int renders = int(file.rig.size() * file.variants.size());
  return 1 + renders * (passes(file, options) + 1) + 1 + (file.reference ? 1 : 0);
}

void run_lookdev(const renderer::LookdevFile& file, const fs::path& dir,
                 const LookdevOptions& options,
                 const std::function<void(const std::string&)>& step) {
  AtomicDirectory folder(dir, paths::kSheet);
  const fs::path out = folder.temporary();
  const renderer::Scene& scene = file.scene.scene;
  const auto geometry = std::make_shared<const renderer::SceneGeometry>(scene.meshes);
  step(fmt::format("built the scene once for {} renders ({} triangles)",
                   file.rig.size() * file.variants.size(), geometry->triangle_count()));

  renderer::RenderOptions render_options;
  render_options.frame = 0;
  render_options.samples = options.samples;
  render_options.preview = options.preview;
  std::vector<Image> renders;  // row by row: rig entry, then variant
  for (const renderer::LookdevLighting& lighting : file.rig) {
    const renderer::AovLayout layout(file.scene.aovs, lighting.lights);
    fs::create_directories(out / fs::path(paths::render(lighting.name, "x")).parent_path());
    for (const renderer::LookdevVariant& variant : file.variants) {
      renderer::Scene s;  // the meshes are in `geometry`
      s.camera = scene.camera;
      s.materials = variant.materials;
      s.lights = lighting.lights;
      s.samples = scene.samples;
      s.max_depth = scene.max_depth;
      const renderer::RenderScene render_scene(s, geometry);
      const std::string label = lighting.name + "/" + variant.name;
      renders.push_back(
          renderer::render_image(render_scene, layout, render_options, [&](int done, int total) {
            step(fmt::format("{} sample pass {}/{}", label, done, total));
          }));
      const std::string name = paths::render(lighting.name, variant.name);
      AtomicOutput exr(out / name, {});
      renderer::write_render(exr, renders.back(), layout, options.command);
      step(fmt::format("wrote {}", name));
    }
  }

  ContactSheetOptions sheet_options;
  sheet_options.columns = int(file.variants.size());
  for (const renderer::LookdevVariant& v : file.variants)
    sheet_options.column_labels.push_back(v.name);
  for (const renderer::LookdevLighting& l : file.rig) sheet_options.row_labels.push_back(l.name);
  const Rect& tile = renders.front().bounds();
  // One font pixel per 128 pixels of tile width, as the demo's sheet.
  sheet_options.label_scale = std::clamp(tile.width() / 128, 1, 64);
  const std::vector<ConstImageView> tiles(renders.begin(), renders.end());
  const Rect bounds =
      contact_sheet_bounds(int(tiles.size()), tile.width(), tile.height(), sheet_options);
  Image sheet(bounds, 3);
  contact_sheet(sheet, tiles, bounds, sheet_options);
  {
    AtomicOutput exr(out / paths::kSheet, {}), png(out / paths::kSheetPng, {});
    write_working_and_display(exr, png, sheet, options.command);
  }
  step(fmt::format("wrote {} and {} ({} rows, {} columns)", paths::kSheet, paths::kSheetPng,
                   file.rig.size(), file.variants.size()));

  if (file.reference) {
    const DisplayView view = default_display_view();
    nlohmann::ordered_json metrics;
    metrics["command"] = options.command;
    metrics["reference"] = file.variants[std::size_t(*file.reference)].name;
    metrics["relative_rmse"] =
        "beauty RGB, scene-linear " + ColourConfig::current().working_space();
    metrics["display"] = view.display;
    metrics["view"] = view.view;
    metrics["psnr"] = "display-referred RGB clamped to [0, 1], peak 1";
    metrics["flip"] = "LDR-FLIP mean, display-referred RGB clamped to [0, 1]";
    metrics["pixels_per_degree"] = kFlipDefaultPixelsPerDegree;
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    const std::size_t columns = file.variants.size();
    const std::size_t reference = std::size_t(*file.reference);
    for (std::size_t l = 0; l < file.rig.size(); ++l) {
      const LookdevReference against(renders[l * columns + reference]);
      for (std::size_t v = 0; v < columns; ++v) {
        // The reference against itself is exactly 0, +inf and 0 (identical images): not measured.
        const LookdevDifference d =
            v == reference ? LookdevDifference{0, std::numeric_limits<double>::infinity(), 0}
                           : against.compare(renders[l * columns + v]);
        rows.push_back({{"lights", file.rig[l].name},
                        {"variant", file.variants[v].name},
                        {"file", paths::render(file.rig[l].name, file.variants[v].name)},
                        {"relative_rmse", number(d.relative_rmse)},
                        {"psnr_db", number(d.psnr_db)},
                        {"flip_mean", number(d.flip_mean)}});
      }
    }
    metrics["renders"] = rows;
    AtomicOutput json(out / paths::kMetrics, {});
    write_json_text(json.temporary(), paths::kMetrics, metrics);
    json.commit();
    step(fmt::format("wrote {} (against variant {})", paths::kMetrics,
                     file.variants[std::size_t(*file.reference)].name));
  }
  write_report(out, report_input(file, options, renders));
  folder.commit();
}

}  // namespace crease::lookdev
