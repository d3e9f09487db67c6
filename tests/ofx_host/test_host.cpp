// SPDX-License-Identifier: Apache-2.0
#include "tests/ofx_host/test_host.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <dlfcn.h>

#include "tests/ofx_host/host_state.h"

namespace crease::test::ofx_host {
namespace {

struct Bundle {
  int (*count)() = nullptr;
  OfxPlugin* (*get)(int) = nullptr;
};

// Loaded once from bundle_binary() and kept (RTLD_LOCAL, as hosts load plug-ins): the bundle holds
// TBB's and OpenImageIO's process-wide state, which unloading mid-process would tear down under
// them.
const Bundle& bundle() {
  static const Bundle b = [] {
    const std::string binary = bundle_binary();
    void* so = ::dlopen(binary.c_str(), RTLD_LAZY | RTLD_LOCAL);
    if (!so) throw std::runtime_error("dlopen " + binary + ": " + ::dlerror());
    Bundle r;
    r.count = reinterpret_cast<int (*)()>(::dlsym(so, "OfxGetNumberOfPlugins"));
    r.get = reinterpret_cast<OfxPlugin* (*)(int)>(::dlsym(so, "OfxGetPlugin"));
    if (!r.count || !r.get) throw std::runtime_error("the bundle lacks the OpenFX entry points");
    return r;
  }();
  return b;
}

OfxHost& ofx_host() {
  static OfxHost host{host_state().host_props.handle(), &fetch_suite};
  return host;
}

void describe_host(PropertyStore& p, const std::vector<std::string>& contexts) {
  p.set_strings(kOfxPropType, {kOfxTypeImageEffectHost});
  p.set_strings(kOfxPropName, {"org.crease.TestHost"});
  p.set_strings(kOfxPropLabel, {"Crease test host"});
  p.set_ints(kOfxImageEffectHostPropIsBackground, {0});
  p.set_ints(kOfxImageEffectPropSupportsOverlays, {0});
  p.set_ints(kOfxImageEffectPropSupportsMultiResolution, {1});
  p.set_ints(kOfxImageEffectPropSupportsTiles, {1});
  p.set_ints(kOfxImageEffectPropTemporalClipAccess, {0});
  p.set_ints(kOfxImageEffectPropSupportsMultipleClipDepths, {0});
  p.set_ints(kOfxImageEffectPropSupportsMultipleClipPARs, {0});
  p.set_strings(kOfxImageEffectPropSupportedComponents,
                {kOfxImageComponentRGBA, kOfxImageComponentRGB, kOfxImageComponentAlpha});
  p.set_strings(kOfxImageEffectPropSupportedContexts, contexts);
  p.set_strings(kOfxImageEffectPropSupportedPixelDepths,
                {kOfxBitDepthByte, kOfxBitDepthShort, kOfxBitDepthHalf, kOfxBitDepthFloat});
}

OfxRectI pixels_of(const OfxRectD& r, double s, double par = 1) {
  return {int(std::floor(r.x1 * s / par)), int(std::floor(r.y1 * s)),
          int(std::ceil(r.x2 * s / par)), int(std::ceil(r.y2 * s))};
}
OfxRectD canonical_of(const OfxRectI& r, double s, double par) {
  return {r.x1 * par / s, r.y1 / s, r.x2 * par / s, r.y2 / s};
}
OfxRectI source_pixels(const HostClip& c) {
  const Rect b = c.source.bounds();
  return {b.x0, c.top - b.y1, b.x1, c.top - b.y0};
}
OfxRectD read_rect(const PropertyStore& p, const std::string& name) {
  return {p.get_double(name, 0), p.get_double(name, 1), p.get_double(name, 2),
          p.get_double(name, 3)};
}
std::vector<double> rect_values(const OfxRectD& r) {
  return {r.x1, r.y1, r.x2, r.y2};
}

class Runner {
 public:
  Runner(OfxPlugin* plugin, RunResult& result) : plugin_(plugin), result_(result) {}

  /// Sends an action; `replies` are the statuses it may answer besides kOfxStatOK.
  bool send(const char* action, HostEffect* effect, PropertyStore* in, PropertyStore* out,
            bool may_reply_default = false, OfxStatus* status = nullptr) {
    const OfxStatus s =
        plugin_->mainEntry(action, effect ? effect->handle() : nullptr, in ? in->handle() : nullptr,
                           out ? out->handle() : nullptr);
    if (status) *status = s;
    const std::lock_guard lock(mutex_);
    result_.actions.push_back(std::string(action) + "=" + std::to_string(s));
    const bool ok = s == kOfxStatOK || (may_reply_default && s == kOfxStatReplyDefault);
    if (!ok && result_.status == 0) {
      result_.status = s == 0 ? -1 : s;
      result_.failed_action = action;
    }
    return ok;
  }
  bool failed() const { return result_.status != 0; }
  void fail(const std::string& why) {
    if (result_.status == 0) {
      result_.status = -1;
      result_.failed_action = why;
    }
  }

 private:
  OfxPlugin* plugin_;
  RunResult& result_;
  std::mutex mutex_;
};

struct Tile {
  OfxRectI window;
  RenderContext context;
  bool identity = false;
  std::string identity_clip;
};

std::vector<OfxRectI> split(const OfxRectI& r, int nx, int ny) {
  std::vector<OfxRectI> tiles;
  const int w = r.x2 - r.x1, h = r.y2 - r.y1;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      // Uneven tiles: the first column and row are narrower, so no tile edge is symmetric.
      auto cut = [](int origin, int size, int k, int n) {
        return origin + int(std::int64_t(size) * k * (k + 1) / (n * (n + 1)));
      };
      OfxRectI t{cut(r.x1, w, i, nx), cut(r.y1, h, j, ny), cut(r.x1, w, i + 1, nx),
                 cut(r.y1, h, j + 1, ny)};
      if (t.x2 > t.x1 && t.y2 > t.y1) tiles.push_back(t);
    }
  return tiles;
}

void make_instance(HostEffect& instance, HostEffect& context, const NodeRun& run,
                   const RenderMode& mode, Runner& runner) {
  PropertyStore& p = instance.props;
  p.set_strings(kOfxPropType, {kOfxTypeImageEffectInstance});
  p.set_strings(kOfxImageEffectPropContext, {run.context});
  p.set_ints(kOfxPropIsInteractive, {run.interactive ? 1 : 0});
  p.set_doubles(kOfxImageEffectPropProjectPixelAspectRatio, {run.project_par});
  p.set_doubles(kOfxImageEffectPropProjectSize,
                {run.project.x2 - run.project.x1, run.project.y2 - run.project.y1});
  p.set_doubles("OfxImageEffectPropProjectOffset", {run.project.x1, run.project.y1});
  p.set_doubles("OfxImageEffectPropProjectExtent", {run.project.x2, run.project.y2});
  p.set_doubles("OfxImageEffectPropFrameRate", {25.0});
  p.set_pointer(kOfxPropInstanceData, nullptr);
  for (auto& [name, d] : context.clips) {
    auto c = std::make_unique<HostClip>();
    c->name = name;
    c->props.set_strings(kOfxPropType, {kOfxTypeClip});
    c->props.set_strings(kOfxPropName, {name});
    c->props.set_ints(kOfxImageClipPropOptional, {d->props.get_int(kOfxImageClipPropOptional)});
    c->props.set_ints(kOfxImageClipPropIsMask, {d->props.get_int(kOfxImageClipPropIsMask)});
    auto in = run.inputs.find(name);
    const bool output = name == kOfxImageEffectOutputClipName;
    c->connected = output || in != run.inputs.end();
    if (in != run.inputs.end()) {
      c->source = in->second.pixels;
      c->top = in->second.top;
      c->layout = in->second.layout;
      c->layout.top_down = mode.top_down;
      c->layout.row_padding = mode.row_padding;
      c->par = in->second.par;
    }
    c->props.set_ints(kOfxImageClipPropConnected, {c->connected ? 1 : 0});
    const std::string components = output ? kOfxImageComponentRGBA : c->layout.components;
    c->props.set_strings(kOfxImageEffectPropComponents,
                         {c->connected ? components : kOfxImageComponentNone});
    c->props.set_strings(kOfxImageClipPropUnmappedComponents, {components});
    c->props.set_strings(
        kOfxImageEffectPropPixelDepth,
        {c->connected ? (mode.sloppy ? mode.sloppy_depth : c->layout.depth) : kOfxBitDepthNone});
    c->props.set_strings(
        kOfxImageEffectPropPreMultiplication,
        {c->layout.premultiplied ? kOfxImagePreMultiplied : kOfxImageUnPreMultiplied});
    c->props.set_doubles(kOfxImagePropPixelAspectRatio, {c->par});
    instance.clips[name] = std::move(c);
  }
  for (const auto& [name, in] : run.inputs)
    if (!context.clips.count(name)) runner.fail("the node has no clip named " + name);
  instance.params.instantiate(context.params);
  for (const auto& [name, v] : run.values) {
    Param* param = instance.params.find(name);
    if (!param || param->type == kOfxParamTypeString || int(v.size()) != param->dimensions())
      runner.fail("no numeric parameter " + name + " of " + std::to_string(v.size()) + " values");
    else
      param->values = v;
  }
  for (const auto& [name, text] : run.strings) {
    Param* param = instance.params.find(name);
    if (!param || param->type != kOfxParamTypeString)
      runner.fail("no string parameter " + name);
    else
      param->text = text;
  }
}

OfxRectD default_rod(HostEffect& instance, const NodeRun& run, double scale) {
  bool any = false;
  OfxRectD u{};
  for (auto& [name, c] : instance.clips) {
    if (name == kOfxImageEffectOutputClipName || !c->connected) continue;
    const OfxRectI p = source_pixels(*c);
    const OfxRectD r{p.x1 * c->par / scale, p.y1 / scale, p.x2 * c->par / scale, p.y2 / scale};
    u = any ? OfxRectD{std::min(u.x1, r.x1), std::min(u.y1, r.y1), std::max(u.x2, r.x2),
                       std::max(u.y2, r.y2)}
            : r;
    any = true;
  }
  return any ? u : run.project;
}

void clip_preferences(Runner& runner, HostEffect& instance, RenderContext& base) {
  PropertyStore out;
  for (auto& [name, c] : instance.clips) {
    out.set_strings(
        std::string(kOfxImageClipPropComponentsPrefix) + name,
        {name == kOfxImageEffectOutputClipName ? kOfxImageComponentRGBA : c->layout.components});
    out.set_strings(std::string(kOfxImageClipPropDepthPrefix) + name, {kOfxBitDepthFloat});
    out.set_doubles(std::string(kOfxImageClipPropParPrefix) + name, {1.0});
  }
  out.set_strings(kOfxImageEffectPropPreMultiplication, {kOfxImageUnPreMultiplied});
  if (!runner.send(kOfxImageEffectActionGetClipPreferences, &instance, nullptr, &out, true)) return;
  for (auto& [name, c] : instance.clips)
    base.depths[name] = out.get_string(std::string(kOfxImageClipPropDepthPrefix) + name);
}

void regions_of_interest(Runner& runner, HostEffect& instance, Tile& tile, double scale) {
  PropertyStore in, out;
  const OfxRectD roi = canonical_of(tile.window, scale, tile.context.output_par);
  in.set_doubles(kOfxPropTime, {0.0});
  in.set_doubles(kOfxImageEffectPropRenderScale, {scale, scale});
  in.set_doubles(kOfxImageEffectPropRegionOfInterest, rect_values(roi));
  for (auto& [name, c] : instance.clips)
    if (name != kOfxImageEffectOutputClipName)
      out.set_doubles(std::string(kOfxImageClipPropRoIPrefix) + name, rect_values(roi));
  if (!runner.send(kOfxImageEffectActionGetRegionsOfInterest, &instance, &in, &out, true)) return;
  for (auto& [name, c] : instance.clips)
    if (name != kOfxImageEffectOutputClipName)
      tile.context.roi[name] =
          pixels_of(read_rect(out, std::string(kOfxImageClipPropRoIPrefix) + name), scale, c->par);
}

void is_identity(Runner& runner, HostEffect& instance, Tile& tile, double scale) {
  PropertyStore in, out;
  in.set_doubles(kOfxPropTime, {0.0});
  in.set_strings(kOfxImageEffectPropFieldToRender, {kOfxImageFieldNone});
  in.set_ints(kOfxImageEffectPropRenderWindow,
              {tile.window.x1, tile.window.y1, tile.window.x2, tile.window.y2});
  in.set_doubles(kOfxImageEffectPropRenderScale, {scale, scale});
  out.set_strings(kOfxPropName, {""});
  out.set_doubles(kOfxPropTime, {0.0});
  OfxStatus s = 0;
  if (runner.send(kOfxImageEffectActionIsIdentity, &instance, &in, &out, true, &s) &&
      s == kOfxStatOK) {
    tile.identity = true;
    tile.identity_clip = out.get_string(kOfxPropName);
  }
}

void render_tile(Runner& runner, HostEffect& instance, Tile& tile, const NodeRun& run,
                 const RenderMode& mode, RunResult& result) {
  ImageLayout layout;
  layout.depth =
      mode.sloppy ? mode.sloppy_depth : tile.context.depths[kOfxImageEffectOutputClipName];
  if (layout.depth.empty()) layout.depth = kOfxBitDepthFloat;
  layout.top_down = mode.top_down;
  layout.row_padding = mode.row_padding;
  HostImage output(tile.window, layout, tile.context.output_par, mode.scale);
  output.poison();
  if (tile.identity) {
    // The host answers the tile itself: the identity clip's image as it would deliver it.
    auto it = instance.clips.find(tile.identity_clip);
    if (it == instance.clips.end() || !it->second->connected) {
      runner.fail("IsIdentity named clip '" + tile.identity_clip + "', which is not an input");
      return;
    }
    output.fill_from(it->second->source, it->second->top);
  } else {
    tile.context.output = &output;
    current_render() = &tile.context;
    PropertyStore in;
    in.set_doubles(kOfxPropTime, {0.0});
    in.set_strings(kOfxImageEffectPropFieldToRender, {kOfxImageFieldNone});
    in.set_ints(kOfxImageEffectPropRenderWindow,
                {tile.window.x1, tile.window.y1, tile.window.x2, tile.window.y2});
    in.set_doubles(kOfxImageEffectPropRenderScale, {mode.scale, mode.scale});
    in.set_ints(kOfxImageEffectPropSequentialRenderStatus, {0});
    in.set_ints(kOfxImageEffectPropInteractiveRenderStatus, {run.interactive ? 1 : 0});
    in.set_ints(kOfxImageEffectPropRenderQualityDraft, {0});
    const bool ok = runner.send(kOfxImageEffectActionRender, &instance, &in, nullptr);
    current_render() = nullptr;
    if (!ok) return;
  }
  output.read_into(result.output.view(), run.output_top, tile.window);
}

// The bundle's image effect plug-in `id` (API and version checked, entry points present), or
// nullptr.
OfxPlugin* image_effect_plugin(const std::string& id) {
  const Bundle& b = bundle();
  for (int i = 0; i < b.count(); ++i)
    if (OfxPlugin* p = b.get(i); p && id == p->pluginIdentifier) {
      if (std::string(p->pluginApi) != kOfxImageEffectPluginApi || p->apiVersion != 1 ||
          !p->mainEntry || !p->setHost)
        return nullptr;
      return p;
    }
  return nullptr;
}

// Describe and DescribeInContext (`name`) as a host sends them after Load; false when either
// fails (the runner's result says which).
bool describe_in(Runner& runner, HostEffect& descriptor, HostEffect& context,
                 const std::string& name) {
  descriptor.props.set_strings(kOfxPropType, {kOfxTypeImageEffect});
  context.props.set_strings(kOfxPropType, {kOfxTypeImageEffect});
  PropertyStore context_in;
  context_in.set_strings(kOfxImageEffectPropContext, {name});
  return runner.send(kOfxActionDescribe, &descriptor, nullptr, nullptr) &&
         runner.send(kOfxImageEffectActionDescribeInContext, &context, &context_in, nullptr);
}

}  // namespace

std::vector<RenderMode> standard_modes() {
  std::vector<RenderMode> modes(4);
  modes[0] = {"strict_tiles", false, 1.0, 3, 2, 2, true, 12};
  modes[1] = {"strict_scale_half", false, 0.5, 2, 2, 2, false, 0};
  modes[2] = {"sloppy_half_depth", true, 1.0, 1, 1, 1, true, 4, kOfxBitDepthHalf};
  modes[3] = {"sloppy_scale_half", true, 0.5, 1, 1, 2, false, 0};
  return modes;
}

std::string describe(const RunResult& r) {
  std::string text = "status " + std::to_string(r.status) + " at " + r.failed_action + "\nactions:";
  for (const std::string& a : r.actions) text += " " + a;
  text += "\nmessages:";
  for (const std::string& m : r.messages) text += "\n  " + m;
  return text;
}

std::string bundle_binary() {
  if (const char* env = std::getenv("OFX_PLUGIN_PATH"); env && *env) {
    const std::string folders = env;
    for (std::size_t start = 0; start <= folders.size();) {
      const std::size_t end = std::min(folders.find(':', start), folders.size());
      const std::filesystem::path binary =
          std::filesystem::path(folders.substr(start, end - start)) /
          "Crease.ofx.bundle/Contents/Linux-x86-64/Crease.ofx";
      if (end > start && std::filesystem::exists(binary)) return binary.string();
      start = end + 1;
    }
  }
  return CREASE_OFX_BINARY;
}

std::vector<std::string> bundle_plugins() {
  std::vector<std::string> ids;
  const Bundle& b = bundle();
  for (int i = 0; i < b.count(); ++i)
    if (OfxPlugin* p = b.get(i)) ids.push_back(p->pluginIdentifier);
  return ids;
}

PluginDeclaration declare_plugin(const std::string& id, const std::string& context_name) {
  PluginDeclaration d;
  HostState& st = host_state();
  {
    const std::lock_guard lock(st.mutex);
    st.images.clear();
    st.messages.clear();
  }
  st.missing_suites.clear();
  st.abort = false;
  describe_host(st.host_props, NodeRun().host_contexts);
  OfxPlugin* plugin = image_effect_plugin(id);
  if (!plugin) {
    d.status = -1;
    d.failed_action = "no image effect plug-in " + id;
    return d;
  }
  d.identifier = plugin->pluginIdentifier;
  d.version_major = plugin->pluginVersionMajor;
  d.version_minor = plugin->pluginVersionMinor;
  plugin->setHost(&ofx_host());
  RunResult result;
  Runner runner(plugin, result);
  if (runner.send(kOfxActionLoad, nullptr, nullptr, nullptr)) {
    HostEffect descriptor, context;
    if (describe_in(runner, descriptor, context, context_name)) {
      d.label = descriptor.props.get_string(kOfxPropLabel);
      d.description = descriptor.props.get_string(kOfxPropPluginDescription);
      d.grouping = descriptor.props.get_string(kOfxImageEffectPluginPropGrouping);
      d.contexts = descriptor.props.get_strings(kOfxImageEffectPropSupportedContexts);
      d.depths = descriptor.props.get_strings(kOfxImageEffectPropSupportedPixelDepths);
      for (const std::string& name : context.clip_order) {
        const PropertyStore& c = context.clips.at(name)->props;
        d.clips.push_back({name, c.get_strings(kOfxImageEffectPropSupportedComponents),
                           c.get_int(kOfxImageClipPropOptional) != 0,
                           c.get_int(kOfxImageClipPropIsMask) != 0,
                           c.get_int(kOfxImageEffectPropSupportsTiles) != 0});
      }
      for (const std::string& name : context.params.order()) {
        const Param& p = *context.params.params().at(name);
        DeclaredParam q;
        q.name = name;
        q.type = p.type;
        q.label = p.props.get_string(kOfxPropLabel);
        q.hint = p.props.get_string(kOfxParamPropHint);
        q.parent = p.props.get_string(kOfxParamPropParent);
        q.page_children = p.props.get_strings(kOfxParamPropPageChild);
        if (p.type == kOfxParamTypeString)
          q.text = p.props.get_string(kOfxParamPropDefault);
        else
          q.value = p.props.get_numbers(kOfxParamPropDefault);
        q.min = p.props.get_numbers(kOfxParamPropMin);
        q.max = p.props.get_numbers(kOfxParamPropMax);
        q.display_min = p.props.get_numbers(kOfxParamPropDisplayMin);
        q.display_max = p.props.get_numbers(kOfxParamPropDisplayMax);
        q.options = p.props.get_strings(kOfxParamPropChoiceOption);
        q.double_type = p.props.get_string(kOfxParamPropDoubleType);
        q.string_mode = p.props.get_string(kOfxParamPropStringMode);
        d.params.push_back(std::move(q));
      }
    }
    runner.send(kOfxActionUnload, nullptr, nullptr, nullptr);
  }
  d.status = result.status;
  d.failed_action = result.failed_action;
  return d;
}

RunResult run_node(const NodeRun& run, const RenderMode& mode) {
  RunResult result;
  HostState& st = host_state();
  {
    const std::lock_guard lock(st.mutex);
    st.images.clear();
    st.messages.clear();
  }
  st.missing_suites = run.missing_suites;
  st.abort = run.abort;
  st.threads = mode.threads;
  st.scale = mode.scale;
  describe_host(st.host_props, run.host_contexts);

  OfxPlugin* plugin = image_effect_plugin(run.plugin);
  if (!plugin) {
    result.status = -1;
    result.failed_action = "no image effect plug-in " + run.plugin;
    return result;
  }
  plugin->setHost(&ofx_host());
  Runner runner(plugin, result);

  if (runner.send(kOfxActionLoad, nullptr, nullptr, nullptr)) {
    HostEffect descriptor, context;
    HostEffect instance;
    bool created = false;
    if (describe_in(runner, descriptor, context, run.context)) {
      result.thread_safety = descriptor.props.get_string(kOfxImageEffectPluginRenderThreadSafety);
      for (auto& [name, c] : context.clips)
        result.clip_components[name] = c->props.get_strings(kOfxImageEffectPropSupportedComponents);
      make_instance(instance, context, run, mode, runner);
      created =
          !runner.failed() && runner.send(kOfxActionCreateInstance, &instance, nullptr, nullptr);
    }
    if (created) {
      RenderContext base;
      base.scale = mode.scale;
      base.sloppy = mode.sloppy;
      base.sloppy_depth = mode.sloppy_depth;
      if (!mode.sloppy) clip_preferences(runner, instance, base);
      // The output's pixels are its inputs' (a general context's default), or the project's
      // without an input; known before the region of definition is asked for.
      double par = run.project_par;
      for (const auto& [name, c] : instance.clips)
        if (name != kOfxImageEffectOutputClipName && c->connected) {
          par = c->par;
          break;
        }
      instance.clips[kOfxImageEffectOutputClipName]->props.set_doubles(
          kOfxImagePropPixelAspectRatio, {par});
      base.output_par = par;
      OfxRectD rod = default_rod(instance, run, mode.scale);
      if (!mode.sloppy) {
        PropertyStore in, out;
        in.set_doubles(kOfxPropTime, {0.0});
        in.set_doubles(kOfxImageEffectPropRenderScale, {mode.scale, mode.scale});
        out.set_doubles(kOfxImageEffectPropRegionOfDefinition, rect_values(rod));
        OfxStatus s = 0;
        if (runner.send(kOfxImageEffectActionGetRegionOfDefinition, &instance, &in, &out, true,
                        &s) &&
            s == kOfxStatOK)
          rod = read_rect(out, kOfxImageEffectPropRegionOfDefinition);
      }
      base.output_rod = rod;
      const OfxRectI pixels = pixels_of(rod, mode.scale, par);
      const Rect rows{pixels.x1, run.output_top - pixels.y2, pixels.x2, run.output_top - pixels.y1};
      result.output =
          Image(rows.empty() ? Rect{} : rows, 4, std::numeric_limits<float>::quiet_NaN());

      std::vector<Tile> tiles;
      for (const OfxRectI& w :
           split(pixels, mode.sloppy ? 1 : mode.tiles_x, mode.sloppy ? 1 : mode.tiles_y))
        tiles.push_back({w, base, false, {}});
      if (!mode.sloppy)
        for (Tile& t : tiles) {
          regions_of_interest(runner, instance, t, mode.scale);
          is_identity(runner, instance, t, mode.scale);
          result.identity = result.identity || t.identity;
        }
      // A strict host may ask for memory back at any time: the render must rebuild what it drops.
      if (!mode.sloppy) runner.send(kOfxActionPurgeCaches, &instance, nullptr, nullptr);
      if (!runner.failed()) {
        PropertyStore begin;
        begin.set_doubles(kOfxImageEffectPropFrameRange, {0.0, 0.0});
        begin.set_doubles(kOfxImageEffectPropFrameStep, {1.0});
        begin.set_ints(kOfxPropIsInteractive, {run.interactive ? 1 : 0});
        begin.set_doubles(kOfxImageEffectPropRenderScale, {mode.scale, mode.scale});
        begin.set_ints(kOfxImageEffectPropSequentialRenderStatus, {0});
        begin.set_ints(kOfxImageEffectPropInteractiveRenderStatus, {run.interactive ? 1 : 0});
        if (runner.send(kOfxImageEffectActionBeginSequenceRender, &instance, &begin, nullptr)) {
          const bool parallel = !mode.sloppy && mode.threads >= 2 &&
                                result.thread_safety != kOfxImageEffectRenderUnsafe;
          const auto render_all = [&] {
            std::atomic<std::size_t> next{0};
            auto worker = [&] {
              for (std::size_t i; (i = next++) < tiles.size();)
                render_tile(runner, instance, tiles[i], run, mode, result);
            };
            if (parallel) {
              std::thread a(worker), c(worker);
              a.join();
              c.join();
            } else {
              worker();
            }
          };
          render_all();
          for (const auto& change : run.then) {
            for (const auto& [name, v] : change) {
              Param* param = instance.params.find(name);
              if (!param || param->type == kOfxParamTypeString ||
                  int(v.size()) != param->dimensions())
                runner.fail("no numeric parameter " + name + " of " + std::to_string(v.size()) +
                            " values");
              else
                param->values = v;
            }
            if (runner.failed()) break;
            Image first = std::move(result.output);
            result.output = Image(first.bounds(), 4, std::numeric_limits<float>::quiet_NaN());
            render_all();
            result.then_outputs.push_back(std::move(result.output));
            result.output = std::move(first);
          }
          runner.send(kOfxImageEffectActionEndSequenceRender, &instance, &begin, nullptr);
        }
      }
      runner.send(kOfxActionDestroyInstance, &instance, nullptr, nullptr);
    }
    runner.send(kOfxActionUnload, nullptr, nullptr, nullptr);
  }
  const std::lock_guard lock(st.mutex);
  result.messages = st.messages;
  result.unreleased_images = st.images.size();
  return result;
}

}  // namespace crease::test::ofx_host
