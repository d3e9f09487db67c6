// SPDX-License-Identifier: Apache-2.0
// DetailBlend: a synthesized difference map Σ c_i D_i (nodes/detail/blend_detail.h). Either from
// the example inputs with a weight parameter each, or as `crease blend EXAMPLES.json --markers
// M.csv` does it: weights solved from a markers file (method/expression_solve.h), the maps and
// region masks read from the files EXAMPLES.json names (method/expression_blend.h). Marker offsets
// are 2D point parameters a compositor drags in the viewer: each moves one named 2D marker before
// the solve. Mask × Mix scales the validity (A).
#include <array>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "io/examples_file.h"
#include "io/marker_file.h"
#include "method/expression_blend.h"
#include "method/expression_solve.h"
#include "method/setting_text.h"
#include "nodes/detail/blend_detail.h"
#include "nodes/error.h"
#include "nodes/image/box_reduce.h"
#include "nodes/image/channel_arithmetic.h"
#include "plugin/effects/effect_list.h"
#include "plugin/support/effect_support.h"
#include "plugin/support/host_threads.h"

namespace crease::ofx {
namespace {

constexpr int kExamples = 8, kOffsets = 4;
constexpr const char* kMask = "Mask";
constexpr const char* kOutput = kOfxImageEffectOutputClipName;
enum Source { kInputs = 0, kMarkers = 1 };

// The parameters, in the order hosts show them: the source, then a weight per Example input
// (described with its clip), the files, the marker offsets, the mix. The generated ones are
// kept alive for the host (it may hold the pointers).
const ChoiceParam kSource{"source",
                          "Weights from",
                          "inputs: the Example inputs, each with its weight; markers: solved from "
                          "a markers file over EXAMPLES.json, whose maps are read from its files",
                          {"inputs", "markers"},
                          kInputs};
struct ExampleInput {
  std::string clip;
  DoubleParam weight;
};
const std::array<ExampleInput, kExamples>& example_inputs() {
  static const std::array<ExampleInput, kExamples> inputs = [] {
    std::array<ExampleInput, kExamples> e;
    for (int i = 0; i < kExamples; ++i)
      e[std::size_t(i)] = {fmt::format("Example{}", i + 1),
                           {fmt::format("weight{}", i + 1),
                            fmt::format("Weight {}", i + 1),
                            "c_i of this Example input's difference map",
                            0.0,
                            {-100, 100, 0, 1}}};
    return e;
  }();
  return inputs;
}
const StringParam kExamplesFile{"examples_file", "EXAMPLES.json",
                                std::string(setting_text::kExamplesFile) + ", in markers mode",
                                true};
const StringParam kMarkersFile{"markers_file", "Markers",
                               std::string(setting_text::kMarkersFile) + " (markers mode)", true};
const BoolParam kSimilarity{"similarity", "Similarity", setting_text::kSimilarity, false};
struct MarkerOffset {
  StringParam name;
  Double2DParam offset;
};
const std::array<MarkerOffset, kOffsets>& marker_offsets() {
  static const std::array<MarkerOffset, kOffsets> offsets = [] {
    std::array<MarkerOffset, kOffsets> m;
    for (int i = 0; i < kOffsets; ++i)
      m[std::size_t(i)] = {
          {fmt::format("marker{}_name", i + 1), fmt::format("Marker {} name", i + 1),
           "A 2D marker of the markers file to move", false},
          {fmt::format("marker{}_offset", i + 1),
           fmt::format("Marker {} offset", i + 1),
           "How far that marker moves (canonical pixels, y up), before the solve",
           {0, 0},
           kOfxParamDoubleTypeXY}};
    return m;
  }();
  return offsets;
}
const DoubleParam kMix{"mix", "Mix", "Scales the validity (A) with the mask", 1.0, {0, 1, 0, 1}};

void describe(const EffectDescriptor& d) {
  const ParamDefiner p = d.params().page(kControlsPage);
  p.add(kSource);
  for (const ExampleInput& e : example_inputs()) {
    d.add_clip(e.clip.c_str(), {kOfxImageComponentRGBA, kOfxImageComponentRGB}, true);
    p.add(e.weight);
  }
  d.add_mask_clip(kMask);
  d.add_output_clip();
  p.add(kExamplesFile);
  p.add(kMarkersFile);
  p.add(kSimilarity);
  for (const MarkerOffset& m : marker_offsets()) {
    p.add(m.name);
    p.add(m.offset);
  }
  p.add(kMix);
}

/// What markers mode reads and solves, kept while its parameters stay the same.
struct FileBlend {
  std::string key;
  ExampleSet set;
  BlendPlan plan;
  BlendInputs inputs;
  int top = 0;  ///< the maps' rows: OpenFX pixel row y is row top − 1 − y (flipped display window)
};

class DetailBlendEffect final : public Effect {
 public:
  using Effect::Effect;

  std::optional<OfxRectD> region_of_definition(const FrameArgs& a) override {
    const ParamValues p = params(a.time);
    if (p.get(kSource) == kMarkers) {
      try {
        const double par = pixel_aspect_ratio(*this, kOutput);
        const std::shared_ptr<const FileBlend> blend = file_blend(p, par);
        // The output's pixels are the maps'.
        return to_canonical(from_rows(blend->set.data_window, blend->top), {}, par);
      } catch (const Error&) {
        return std::nullopt;  // the render reports it
      }
    }
    std::optional<OfxRectD> rod;
    for (const ExampleInput& e : example_inputs())
      if (auto r = connected_rod(*this, e.clip.c_str(), a.time))
        rod = rod ? intersection(*rod, *r) : *r;
    return rod;
  }

  void render(const RenderArgs& a) override {
    const ParamValues p = params(a.time);
    if (p.get(kSource) == kMarkers) return render_from_files(a, p);
    std::vector<ClipImage> images;
    std::vector<float> weights;
    for (int i = 0; i < kExamples; ++i) {
      const ExampleInput& e = example_inputs()[std::size_t(i)];
      const float w = float(p.get(e.weight));
      const char* clip = e.clip.c_str();
      if (w == 0 || !this->clip(clip).connected()) continue;  // unread, as the CLI's blend
      images.push_back(fetch_image(*this, clip, a, a.window, true));
      weights.push_back(w);
    }
    std::vector<InputPixels> pixels;
    std::vector<ConstImageView> maps;
    for (const ClipImage& image : images) {
      pixels.emplace_back(image, 0);
      require_vectors(pixels.back(), image.clip_name().c_str());
      maps.push_back(pixels.back().view());
    }
    const Rect window = to_rows(a.window, 0);
    Rect region = window;
    for (const ConstImageView& m : maps) region = intersect(region, m.bounds());
    const ClipImage output = fetch_image(*this, kOutput, a, a.window, true);
    const OutputPixels out(output, window, 0);
    for_each_band(region,
                  [&](const Rect& band) { blend_detail(out.view(), maps, band, {weights}); });
    apply_mask(a, p, out, region, 0);
    out.commit();
  }

 private:
  void render_from_files(const RenderArgs& a, const ParamValues& p) {
    const std::shared_ptr<const FileBlend> blend =
        file_blend(p, pixel_aspect_ratio(*this, kOutput));
    const int k = reduction_factor(a.scale);
    // The full-resolution pixels this window covers, in the maps' rows.
    const OfxRectI full_window{a.window.x1 * k, a.window.y1 * k, a.window.x2 * k, a.window.y2 * k};
    const Rect full = intersect(to_rows(full_window, blend->top), blend->set.data_window);
    const std::vector<ConstImageView>& maps = blend->inputs.map_views;
    const std::vector<ConstImageView>& masks = blend->inputs.mask_views;
    const int top = k == 1 ? blend->top : 0;
    const Rect window = to_rows(a.window, top);
    const ClipImage output = fetch_image(*this, kOutput, a, a.window, true);
    const OutputPixels out(output, window, top);
    if (k == 1) {
      for_each_band(full, [&](const Rect& band) {
        blend_examples(out.view(), blend->plan, maps, masks, band);
      });
      apply_mask(a, p, out, full, top);
    } else {
      Image result(full, 4);
      for_each_band(
          full, [&](const Rect& band) { blend_examples(result, blend->plan, maps, masks, band); });
      // Output row y at the render scale covers full-resolution rows k·y + blend->top − k·top on.
      box_reduce(out.view(), result, window, {k, blend->top - k * top});
      apply_mask(a, p, out, window, top);
    }
    out.commit();
  }

  // A × mask × mix over `region` (rows with `top`).
  void apply_mask(const RenderArgs& a, const ParamValues& p, const OutputPixels& out,
                  const Rect& region, int top) const {
    const ClipImage mask_image = fetch_image(*this, kMask, a, a.window, false);
    const InputPixels mask(mask_image, top);
    const std::optional<Image> weight = mask_times_mix(mask.mask_channel(), p.get(kMix), region);
    if (weight) multiply_channel(out.view(), *weight, region, {3});
  }

  // The markers file with the offsets applied. The offsets are canonical (x right, y up), the
  // markers in the maps' pixels (y down), each `par` canonical units wide.
  static Markers offset_markers(const ParamValues& p, const std::string& file, double par) {
    Markers markers = read_marker_file(file);
    for (int i = 0; i < kOffsets; ++i) {
      const MarkerOffset& m = marker_offsets()[std::size_t(i)];
      const std::string name = p.get(m.name);
      const auto offset = p.get(m.offset);
      if (name.empty() || (offset[0] == 0 && offset[1] == 0)) continue;
      if (markers.dimensions() != 2)
        throw_bad_input(
            fmt::format("{}: holds 3D markers; the offsets move 2D markers (pixels)", file));
      const auto it = std::find(markers.names.begin(), markers.names.end(), name);
      if (it == markers.names.end())
        throw_bad_input(
            fmt::format("marker {} offset: {} has no marker named '{}'", i + 1, file, name));
      const auto row = Eigen::Index(it - markers.names.begin());
      markers.positions(row, 0) += offset[0] / par;
      markers.positions(row, 1) -= offset[1];
    }
    return markers;
  }

  // `par`: the output's pixel aspect ratio, by which the offsets' x is divided.
  std::shared_ptr<const FileBlend> file_blend(const ParamValues& p, double par) const {
    const std::string examples = p.get(kExamplesFile);
    const std::string markers_file = p.get(kMarkersFile);
    if (examples.empty() || markers_file.empty())
      throw_bad_input("markers mode needs the EXAMPLES.json and the markers file");
    const bool similarity = p.get(kSimilarity);
    const Markers markers = offset_markers(p, markers_file, par);
    std::string key = fmt::format("{}\n{}\n{}", examples, markers_file, similarity);
    for (int r = 0; r < markers.positions.rows(); ++r)
      for (int c = 0; c < markers.positions.cols(); ++c)
        key += fmt::format(" {}", markers.positions(r, c));
    const std::lock_guard lock(mutex_);
    if (cache_ && cache_->key == key) return cache_;
    auto blend = std::make_shared<FileBlend>();
    blend->key = key;
    blend->set = read_examples_file(examples);
    const Weights weights =
        ExampleSolver(blend->set, similarity).solve(markers, markers_file).weights;
    blend->plan = plan_blend(blend->set, weights, markers_file);
    blend->inputs = read_blend_inputs(blend->set, blend->plan, examples);
    const Rect display = blend->set.examples.front().detail_header.display_window;
    blend->top = display.y0 + display.y1;
    cache_ = blend;
    return blend;
  }

  void purge_caches() override {
    const std::lock_guard lock(mutex_);
    cache_.reset();
  }

  std::vector<const char*> clip_names() const override {
    std::vector<const char*> clips;
    for (const ExampleInput& e : example_inputs()) clips.push_back(e.clip.c_str());
    clips.push_back(kMask);
    clips.push_back(kOutput);
    return clips;
  }

  mutable std::mutex mutex_;
  mutable std::shared_ptr<const FileBlend> cache_;
};

}  // namespace

const EffectDefinition kDetailBlendDefinition{
    "Detail Blend",
    "org.crease.DetailBlend",
    1,  // version 1.0
    0,
    "A synthesized difference map, sum of c_i D_i: from the Example inputs and their weights, or "
    "as `crease blend EXAMPLES.json --markers M.csv` (weights solved from the markers, maps and "
    "region masks read from EXAMPLES.json's files), with up to four 2D marker offsets to drag. "
    "Mask x Mix scales the validity.",
    kOfxImageEffectRenderFullySafe,
    &describe,
    [](OfxImageEffectHandle h) -> std::unique_ptr<Effect> {
      return std::make_unique<DetailBlendEffect>(h);
    }};

}  // namespace crease::ofx
