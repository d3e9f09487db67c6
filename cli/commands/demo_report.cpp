// SPDX-License-Identifier: Apache-2.0
#include "cli/commands/demo_report.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "cli/commands/demo_method.h"
#include "evaluation/angular_error.h"
#include "evaluation/detail_error.h"
#include "evaluation/relight_error.h"
#include "io/camera_file.h"
#include "io/data_image_file.h"
#include "io/examples_file.h"
#include "io/image_file.h"
#include "io/marker_file.h"
#include "io/mesh_file.h"
#include "io/weights_file.h"
#include "sample/capture_files.h"

namespace crease::demo {
namespace {

namespace files = sample::files;
using nlohmann::ordered_json;

// Texels where the truth turns the normal by less than this hold no wrinkle to compare.
constexpr double kWrinkleDeg = 1.0;

double rounded(double v, int digits) {
  const double scale = std::pow(10.0, digits);
  return std::round(v * scale) / scale;
}

ordered_json triangulation_errors(const std::vector<std::string>& expressions) {
  double squares = 0, worst = 0;
  int count = 0, left_out = 0;
  for (const std::string& e : expressions) {
    const Markers truth = read_marker_file(paths::capture(files::truth_markers(e)));
    const Markers found = read_marker_file(paths::markers_3d(e));
    std::map<std::string, int> row;
    for (int i = 0; i < found.size(); ++i) row.emplace(found.names[std::size_t(i)], i);
    for (int i = 0; i < truth.size(); ++i) {
      auto it = row.find(truth.names[std::size_t(i)]);
      if (it == row.end()) {
        ++left_out;
        continue;
      }
      const double d = (found.positions.row(it->second) - truth.positions.row(i)).norm();
      squares += d * d;
      worst = std::max(worst, d);
      ++count;
    }
  }
  return {{"rms_mm", rounded(std::sqrt(squares / std::max(count, 1)), 4)},
          {"max_mm", rounded(worst, 4)},
          {"markers", count},
          {"left_out", left_out}};
}

ordered_json fit_errors(const std::vector<std::string>& expressions) {
  const Camera front = read_camera_file(paths::capture(files::kFrontCamera));
  const Image mask = read_image(paths::capture(files::kFrontMask)).pixels;
  double squares = 0, worst = 0;
  std::int64_t count = 0;
  for (const std::string& e : expressions) {
    const Mesh truth = read_mesh_file(paths::capture(files::truth_mesh(e)));
    const Mesh fitted = read_mesh_file(paths::fitted_mesh(e));
    for (int v = 0; v < std::min(truth.vertex_count(), fitted.vertex_count()); ++v) {
      const Eigen::Vector3d& p = truth.positions[std::size_t(v)];
      const Eigen::Vector2d pixel = front.project(p);
      const int x = int(std::floor(pixel.x())), y = int(std::floor(pixel.y()));
      if (!mask.bounds().contains(x, y) || mask.at(x, y, 0) < 0.5f) continue;
      const double d = (fitted.positions[std::size_t(v)] - p).norm();
      squares += d * d;
      worst = std::max(worst, d);
      ++count;
    }
  }
  return {{"rms_mm", rounded(std::sqrt(squares / double(std::max<std::int64_t>(count, 1))), 4)},
          {"max_mm", rounded(worst, 4)},
          {"vertices", count}};
}

ordered_json sfs_errors(const std::vector<std::string>& expressions, bool single_light) {
  const Image mask = read_image(paths::capture(files::kFrontMask)).pixels;
  ordered_json per = ordered_json::object();
  double mean = 0;
  for (const std::string& e : expressions) {
    const ImageFile estimate = read_vector_image(paths::normals(e, single_light));
    const ImageFile truth = read_vector_image(paths::capture(files::truth_normals(e)));
    const AngularErrorStats s =
        angular_error(estimate.pixels, truth.pixels, truth.pixels.bounds(), mask);
    per[e] = {{"mean_deg", rounded(s.mean_deg, 3)}, {"median_deg", rounded(s.median_deg, 3)}};
    mean += s.mean_deg;
  }
  return {{"mean_deg", rounded(mean / double(expressions.size()), 3)}, {"expressions", per}};
}

// The estimate's detail against the truth's over the wrinkled texels both cover.
ordered_json detail_errors(const std::string& estimate_path, const std::string& truth_path) {
  const DetailError e = detail_error(read_vector_image(estimate_path).pixels,
                                     read_vector_image(truth_path).pixels, kWrinkleDeg);
  return {{"error_deg", rounded(e.error_deg, 3)},
          {"no_detail_deg", rounded(e.no_detail_deg, 3)},
          {"texels", e.texels}};
}

ordered_json weight_errors() {
  const ExampleSet set = read_examples_file(paths::kExamples);
  const Weights solved = read_weights_file(paths::kWeights, set.weight_names());
  const Weights truth = read_weights_file(paths::capture(files::kTruthWeights), set.weight_names());
  ordered_json s = ordered_json::object(), t = ordered_json::object();
  double worst = 0, total = 0;
  for (std::size_t i = 0; i < solved.names.size(); ++i) {
    const double a = solved.global.values[i], b = truth.global.values[i];
    s[solved.names[i]] = rounded(a, 4);
    t[solved.names[i]] = rounded(b, 4);
    worst = std::max(worst, std::abs(a - b));
    total += std::abs(a - b);
  }
  return {{"solved", s},
          {"truth", t},
          {"max_error", rounded(worst, 5)},
          {"l1_error", rounded(total, 5)}};
}

ordered_json relight_errors() {
  ordered_json per = ordered_json::array();
  for (const char* light : kLights) {
    std::vector<Image> beauty;
    for (const char* variant : kVariants)
      beauty.push_back(
          read_image(paths::relit(light, variant, "exr", false), {"R,G,B,A", ""}).pixels);
    const RelightError e = relight_error(beauty[0], beauty[1], beauty[2], beauty[3]);
    per.push_back({{"light", light},
                   {"rmse_no_detail", rounded(e.rmse_no_detail, 5)},
                   {"rmse_synthesized", rounded(e.rmse_synthesized, 5)},
                   {"detail_effect_rms", rounded(e.detail_effect_rms, 5)},
                   {"detail_effect_error", rounded(e.detail_effect_error, 5)},
                   {"truth_mean", rounded(e.truth_mean, 5)},
                   {"pixels", e.pixels}});
  }
  return per;
}

}  // namespace

ordered_json measure_errors() {
  const CaptureExpressions e = read_capture_expressions(paths::capture(files::kManifest));
  std::vector<std::string> measured{e.neutral};
  measured.insert(measured.end(), e.examples.begin(), e.examples.end());
  std::vector<std::string> all = measured;
  all.push_back(e.held_out);
  ordered_json summary;
  summary["triangulation"] = triangulation_errors(all);
  summary["fit"] = fit_errors(all);
  summary["sfs"] = sfs_errors(measured, false);
  summary["sfs_single_light"] = sfs_errors(measured, true);
  ordered_json examples = ordered_json::object();
  for (const std::string& name : e.examples) {
    const std::string truth = paths::capture(files::truth_detail(name));
    examples[name] = detail_errors(paths::baked(name), truth);
    examples[name]["single_light_error_deg"] =
        detail_errors(paths::baked(name, true), truth)["error_deg"];
  }
  summary["examples"] = examples;
  summary["weights"] = weight_errors();
  summary["held_out"] =
      detail_errors(paths::kSynthesized, paths::capture(files::truth_detail(e.held_out)));
  summary["relight"] = relight_errors();
  return summary;
}

std::string summary_text(const ordered_json& s) {
  std::string text;
  auto line = [&](const std::string& what, const std::string& value) {
    text += fmt::format("  {:<20} {}\n", what, value);
  };
  const ordered_json& tri = s["triangulation"];
  line("triangulation", fmt::format("{:.3f} mm RMS, {:.3f} mm max over {} markers, {} left out",
                                    tri["rms_mm"].get<double>(), tri["max_mm"].get<double>(),
                                    tri["markers"].get<int>(), tri["left_out"].get<int>()));
  const ordered_json& fit = s["fit"];
  line("face fit", fmt::format("{:.3f} mm RMS, {:.3f} mm max vertex distance to the true faces",
                               fit["rms_mm"].get<double>(), fit["max_mm"].get<double>()));
  for (const char* key : {"sfs", "sfs_single_light"}) {
    std::vector<std::string> per;
    for (const auto& [name, v] : s[key]["expressions"].items())
      per.push_back(fmt::format("{} {:.1f}", name, v["mean_deg"].get<double>()));
    line(std::string(key) == "sfs" ? "normals (3 lights)" : "normals (1 light)",
         fmt::format("{:.2f}° mean angular error ({})", s[key]["mean_deg"].get<double>(),
                     fmt::join(per, ", ")));
  }
  for (const auto& [name, v] : s["examples"].items())
    line("detail " + name,
         fmt::format("{:.2f}° from the truth (no detail: {:.2f}°; from 1-light normals: {:.2f}°)",
                     v["error_deg"].get<double>(), v["no_detail_deg"].get<double>(),
                     v["single_light_error_deg"].get<double>()));
  const ordered_json& w = s["weights"];
  std::vector<std::string> solved;
  for (const auto& [name, v] : w["solved"].items())
    solved.push_back(
        fmt::format("{} {:.3f}/{:.3f}", name, v.get<double>(), w["truth"][name].get<double>()));
  line("weights", fmt::format("max error {:.4f} (solved/true: {})", w["max_error"].get<double>(),
                              fmt::join(solved, ", ")));
  line("synthesized detail", fmt::format("{:.2f}° from the truth (no detail: {:.2f}°)",
                                         s["held_out"]["error_deg"].get<double>(),
                                         s["held_out"]["no_detail_deg"].get<double>()));
  for (const ordered_json& r : s["relight"])
    line("relit " + r["light"].get<std::string>(),
         fmt::format("RMSE synthesized {:.4f}, no detail {:.4f} (truth mean {:.3f}); the detail's "
                     "effect, {:.4f} RMS, synthesized to within {:.4f}",
                     r["rmse_synthesized"].get<double>(), r["rmse_no_detail"].get<double>(),
                     r["truth_mean"].get<double>(), r["detail_effect_rms"].get<double>(),
                     r["detail_effect_error"].get<double>()));
  return text;
}

}  // namespace crease::demo
