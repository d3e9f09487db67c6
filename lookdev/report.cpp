// SPDX-License-Identifier: Apache-2.0
#include "lookdev/report.h"

#include <algorithm>
#include <fstream>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

#include "io/colour.h"
#include "io/colour_program.h"
#include "lookdev/display_lut.h"
#include "lookdev/report_assets.h"
#include "lookdev/report_data.h"
#include "nodes/error.h"

namespace crease::lookdev {
namespace fs = std::filesystem;

namespace {

/// At most this many pixels of the renders measure a lattice view's baked error.
constexpr long long kErrorPixels = 1 << 18;
/// The largest working-space value a view's steps are made exact for: the largest float16 (what
/// an EXR's half channels can hold) at the page's highest exposure, +6 stops.
constexpr double kReportInputLimit = 65504.0 * 64.0;

void write_file(const fs::path& path, const void* bytes, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(bytes), std::streamsize(size));
  out.close();
  if (!out) throw_bad_input(fmt::format("{}: cannot write the lookdev report", path.string()));
}

void write_text(const fs::path& path, const std::string& text) {
  write_file(path, text.data(), text.size());
}

void make_folder(const fs::path& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec)
    throw_bad_input(fmt::format("{}: cannot make the folder: {}", path.string(), ec.message()));
}

nlohmann::ordered_json metrics_json(const ReportMetrics& m) {
  return {{"relative_rmse", report_number(m.relative_rmse)},
          {"psnr_db", report_number(m.psnr_db)},
          {"flip_mean", report_number(m.flip_mean)}};
}

/// The worst baked error of `lut` over the renders' pixels, sampled evenly.
double render_error(const ColourConfig& config, const DisplayLut& lut,
                    const std::vector<ReportCell>& cells) {
  long long pixels = 0;
  for (const ReportCell& c : cells)
    if (c.beauty.channels() >= 3 && !c.beauty.empty()) pixels += c.beauty.bounds().area();
  int step = 1;
  while (pixels / (static_cast<long long>(step) * step) > kErrorPixels) ++step;
  double worst = 0;
  for (const ReportCell& c : cells)
    if (c.beauty.channels() >= 3 && !c.beauty.empty())
      worst = std::max(worst, display_lut_error(config, lut, c.beauty, step));
  return worst;
}

}  // namespace

void write_report(const fs::path& dir, const ReportInput& input) {
  const fs::path report = dir / "report";
  make_folder(report / "cells");
  make_folder(report / "luts");
  for (const ReportAsset& asset : kReportAssets) {
    const std::string name = asset.name;
    write_file(name == "index.html" ? dir / name : report / name, asset.bytes, asset.size);
  }

  const ColourConfig& config = ColourConfig::current();
  std::vector<std::pair<std::string, std::string>> display_views;
  for (const std::string& display : config.displays())
    for (const std::string& view : config.views(display)) display_views.emplace_back(display, view);
  // A view the page can apply step by step as OCIO does is written as its steps; any other is
  // baked into a lattice of a few million OCIO evaluations. The views are made side by side.
  std::vector<nlohmann::ordered_json> baked(display_views.size());
  tbb::parallel_for(0, int(display_views.size()), [&](int index) {
    const auto& [display, view] = display_views[std::size_t(index)];
    nlohmann::ordered_json v{{"display", display}, {"view", view}, {"kind", "identity"},
                             {"file", nullptr},    {"size", 0},    {"axes", nullptr},
                             {"error", nullptr}};
    const std::string file = fmt::format("report/luts/{}.js", index);
    const std::optional<std::vector<ColourStep>> program =
        colour_program(config, {config.working_space(), display, view, -1}, kReportInputLimit);
    if (program && !program->empty()) {
      v["kind"] = "program";
      v["file"] = file;
      v["steps"] = program->size();
      write_text(dir / file,
                 script_call("program",
                             fmt::format("{}, {}", index, script_json(program_json(*program)))));
    } else if (!program) {
      const DisplayLut lut = bake_display_lut(config, display, view, kReportLatticeSize);
      v["error"] = render_error(config, lut, input.cells);
      if (!lut.identity) {
        v["kind"] = "lattice";
        v["file"] = file;
        v["size"] = lut.size;
        v["axes"] = lut.axes;
        write_text(dir / file,
                   script_call("lut", fmt::format("{}, \"{}\"", index, encode_lut(lut))));
      }
    }
    baked[std::size_t(index)] = std::move(v);
  });
  const nlohmann::ordered_json views = baked;

  std::vector<std::string> encoded(input.cells.size());
  tbb::parallel_for(0, int(input.cells.size()), [&](int i) {
    const ReportCell& c = input.cells[std::size_t(i)];
    if (c.beauty.channels() >= 3 && !c.beauty.empty())
      encoded[std::size_t(i)] = encode_rgb(c.beauty);
  });

  nlohmann::ordered_json cells = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < input.cells.size(); ++i) {
    const ReportCell& c = input.cells[i];
    nlohmann::ordered_json j{{"camera", c.camera},   {"lighting", c.lighting},
                             {"variant", c.variant}, {"exr", c.exr},
                             {"error", c.error},     {"width", 0},
                             {"height", 0},          {"pixels", nullptr},
                             {"metrics", nullptr},   {"differences", c.differences}};
    if (!encoded[i].empty()) {
      const std::string file = fmt::format("report/cells/{}.js", i);
      write_text(dir / file, script_call("pixels", fmt::format("{}, \"{}\"", i, encoded[i])));
      j["width"] = c.beauty.bounds().width();
      j["height"] = c.beauty.bounds().height();
      j["pixels"] = file;
    }
    if (c.metrics) j["metrics"] = metrics_json(*c.metrics);
    cells.push_back(j);
  }

  nlohmann::ordered_json lightings = nlohmann::ordered_json::array();
  for (const ReportLighting& l : input.lightings)
    lightings.push_back({{"name", l.name}, {"sweep", l.sweep}, {"step", l.step}});
  nlohmann::ordered_json data{
      {"title", input.title},
      {"command", input.command},
      {"cameras", input.cameras},
      {"variants", input.variants},
      {"lightings", lightings},
      {"reference", input.reference ? nlohmann::ordered_json(*input.reference) : nullptr},
      {"reference_label", input.reference_label},
      {"working_space", config.working_space()},
      {"shaper",
       {{"offset", DisplayLut::kOffset},
        {"top", DisplayLut::kTop},
        {"bottom", DisplayLut::kBottom}}},
      {"views", views},
      {"cells", cells}};
  write_text(report / "data.js", script_call("data", script_json(data)));
}

}  // namespace crease::lookdev
