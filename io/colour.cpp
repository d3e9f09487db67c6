// SPDX-License-Identifier: Apache-2.0
#include "io/colour.h"

#include <algorithm>
#include <cstdlib>
#include <mutex>

#include <dlfcn.h>
#include <fmt/format.h>

#include "io/colour_processor.h"
#include "nodes/error.h"
#include "nodes/image/copy_channels.h"
#include "nodes/image/parallel.h"

namespace OCIO = OCIO_NAMESPACE;

namespace crease {
namespace fs = std::filesystem;

namespace {

// The shipped config, relative to the binary holding this code (the crease program, the OFX
// bundle's shared object or the Python package's extension module), then in the source tree for
// uninstalled builds.
fs::path shipped_config() {
  Dl_info info{};
  std::vector<fs::path> candidates;
  if (::dladdr(reinterpret_cast<void*>(&shipped_config), &info) && info.dli_fname) {
    fs::path dir = fs::absolute(info.dli_fname).parent_path();
    candidates.push_back(dir / "../share/crease/ocio_config/config.ocio");  // bin/crease
    candidates.push_back(dir / "../Resources/ocio_config/config.ocio");     // OFX bundle
    candidates.push_back(dir / "ocio_config/config.ocio");                  // Python package
  }
  candidates.push_back(fs::path(CREASE_SOURCE_DIR) / "ocio_config/config.ocio");
  for (const fs::path& p : candidates)
    if (std::error_code ec; fs::exists(p, ec)) return fs::weakly_canonical(p);
  throw_bad_input("the shipped OCIO config (ocio_config/config.ocio) is missing; set $OCIO");
}

std::shared_ptr<const ColourConfig::Impl> load(const fs::path& path) {
  try {
    auto impl = std::make_shared<ColourConfig::Impl>();
    impl->config = OCIO::Config::CreateFromFile(path.c_str());
    impl->config->validate();
    return impl;
  } catch (const OCIO::Exception& e) {
    throw_bad_input(fmt::format("{}: not a valid OCIO config: {}", path.string(), e.what()));
  }
}

}  // namespace

std::shared_ptr<const ColourConfig> ColourConfig::from_file(const fs::path& path) {
  return std::shared_ptr<const ColourConfig>(new ColourConfig(path, load(path)));
}

const ColourConfig& ColourConfig::current() {
  static std::shared_ptr<const ColourConfig> config;
  static std::once_flag once;
  std::call_once(once, [] {
    const char* env = std::getenv("OCIO");
    config = from_file(env && *env ? fs::path(env) : shipped_config());
  });
  return *config;
}

std::string ColourConfig::resolve(const std::string& name) const {
  const auto& c = impl_->config;
  if (OCIO::ConstColorSpaceRcPtr cs = c->getColorSpace(name.c_str())) return cs->getName();
  throw_bad_input(fmt::format("unknown colour space '{}'; {} knows: {}", name, path_.string(),
                              fmt::join(colour_spaces(), ", ")));
}

bool ColourConfig::is_data(const std::string& name) const {
  return impl_->config->getColorSpace(resolve(name).c_str())->isData();
}

std::array<float, 3> ColourConfig::luma() const {
  double rgb[3];
  impl_->config->getDefaultLumaCoefs(rgb);
  return {float(rgb[0]), float(rgb[1]), float(rgb[2])};
}

std::vector<std::string> ColourConfig::colour_spaces() const {
  const auto& c = impl_->config;
  std::vector<std::string> names;
  for (int i = 0; i < c->getNumColorSpaces(OCIO::SEARCH_REFERENCE_SPACE_ALL, OCIO::COLORSPACE_ALL);
       ++i)
    names.push_back(
        c->getColorSpaceNameByIndex(OCIO::SEARCH_REFERENCE_SPACE_ALL, OCIO::COLORSPACE_ALL, i));
  return names;
}

std::vector<std::string> ColourConfig::displays() const {
  std::vector<std::string> names;
  for (int i = 0; i < impl_->config->getNumDisplays(); ++i)
    names.push_back(impl_->config->getDisplay(i));
  return names;
}

std::vector<std::string> ColourConfig::views(const std::string& display) const {
  std::vector<std::string> names;
  for (int i = 0; i < impl_->config->getNumViews(display.c_str()); ++i)
    names.push_back(impl_->config->getView(display.c_str(), i));
  return names;
}

std::string ColourConfig::display_colourspace(const std::string& display,
                                              const std::string& view) const {
  std::vector<std::string> known = displays();
  if (std::find(known.begin(), known.end(), display) == known.end())
    throw_bad_input(fmt::format("unknown display '{}'; {} has: {}", display, path_.string(),
                                fmt::join(known, ", ")));
  std::vector<std::string> known_views = views(display);
  if (std::find(known_views.begin(), known_views.end(), view) == known_views.end())
    throw_bad_input(fmt::format("display '{}' has no view '{}'; {} gives it: {}", display, view,
                                path_.string(), fmt::join(known_views, ", ")));
  std::string space = impl_->config->getDisplayViewColorSpaceName(display.c_str(), view.c_str());
  if (space == OCIO::OCIO_VIEW_USE_DISPLAY_NAME) space = display;
  return resolve(space);
}

namespace {

// Colour channels are R, G, B, A or Y, alone or as the last part of a layer name ("diffuse.R").
// Anything else (N.x, P.y, Z, depth, mask...) is data whatever the file declares for its colour.
bool holds_colour(const std::vector<std::string>& channel_names) {
  if (channel_names.empty()) return true;
  for (const std::string& name : channel_names) {
    std::string base = name.substr(name.rfind('.') == std::string::npos ? 0 : name.rfind('.') + 1);
    for (const char* colour : {"R", "G", "B", "A", "Y"})
      if (base == colour) return true;
  }
  return false;
}

}  // namespace

std::string input_colourspace(const ColourConfig& config, const ImageHeader& header,
                              const std::string& file, const std::string& override) {
  if (!override.empty()) return config.resolve(override);
  if (!holds_colour(header.channel_names)) return config.data_space();
  if (!header.colorspace.empty()) {
    if (!config.impl().config->getColorSpace(header.colorspace.c_str()))
      throw_bad_input(fmt::format(
          "{}: declares its colour space as '{}', which {} does not know (it knows: {}); state "
          "the file's colour space instead (--colorspace, or --from for convert)",
          file, header.colorspace, config.path().string(),
          fmt::join(config.colour_spaces(), ", ")));
    return config.resolve(header.colorspace);
  }
  bool integer = !header.channel_types.empty() && (header.channel_types[0] == PixelType::UInt8 ||
                                                   header.channel_types[0] == PixelType::UInt16);
  return integer ? config.resolve("sRGB - Texture") : config.working_space();
}

OCIO::ConstProcessorRcPtr colour_processor(const ColourConfig& config,
                                           const ColourTransformOptions& options) {
  const auto& ocio = config.impl().config;
  const std::string from = config.resolve(options.from);
  if (config.is_data(from)) return nullptr;
  try {
    OCIO::ConstProcessorRcPtr processor;
    if (!options.view.empty()) {
      auto dv = OCIO::DisplayViewTransform::Create();
      dv->setSrc(from.c_str());
      dv->setDisplay(options.to.c_str());
      dv->setView(options.view.c_str());
      processor = ocio->getProcessor(dv);
    } else {
      const std::string to = config.resolve(options.to);
      if (config.is_data(to) || from == to) return nullptr;
      processor = ocio->getProcessor(from.c_str(), to.c_str());
    }
    return processor->isNoOp() ? nullptr : processor;
  } catch (const OCIO::Exception& e) {
    throw_colour_transform_error(options, e);
  }
}

void throw_colour_transform_error(const ColourTransformOptions& options, const OCIO::Exception& e) {
  throw_bad_input(fmt::format("colour transform '{}' to '{}'{}: {}", options.from, options.to,
                              options.view.empty() ? "" : " view '" + options.view + "'",
                              e.what()));
}

void convert_colour(const ColourConfig& config, const ImageView& dst, const ConstImageView& src,
                    const Rect& region, const ColourTransformOptions& options) {
  require_covers(dst, region, "convert_colour", "destination");
  require_covers(src, region, "convert_colour", "source");
  if (dst.channels() != src.channels())
    throw_processing("convert_colour: source and destination channel counts differ");
  if (options.alpha_channel < -1 || options.alpha_channel >= src.channels())
    throw_processing("convert_colour: the alpha channel is not one of the image's channels");
  const OCIO::ConstProcessorRcPtr processor = colour_processor(config, options);
  if (!processor) {
    copy_channels(dst, src, region);
    return;
  }
  OCIO::ConstCPUProcessorRcPtr cpu;
  try {
    cpu = processor->getDefaultCPUProcessor();
  } catch (const OCIO::Exception& e) {
    throw_colour_transform_error(options, e);
  }

  const int channels = src.channels();
  const int alpha = options.alpha_channel;
  parallel_rows(region, [&](int y0, int y1) {
    std::vector<float> rgb(std::size_t(region.width()) * 3);
    for (int y = y0; y < y1; ++y) {
      for (int x = region.x0, i = 0; x < region.x1; ++x, i += 3) {
        const float* p = src.pixel(x, y);
        float a = alpha >= 0 ? p[alpha] : 1.0f;
        float inv = a > 0.0f && a != 1.0f ? 1.0f / a : 1.0f;
        for (int c = 0; c < 3; ++c) rgb[i + c] = p[channels >= 3 ? c : 0] * inv;
      }
      OCIO::PackedImageDesc row(rgb.data(), region.width(), 1, 3);
      cpu->apply(row);
      for (int x = region.x0, i = 0; x < region.x1; ++x, i += 3) {
        const float* p = src.pixel(x, y);
        float* q = dst.pixel(x, y);
        float a = alpha >= 0 ? p[alpha] : 1.0f;
        float scale = a > 0.0f && a != 1.0f ? a : 1.0f;
        for (int c = 3; c < channels; ++c) q[c] = p[c];
        if (channels >= 3) {
          for (int c = 0; c < 3; ++c) q[c] = rgb[i + c] * scale;
        } else {
          // Grey stays grey through a neutral-preserving transform; keep the mean against rounding.
          q[0] = (rgb[i] + rgb[i + 1] + rgb[i + 2]) / 3.0f * scale;
          if (channels == 2) q[1] = p[1];
        }
      }
    }
  });
}

}  // namespace crease
