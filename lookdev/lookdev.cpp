// SPDX-License-Identifier: Apache-2.0
#include "lookdev/lookdev.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <tbb/task_group.h>

#include "io/atomic_directory.h"
#include "io/atomic_output.h"
#include "io/colour.h"
#include "io/display_image.h"
#include "io/image_file.h"
#include "io/json_file.h"
#include "lookdev/graph.h"
#include "lookdev/paths.h"
#include "lookdev/reference.h"
#include "lookdev/report.h"
#include "nodes/error.h"
#include "nodes/image/contact_sheet.h"
#include "nodes/image/copy_channels.h"
#include "nodes/image/flip.h"
#include "nodes/image/heat_map.h"
#include "nodes/image/image.h"
#include "renderer/render_output.h"
#include "renderer/render_scene.h"
#include "renderer/scene_json.h"

namespace crease::lookdev {
namespace fs = std::filesystem;

namespace {

int passes(const renderer::LookdevFile& file, const LookdevOptions& options) {
  return options.preview ? 1 : (options.samples > 0 ? options.samples : file.scene.scene.samples);
}

std::size_t cell_count(const renderer::LookdevFile& file) {
  return file.cameras.size() * file.rig.size() * file.variants.size();
}

bool has_reference(const renderer::LookdevFile& file) {
  return file.reference || file.reference_images;
}

/// A number for JSON: +inf (a PSNR of identical images) as the string "inf".
nlohmann::ordered_json number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

/// The lookdev folder being written: the cells in ReportInput's order (camera, lighting,
/// variant) and the files made from them.
class LookdevRun {
 public:
  LookdevRun(const renderer::LookdevFile& file, const fs::path& out, const LookdevOptions& options,
             const std::function<void(const std::string&)>& step)
      : file_(file), out_(out), options_(options), step_(step) {
    report_.title = file.inputs.front().filename().string();
    report_.command = options.command;
    for (const renderer::LookdevCamera& c : file.cameras) report_.cameras.push_back(c.name);
    for (const renderer::LookdevVariant& v : file.variants) report_.variants.push_back(v.name);
    for (const renderer::LookdevLighting& l : file.rig)
      report_.lightings.push_back({l.name, l.sweep, l.step});
    if (file.reference) {
      report_.reference = *file.reference;
      report_.reference_label = "variant " + file.variants[std::size_t(*file.reference)].name;
    } else if (file.reference_images) {
      report_.reference_label = "images " + file.reference_images->pattern;
    }
  }

  /// Checks the reference images there are (their size), before anything is rendered.
  void check_reference_images() {
    if (!file_.reference_images) return;
    const Camera& camera = file_.cameras.front().camera;
    for (const renderer::LookdevCamera& c : file_.cameras)
      for (const renderer::LookdevLighting& l : file_.rig) {
        const fs::path path = file_.reference_images->file(c.name, l.name);
        if (!fs::exists(path)) continue;  // noted when the metrics are made
        const Rect b = read_headers(path).at(0).data_window;
        if (b != Rect::from_size(camera.width, camera.height))
          throw_bad_input(fmt::format(
              "{}: the reference image is {}x{} from ({}, {}); the cameras' images are {}x{} "
              "from (0, 0)",
              path.string(), b.width(), b.height(), b.x0, b.y0, camera.width, camera.height));
      }
  }

  void render_all() {
    write_errors_.assign(cell_count(file_), std::string());
    std::vector<std::shared_ptr<const renderer::SceneGeometry>> geometries(file_.geometries.size());
    const renderer::Scene& scene = file_.scene.scene;
    // The camera rays' hits of each geometry, kept from cell to cell: every light and variant on
    // it from one camera finds them there (renderer/primary_hits.h), at most 512 MiB in all.
    std::vector<std::unique_ptr<renderer::PrimaryHits>> hits;
    for (std::size_t g = 0; g < file_.geometries.size(); ++g)
      hits.push_back(std::make_unique<renderer::PrimaryHits>((std::size_t(512) << 20) /
                                                             file_.geometries.size()));
    renderer::RenderOptions render_options;
    render_options.frame = 0;
    render_options.samples = options_.samples;
    render_options.preview = options_.preview;
    for (std::size_t c = 0; c < file_.cameras.size(); ++c)
      for (std::size_t l = 0; l < file_.rig.size(); ++l) {
        const renderer::LookdevLighting& lighting = file_.rig[l];
        const renderer::AovLayout layout(file_.scene.aovs, lighting.lights);
        for (std::size_t v = 0; v < file_.variants.size(); ++v) {
          const renderer::LookdevVariant& variant = file_.variants[v];
          ReportCell cell = new_cell(c, l, v);
          const std::string label =
              fmt::format("{}/{}/{}", file_.cameras[c].name, lighting.name, variant.name);
          try {
            auto& geometry = geometries[std::size_t(variant.geometry)];
            if (!geometry) {
              geometry = std::make_shared<const renderer::SceneGeometry>(
                  file_.geometries[std::size_t(variant.geometry)].meshes);
              say(fmt::format("built {} ({} triangles)",
                              file_.geometries[std::size_t(variant.geometry)].description,
                              geometry->triangle_count()));
            }
            renderer::Scene s = scene;  // with its samples, sampler, adaptive sampling
            s.meshes.clear();           // they are in `geometry`
            s.camera = file_.cameras[c].camera;
            s.materials = variant.materials;
            s.lights = lighting.lights;
            const renderer::RenderScene render_scene(s, geometry);
            render_options.primary_hits = hits[std::size_t(variant.geometry)].get();
            Image render = renderer::render_image(
                render_scene, layout, render_options, [&](int done, int total) {
                  say(fmt::format("{} sample pass {}/{}", label, done, total));
                });
            cell.beauty = Image(render.bounds(), 4);
            copy_channels(cell.beauty, render, render.bounds());  // R, G, B, A
            write_later(std::move(render), layout, cell.exr, report_.cells.size());
          } catch (const std::exception& e) {
            fail(cell, e.what());
          }
          report_.cells.push_back(std::move(cell));
        }
      }
    writes_.wait();
    for (std::size_t i = 0; i < write_errors_.size(); ++i)
      if (!write_errors_[i].empty()) fail(report_.cells[i], write_errors_[i]);
    summary_.renders = int(report_.cells.size());
  }

  /// Each cell's render from the graph's frames, copied into the folder.
  void load_all(const fs::path& graph) {
    const LookdevGraphPaths frames(graph);
    for (std::size_t c = 0; c < file_.cameras.size(); ++c)
      for (std::size_t l = 0; l < file_.rig.size(); ++l)
        for (std::size_t v = 0; v < file_.variants.size(); ++v) {
          ReportCell cell = new_cell(c, l, v);
          const fs::path source = frames.render(lookdev_frame(file_, int(c), int(l), int(v)));
          try {
            if (!fs::exists(source))
              throw_processing(
                  fmt::format("{}: no such render (frame {} of {} has not run)", source.string(),
                              lookdev_frame(file_, int(c), int(l), int(v)), graph.string()));
            const ImageFile render = read_image(source, {"R,G,B,A", ""});
            cell.beauty = Image(render.pixels.bounds(), 4);
            copy_channels(cell.beauty, render.pixels, render.pixels.bounds());
            fs::create_directories((out_ / cell.exr).parent_path());
            fs::copy_file(source, out_ / cell.exr);
            say(fmt::format("read {}", source.string()));
          } catch (const std::exception& e) {
            fail(cell, e.what());
          }
          report_.cells.push_back(std::move(cell));
        }
    summary_.renders = int(report_.cells.size());
  }

  void contact_sheet() {
    ContactSheetOptions sheet_options;
    sheet_options.columns = int(file_.variants.size());
    sheet_options.column_labels = report_.variants;
    for (const renderer::LookdevCamera& c : file_.cameras)
      for (const renderer::LookdevLighting& l : file_.rig)
        sheet_options.row_labels.push_back(file_.cameras.size() > 1 ? c.name + " " + l.name
                                                                    : l.name);
    const Camera& camera = file_.cameras.front().camera;
    const Rect tile = Rect::from_size(camera.width, camera.height);
    const Image black(tile, 3);  // a failed render's tile
    std::vector<ConstImageView> tiles;
    for (const ReportCell& cell : report_.cells)
      tiles.push_back(cell.error.empty() ? ConstImageView(cell.beauty) : ConstImageView(black));
    // One font pixel per 128 pixels of tile width, as the demo's sheet.
    sheet_options.label_scale = std::clamp(tile.width() / 128, 1, 64);
    const Rect bounds =
        contact_sheet_bounds(int(tiles.size()), tile.width(), tile.height(), sheet_options);
    Image sheet(bounds, 3);
    crease::contact_sheet(sheet, tiles, bounds, sheet_options);
    AtomicOutput exr(out_ / paths::kSheet, {}), png(out_ / paths::kSheetPng, {});
    write_working_and_display(exr, png, sheet, options_.command);
    say(fmt::format("wrote {} and {} ({} rows, {} columns)", paths::kSheet, paths::kSheetPng,
                    sheet_options.row_labels.size(), file_.variants.size()));
  }

  void metrics() {
    if (!has_reference(file_)) return;
    const DisplayView view = default_display_view();
    nlohmann::ordered_json metrics;
    metrics["command"] = options_.command;
    if (file_.reference)
      metrics["reference"] = file_.variants[std::size_t(*file_.reference)].name;
    else
      metrics["reference_images"] = file_.reference_images->pattern;
    metrics["relative_rmse"] =
        "beauty RGB, scene-linear " + ColourConfig::current().working_space();
    metrics["display"] = view.display;
    metrics["view"] = view.view;
    metrics["psnr"] = "display-referred RGB clamped to [0, 1], peak 1";
    metrics["flip"] = "LDR-FLIP mean, display-referred RGB clamped to [0, 1]";
    metrics["pixels_per_degree"] = kFlipDefaultPixelsPerDegree;
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    const std::size_t columns = file_.variants.size();
    for (std::size_t row = 0; row * columns < report_.cells.size(); ++row) {
      const ReportCell& first = report_.cells[row * columns];
      const std::string& camera = file_.cameras[std::size_t(first.camera)].name;
      const std::string& lighting = file_.rig[std::size_t(first.lighting)].name;
      const std::optional<Image> given = reference_image(camera, lighting);
      const Image* reference =
          file_.reference ? &report_.cells[row * columns + std::size_t(*file_.reference)].beauty
                          : (given ? &*given : nullptr);
      const bool usable = reference && reference->channels() > 0;
      if (!usable && file_.reference)
        summary_.notes.push_back(
            fmt::format("{} {}: the reference variant's render failed, so its row has no metrics",
                        camera, lighting));
      std::optional<LookdevReference> against;
      if (usable) against.emplace(*reference);
      for (std::size_t v = 0; v < columns; ++v) {
        ReportCell& cell = report_.cells[row * columns + v];
        nlohmann::ordered_json entry{
            {"camera", camera}, {"lights", lighting}, {"variant", file_.variants[v].name}};
        if (!cell.error.empty()) {
          entry["status"] = "failed";
          entry["error"] = cell.error;
        } else {
          entry["status"] = "ok";
          entry["file"] = cell.exr;
          if (against && file_.reference && v == std::size_t(*file_.reference)) {
            // The reference against itself is exactly 0, +inf and 0: not measured.
            entry["relative_rmse"] = 0.0;
            entry["psnr_db"] = number(std::numeric_limits<double>::infinity());
            entry["flip_mean"] = 0.0;
          } else if (against) {
            LookdevDifferenceImages images;
            const LookdevDifference d = against->compare(cell.beauty, &images);
            cell.metrics = ReportMetrics{d.relative_rmse, d.psnr_db, d.flip_mean};
            entry["relative_rmse"] = number(d.relative_rmse);
            entry["psnr_db"] = number(d.psnr_db);
            entry["flip_mean"] = number(d.flip_mean);
            write_differences(cell, camera, lighting, file_.variants[v].name, images);
            nlohmann::ordered_json files;
            for (const auto& [kind, name] : cell.differences) files[kind] = name;
            entry["differences"] = files;
          }
        }
        rows.push_back(entry);
      }
    }
    metrics["renders"] = rows;
    AtomicOutput json(out_ / paths::kMetrics, {});
    write_json_text(json.temporary(), paths::kMetrics, metrics);
    json.commit();
    say(fmt::format("wrote {} and the differences (against {})", paths::kMetrics,
                    report_.reference_label));
  }

  void report() {
    write_report(out_, report_);
    say(fmt::format("wrote {}", paths::kReport));
  }

  LookdevSummary summary() const { return summary_; }

 private:
  /// step_, from whichever thread: the writes report from theirs.
  void say(const std::string& what) {
    const std::lock_guard lock(mutex_);
    step_(what);
  }

  /// Writes cell `index`'s render while the next ones render: zip-compressing an EXR of every
  /// AOV takes about as long as a preview render, and runs beside it on the same threads.
  void write_later(Image render, const renderer::AovLayout& layout, const std::string& name,
                   std::size_t index) {
    writes_.run(
        [this, render = std::make_shared<const Image>(std::move(render)), layout, name, index] {
          try {
            fs::create_directories((out_ / name).parent_path());
            AtomicOutput exr(out_ / name, {});
            renderer::write_render(exr, *render, layout, options_.command);
            say(fmt::format("wrote {}", name));
          } catch (const std::exception& e) {
            const std::lock_guard lock(mutex_);
            write_errors_[index] = e.what();
          }
        });
  }

  ReportCell new_cell(std::size_t c, std::size_t l, std::size_t v) const {
    ReportCell cell;
    cell.camera = int(c), cell.lighting = int(l), cell.variant = int(v);
    cell.exr = paths::render(file_.cameras[c].name, file_.rig[l].name, file_.variants[v].name);
    return cell;
  }

  void fail(ReportCell& cell, const std::string& error) {
    say(fmt::format("{} failed: {}", cell.exr, error));
    cell.error = error;
    cell.exr.clear();
    ++summary_.failed;
  }

  /// The given reference image for a camera and condition, or none (with a note) when it is not
  /// there.
  std::optional<Image> reference_image(const std::string& camera, const std::string& lighting) {
    if (!file_.reference_images) return std::nullopt;
    const fs::path path = file_.reference_images->file(camera, lighting);
    if (!fs::exists(path)) {
      summary_.notes.push_back(
          fmt::format("{} {}: no reference image {}, so its row has no metrics", camera, lighting,
                      path.string()));
      return std::nullopt;
    }
    return *renderer::scene_json::read_texture(path, true).image;
  }

  void write_differences(ReportCell& cell, const std::string& camera, const std::string& lighting,
                         const std::string& variant, const LookdevDifferenceImages& images) {
    auto name = [&](const char* kind) {
      return paths::difference(camera, lighting, variant, kind);
    };
    fs::create_directories((out_ / name("flip")).parent_path());
    for (const auto& [kind, image] :
         {std::pair<const char*, const Image*>{"absolute", &images.absolute},
          {"relative", &images.relative}}) {
      ImageHeader header;
      header.data_window = header.display_window = image->bounds();
      header.channel_names = {"R", "G", "B"};
      header.colorspace = ColourConfig::current().working_space();
      WriteOptions write;
      write.type = PixelType::Half;  // for looking at: half the size, 3 significant digits
      write.compression = "zip";
      write.command = options_.command;
      AtomicOutput exr(out_ / name(kind), {});
      write_image(exr, *image, header, write);
      cell.differences[kind] = name(kind);
    }
    const Image heat = heat_map_with_scale(images.flip, "LDR-FLIP");
    ImageHeader header;
    header.data_window = header.display_window = heat.bounds();
    header.channel_names = {"R", "G", "B"};
    header.colorspace = "sRGB - Display";
    WriteOptions write;
    write.type = PixelType::UInt8;
    write.command = options_.command;
    AtomicOutput png(out_ / name("flip"), {});
    write_image(png, heat, header, write);
    cell.differences["flip"] = name("flip");
  }

  const renderer::LookdevFile& file_;
  fs::path out_;
  const LookdevOptions& options_;
  const std::function<void(const std::string&)>& step_;
  ReportInput report_;
  LookdevSummary summary_;
  tbb::task_group writes_;
  std::mutex mutex_;                       ///< serialises step_ between the writes and the rest
  std::vector<std::string> write_errors_;  ///< by cell (sized before the writes start)
};

}  // namespace

int lookdev_steps(const renderer::LookdevFile& file, const LookdevOptions& options) {
  const int renders = int(cell_count(file));
  const int making = options.renders_from_graph.empty()
                         ? int(file.geometries.size()) + renders * (passes(file, options) + 1)
                         : renders;
  return making + 1 + (has_reference(file) ? 1 : 0) + 1;
}

LookdevSummary run_lookdev(const renderer::LookdevFile& file, const fs::path& dir,
                           const LookdevOptions& options,
                           const std::function<void(const std::string&)>& step) {
  AtomicDirectory folder(dir, paths::kReport);
  LookdevRun run(file, folder.temporary(), options, step);
  run.check_reference_images();
  if (options.renders_from_graph.empty())
    run.render_all();
  else
    run.load_all(options.renders_from_graph);
  run.contact_sheet();
  run.metrics();
  run.report();
  folder.commit();
  return run.summary();
}

}  // namespace crease::lookdev
