// SPDX-License-Identifier: Apache-2.0
// `crease info FILE...`: what a file holds, per subimage, as text or JSON.
#include <cstdio>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/runtime/command.h"
#include "io/colour.h"
#include "io/image_file.h"

namespace crease {
namespace {

struct InfoOptions {
  std::vector<std::string> files;
  bool json = false;
};

nlohmann::json rect_json(const Rect& r) {
  return {{"x0", r.x0}, {"y0", r.y0}, {"x1", r.x1}, {"y1", r.y1}};
}

std::string rect_text(const Rect& r) {
  return fmt::format("{}x{} at ({}, {})", r.width(), r.height(), r.x0, r.y0);
}

nlohmann::json describe(const std::string& file) {
  const ColourConfig& config = ColourConfig::current();
  nlohmann::json parts = nlohmann::json::array();
  for (const ImageHeader& h : read_headers(file)) {
    nlohmann::json channels = nlohmann::json::array();
    for (std::size_t c = 0; c < h.channel_names.size(); ++c)
      channels.push_back({{"name", h.channel_names[c]}, {"type", to_string(h.channel_types[c])}});
    nlohmann::json metadata = nlohmann::json::object();
    for (const OIIO::ParamValue& p : h.metadata) metadata[p.name().string()] = p.get_string(64);
    parts.push_back({{"name", h.subimage_name},
                     {"format", h.format},
                     {"data_window", rect_json(h.data_window)},
                     {"display_window", rect_json(h.display_window)},
                     {"channels", channels},
                     {"colorspace_declared", h.colorspace},
                     {"colorspace", input_colourspace(config, h, file)},
                     {"tiles", h.tile_width > 0 ? nlohmann::json{h.tile_width, h.tile_height}
                                                : nlohmann::json(nullptr)},
                     {"metadata", metadata}});
  }
  return {{"file", file}, {"subimages", parts}};
}

void print_text(const nlohmann::json& info) {
  const auto& parts = info["subimages"];
  fmt::print("{}: {}, {} subimage{}\n", info["file"].get<std::string>(),
             parts[0]["format"].get<std::string>(), parts.size(), parts.size() == 1 ? "" : "s");
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const auto& p = parts[i];
    auto rect = [](const nlohmann::json& r) {
      return rect_text({r["x0"], r["y0"], r["x1"], r["y1"]});
    };
    std::string name = p["name"].get<std::string>();
    fmt::print("  [{}]{}\n", i, name.empty() ? "" : " \"" + name + "\"");
    fmt::print("    data window     {}\n", rect(p["data_window"]));
    fmt::print("    display window  {}\n", rect(p["display_window"]));
    std::vector<std::string> channels;
    for (const auto& c : p["channels"])
      channels.push_back(
          fmt::format("{} ({})", c["name"].get<std::string>(), c["type"].get<std::string>()));
    fmt::print("    channels        {}: {}\n", channels.size(), fmt::join(channels, ", "));
    std::string declared = p["colorspace_declared"];
    fmt::print("    colour space    {}{}\n", p["colorspace"].get<std::string>(),
               declared.empty() ? " (not declared; Crease's default for this type)" : "");
    fmt::print("    storage         {}\n",
               p["tiles"].is_null() ? std::string("scanlines")
                                    : fmt::format("tiles {}x{}", p["tiles"][0].get<int>(),
                                                  p["tiles"][1].get<int>()));
    for (const auto& [key, value] : p["metadata"].items())
      fmt::print("    {:<15} {}\n", key, value.get<std::string>());
  }
}

}  // namespace

void add_info_command(CLI::App& app, CommandContext&) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* sub = app.add_subcommand(
      "info", "Channels, windows, types, colour space and metadata of image files");
  sub->add_option("files", options->files, "Image files")->required();
  sub->add_flag("--json", options->json, "One JSON document on stdout, for scripts");
  sub->callback([options] {
    nlohmann::json all = nlohmann::json::array();
    for (const std::string& f : options->files) {
      nlohmann::json info = describe(f);
      if (options->json)
        all.push_back(info);
      else
        print_text(info);
    }
    if (options->json) fmt::print("{}\n", (all.size() == 1 ? all[0] : all).dump(2));
  });
}

}  // namespace crease
