// SPDX-License-Identifier: Apache-2.0
// Accuracy of normals from photos against real ground truth, in one table of mean angular error
// (degrees):
// - single-light shape from shading on Lambertian renders of the ten DiLiGenT ground-truth normal
//   maps and of Mozart (normals from its depth), under a frontal and an oblique light, clean and
//   with noise: the formula, formula + denoise, refinement, the formula with an estimated light,
//   and the light-estimation error;
// - photometric stereo on DiLiGenT "ball" (Shi et al. 2016/2019), all 96 real photos: plain least
//   squares and the robust fit, beside the benchmark's own least-squares result.
// Reads ../shared/data in place (or $CREASE_SHARED_DATA); prints "skipped" and exits 0 when it is
// absent.
//
//   bench_sfs_accuracy [--gradient-sigma S] [--denoise SPATIAL,RANGE] [--objects a,b,...]
//                      [--refine NAME=VALUE,...] [--lights benchmark|held-out] [--from-truth]
//
// --lights held-out renders under four lights of its own instead of the frontal and the 30°
// one (15°, 25°, 35° and 45° from the view axis at azimuths 200°, 70°, 290° and 150°), to see
// whether settings chosen on the table carry over to other lights; the last column is then the
// refinement's error over the formula's.
//
// --from-truth adds a column: the refinement started from the true normals instead of the
// formula's, which measures how far the objective's own minimum lies from the truth (the error
// no start could beat) apart from how far the solver gets from a poor start.
//
// --refine overrides SfsRefinementOptions for exploring (names: integrability, scale, smoothness,
// prior, iterations, levels, coarsest, tolerance, contour);
// the table's numbers are those of the defaults, with the contour term on (contour = 1: every
// mask here is a silhouette).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "evaluation/angular_error.h"
#include "evaluation/depth_normals.h"
#include "evaluation/lambertian.h"
#include "io/image_file.h"
#include "io/light_file.h"
#include "nodes/image/copy_channels.h"
#include "nodes/normals/bilateral_normals.h"
#include "nodes/normals/intensity_range.h"
#include "nodes/normals/light_estimation.h"
#include "nodes/normals/photometric_stereo.h"
#include "nodes/normals/shape_from_shading.h"
#include "nodes/normals/shape_from_shading_refinement.h"

namespace fs = std::filesystem;
using namespace crease;

namespace {

constexpr float kNoiseSigma = 0.01f;  // Gaussian, in units of Imax (the render's albedo is 1)
constexpr unsigned kSeed = 20261213;

struct Object {
  std::string name;
  Image truth;  ///< RGBA normals, A = mask
};

struct Light {
  std::string name;
  Eigen::Vector3f direction;
};

/// One row: what every method sees (the photo, the mask, the calibrated light and range) and the
/// truth it is measured against.
struct Case {
  const Object* object;
  const Light* light;
  bool noisy;
  Image intensity, mask;
  IntensityRange range;     ///< from a calibration sphere rendered under the same light and noise
  LightEstimate estimated;  ///< estimate_light on the photo and mask
};

struct Settings {
  ImageGradientOptions gradient;
  BilateralNormalsOptions denoise;
  SfsRefinementOptions refine;
};

fs::path data_folder() {
  if (const char* env = std::getenv("CREASE_SHARED_DATA"); env && *env) return env;
  return fs::path(CREASE_SOURCE_DIR) / "../shared/data";
}

Image read_channels(const fs::path& path, int channels) {
  ImageFile file = read_image(path);
  if (file.pixels.channels() < channels)
    throw std::runtime_error(path.string() + ": too few channels");
  return std::move(file.pixels);
}

Image mask_of(const Image& normals) {
  Image mask(normals.bounds(), 1);
  for (int y = mask.bounds().y0; y < mask.bounds().y1; ++y)
    for (int x = mask.bounds().x0; x < mask.bounds().x1; ++x)
      mask.at(x, y, 0) = normals.at(x, y, 3) > 0.5f ? 1.0f : 0.0f;
  return mask;
}

Object diligent_object(const fs::path& folder) {
  Image truth = read_channels(folder / "normal_gt.exr", 4);
  Image mask = read_channels(folder / "mask.png", 1);
  // The ground truth's A is its own mask; DiLiGenT's mask.png is the evaluation mask.
  for (int y = truth.bounds().y0; y < truth.bounds().y1; ++y)
    for (int x = truth.bounds().x0; x < truth.bounds().x1; ++x) {
      float* n = truth.pixel(x, y);
      bool valid = mask.at(x, y, 0) > 0.5f && n[0] * n[0] + n[1] * n[1] + n[2] * n[2] > 0.5f;
      n[3] = valid ? 1.0f : 0.0f;
    }
  return {folder.filename().string(), std::move(truth)};
}

std::vector<Eigen::Vector3f> read_lights(const fs::path& path) {
  std::ifstream in(path);
  std::vector<Eigen::Vector3f> lights;
  for (float x, y, z; in >> x >> y >> z;) lights.emplace_back(x, y, z);
  return lights;
}

// Mozart's normals from its height field (depth.exr: height toward the camera in pixel units,
// 0 = background), differentiated over the whole array as the data's own renders were (the
// background is the plane z = 0): prints how closely they reproduce those renders, which the data
// README puts at 0.001 mean absolute difference. The object is where the depth is positive.
Object mozart(const fs::path& folder) {
  Image depth = read_channels(folder / "depth.exr", 1);
  Image normals(depth.bounds(), 4);
  normals_from_depth(normals, depth, {}, depth.bounds());
  const std::vector<Eigen::Vector3f> lights = read_lights(folder / "light_directions.txt");
  double difference = 0, count = 0;
  for (std::size_t i = 0; i < lights.size(); ++i) {
    Image photo = read_channels(folder / fmt::format("image_{:02}.exr", i + 1), 1);
    Image render(depth.bounds(), 1);
    render_lambertian(render, normals, depth.bounds(), {lights[i], 1.0f, 0.0f});
    for (int y = depth.bounds().y0; y < depth.bounds().y1; ++y)
      for (int x = depth.bounds().x0; x < depth.bounds().x1; ++x)
        difference += std::abs(render.at(x, y, 0) - photo.at(x, y, 0)), count += 1;
  }
  fmt::print(
      "mozart: normals from depth.exr reproduce its {} images to {:.4f} mean absolute "
      "difference\n",
      lights.size(), difference / count);
  for (int y = depth.bounds().y0; y < depth.bounds().y1; ++y)
    for (int x = depth.bounds().x0; x < depth.bounds().x1; ++x)
      normals.at(x, y, 3) = depth.at(x, y, 0) > 0 ? 1.0f : 0.0f;
  return {"mozart", std::move(normals)};
}

void add_noise(Image& image, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<float> noise(0.0f, kNoiseSigma);
  for (int y = image.bounds().y0; y < image.bounds().y1; ++y)
    for (int x = image.bounds().x0; x < image.bounds().x1; ++x) image.at(x, y, 0) += noise(random);
}

Image render(const Image& normals, const Eigen::Vector3f& light, bool noisy, unsigned seed) {
  Image image(normals.bounds(), 1);
  render_lambertian(image, normals, normals.bounds(), {light, 1.0f, 0.0f});
  if (noisy) add_noise(image, seed);
  return image;
}

// The calibration a user would shoot: a matte sphere of the same albedo under the same light.
IntensityRange calibrate(const Eigen::Vector3f& light, bool noisy, unsigned seed) {
  const int size = 201, radius = 90;
  Image sphere(Rect::from_size(size, size), 4), mask(Rect::from_size(size, size), 1);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const float u = float(x - size / 2) / radius, v = float(size / 2 - y) / radius;
      const float rr = u * u + v * v;
      if (rr >= 1) continue;
      float* n = sphere.pixel(x, y);
      n[0] = u, n[1] = v, n[2] = std::sqrt(1 - rr), n[3] = 1;
      mask.at(x, y, 0) = 1;
    }
  Image image = render(sphere, light, noisy, seed);
  return calibrate_sphere(image, mask, image.bounds(), light);
}

double angle_deg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::acos(std::clamp(double(a.normalized().dot(b.normalized())), -1.0, 1.0)) * 180 /
         std::numbers::pi;
}

Image formula(const Case& c, const Eigen::Vector3f& light, const Settings& s) {
  ShapeFromShadingOptions o;
  o.light = light;
  o.imin = c.range.imin;
  o.imax = c.range.imax;
  o.gradient = s.gradient;
  Image normals(c.intensity.bounds(), 4);
  shape_from_shading(normals, c.intensity, c.mask, normals.bounds(), o);
  return normals;
}

Image denoised(const Image& normals, const Settings& s) {
  Image out(normals.bounds(), 4);
  bilateral_normals(out, normals, normals.bounds(), s.denoise);
  return out;
}

// The formula's normals refined by optimisation (nodes/normals/shape_from_shading_refinement.h),
// with its defaults unless --refine says otherwise.
Image refined(const Case& c, const Image& formula_normals, const Settings& s) {
  SfsRefinementOptions o = s.refine;
  o.light = c.light->direction.cast<double>();
  o.ambient = c.range.imin;
  o.albedo = c.range.imax - c.range.imin;
  Image out(formula_normals.bounds(), 4);
  refine_shape_from_shading(out, formula_normals, c.intensity, c.mask, out.bounds(), o);
  return out;
}

/// A column of the table: normals from the case, given the formula's (which every later stage
/// starts from). Adding a method is adding one of these.
struct Method {
  std::string name;
  std::function<Image(const Case&, const Image& formula)> run;
};

Rect mask_bounds(const ConstImageView& mask) {
  const Rect& b = mask.bounds();
  Rect r{b.x1, b.y1, b.x0, b.y0};
  for (int y = b.y0; y < b.y1; ++y)
    for (int x = b.x0; x < b.x1; ++x)
      if (mask.pixel(x, y)[0] > 0.5f) {
        r.x0 = std::min(r.x0, x);
        r.y0 = std::min(r.y0, y);
        r.x1 = std::max(r.x1, x + 1);
        r.y1 = std::max(r.y1, y + 1);
      }
  return r;
}

Image cropped(const ConstImageView& src, const Rect& region) {
  Image out(region, src.channels());
  copy_channels(out, src, region);
  return out;
}

/// The photometric-stereo rows: DiLiGenT ball's 96 photos and lights, each method's mean (and
/// median, share under 5°) angular error over the evaluation mask, as `print_row` lays them out.
void photometric_stereo_rows(const fs::path& ball,
                             const std::function<void(const std::string&, const AngularErrorStats&,
                                                      double seconds)>& print_row) {
  std::vector<PhotometricLight> lights = read_light_file(ball / "light_directions.txt");
  read_light_intensities(ball / "light_intensities.txt", lights);
  ReadOptions red;
  red.channels = "R";
  ImageFile mask_file = read_image(ball / "mask.png", red);
  const Rect region = mask_bounds(mask_file.pixels);
  Image mask = cropped(mask_file.pixels, region);
  std::vector<std::string> names;
  std::ifstream list(ball / "filenames.txt");
  for (std::string name; list >> name;) names.push_back(name);
  // The PNGs say sRGB but hold linear values (DiLiGenT's own description), so no colour
  // transform: the file's numbers as read, scaled to [0, 1].
  std::vector<Image> photos;
  for (const std::string& name : names)
    photos.push_back(cropped(read_image(ball / name).pixels, region));
  std::vector<ConstImageView> views(photos.begin(), photos.end());
  Image truth = cropped(read_image(ball / "normal_gt.exr").pixels, region);
  Image baseline = cropped(read_image(ball / "normal_l2_baseline.exr").pixels, region);

  print_row("DiLiGenT's own least squares", angular_error(baseline, truth, region, mask), 0);
  const auto run = [&](const std::string& method, const PhotometricStereoOptions& options) {
    Image normals(region, 4);
    const auto t0 = std::chrono::steady_clock::now();
    photometric_stereo(normals, {}, views, lights, mask, region, options);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    print_row(method, angular_error(normals, truth, region, mask), s);
  };
  run("least squares", PhotometricStereoOptions::least_squares());
  PhotometricStereoOptions trimmed;
  trimmed.robust_iterations = 0;
  run("rank trimmed", trimmed);
  run("robust (default)", {});
  PhotometricStereoOptions clipped;
  clipped.saturation_level = 1.0f;  // 16-bit white: these values were clipped
  run("robust, clipped rejected", clipped);
}

std::vector<std::string> split(const std::string& text, char separator = ',') {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t at; (at = text.find(separator, start)) != std::string::npos; start = at + 1)
    parts.push_back(text.substr(start, at - start));
  parts.push_back(text.substr(start));
  return parts;
}

// One NAME=VALUE of --refine; false for an unknown name.
bool set_refine_option(SfsRefinementOptions& o, const std::string& assignment) {
  const std::vector<std::string> kv = split(assignment, '=');
  if (kv.size() != 2 || kv[1].empty()) return false;
  const double v = std::stod(kv[1]);
  if (kv[0] == "integrability")
    o.integrability = v;
  else if (kv[0] == "scale")
    o.integrability_scale = v;
  else if (kv[0] == "smoothness")
    o.smoothness = v;
  else if (kv[0] == "prior")
    o.prior = v;
  else if (kv[0] == "iterations")
    o.iterations = int(v);
  else if (kv[0] == "levels")
    o.levels = int(v);
  else if (kv[0] == "coarsest")
    o.coarsest_pixels = int(v);
  else if (kv[0] == "contour")
    o.contour = v;
  else if (kv[0] == "tolerance")
    o.tolerance = v;
  else
    return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Settings settings;
  settings.gradient.sigma = 1.0f;
  // Every mask here is the object's silhouette against a black background.
  settings.refine.contour = kSilhouetteContourWeight;

  std::vector<std::string> only;
  bool held_out = false, from_truth = false;
  const auto usage = [&] {
    fmt::print(stderr,
               "usage: {} [--gradient-sigma S] [--denoise SPATIAL,RANGE] [--objects a,b]\n"
               "          [--refine NAME=VALUE,...]  (integrability, scale, smoothness, prior,\n"
               "          iterations, levels, coarsest, tolerance, contour:\n"
               "          SfsRefinementOptions)\n"
               "          [--lights benchmark|held-out] [--from-truth]\n",
               argv[0]);
    return 2;
  };
  for (int i = 1; i < argc; i += 2) {
    const std::string flag = argv[i], value = i + 1 < argc ? argv[i + 1] : "";
    if (flag == "--gradient-sigma" && !value.empty()) {
      settings.gradient.sigma = std::stof(value);
    } else if (flag == "--denoise" && !value.empty()) {
      const std::vector<std::string> parts = split(value);
      settings.denoise.spatial_sigma = std::stof(parts[0]);
      if (parts.size() > 1) settings.denoise.range_sigma_deg = std::stof(parts[1]);
    } else if (flag == "--objects" && !value.empty()) {
      only = split(value);
    } else if (flag == "--lights" && (value == "benchmark" || value == "held-out")) {
      held_out = value == "held-out";
    } else if (flag == "--from-truth") {
      from_truth = true;
      --i;
    } else if (flag == "--refine" && !value.empty()) {
      for (const std::string& assignment : split(value))
        if (!set_refine_option(settings.refine, assignment)) return usage();
    } else {
      return usage();
    }
  }

  const fs::path data = data_folder();
  std::error_code ec;
  if (!fs::is_directory(data / "diligent", ec) || !fs::is_directory(data / "mozart", ec)) {
    fmt::print("bench_sfs_accuracy: skipped (no evaluation data at {})\n", data.string());
    return 0;
  }
  const auto start = std::chrono::steady_clock::now();

  // The table's objects in order; a row's noise seed follows from its place in the whole table,
  // so that --objects subsets repeat the whole table's noisy rows.
  const std::vector<std::string> all{"ball",    "bear", "buddha", "cat",     "cow",   "goblet",
                                     "harvest", "pot1", "pot2",   "reading", "mozart"};
  std::vector<Object> objects;
  for (const std::string& name : all) {
    if (!only.empty() && std::find(only.begin(), only.end(), name) == only.end()) continue;
    objects.push_back(name == "mozart" ? mozart(data / "mozart")
                                       : diligent_object(data / "diligent" / name));
  }

  // A light `slant` degrees from the view axis, its tilt `azimuth` degrees from image right
  // toward up.
  const auto at = [](const char* name, double slant, double azimuth) {
    const double s = slant * std::numbers::pi / 180, a = azimuth * std::numbers::pi / 180;
    return Light{name,
                 Eigen::Vector3d(std::sin(s) * std::cos(a), std::sin(s) * std::sin(a), std::cos(s))
                     .cast<float>()};
  };
  const std::vector<Light> lights =
      held_out ? std::vector<Light>{at("s15a200", 15, 200), at("s25a70", 25, 70),
                                    at("s35a290", 35, 290), at("s45a150", 45, 150)}
               : std::vector<Light>{
                     {"frontal", {0, 0, 1}},
                     // 30° off the view axis, toward the upper right: (0.354, 0.354, 0.866).
                     {"oblique",
                      Eigen::Vector3f(std::sqrt(0.125f), std::sqrt(0.125f), std::sqrt(0.75f))}};

  std::vector<Method> methods{
      {"formula", [](const Case&, const Image& f) { return f; }},
      {"+denoise", [&](const Case&, const Image& f) { return denoised(f, settings); }},
      {"refine", [&](const Case& c, const Image& f) { return refined(c, f, settings); }},
      {"est.light",
       [&](const Case& c, const Image&) { return formula(c, c.estimated.light, settings); }},
  };
  if (from_truth)
    methods.push_back({"from truth", [&](const Case& c, const Image&) {
                         return refined(c, c.object->truth, settings);
                       }});

  fmt::print(
      "\nSingle-light SFS on Lambertian renders (albedo 1, no ambient); range from a calibration "
      "sphere rendered under the same light and noise; noise: Gaussian sigma {} (seed {}).\n"
      "Gradient: {}; denoise: bilateral, spatial sigma {} px, range sigma {} deg.\n"
      "Mean angular error in degrees over the pixels the formula keeps (valid = their share of "
      "the mask). est.light = the formula with estimate_light's light (range as calibrated); "
      "light est. = that light's angle to the true one.\n\n",
      kNoiseSigma, kSeed,
      settings.gradient.sigma > 0
          ? fmt::format("derivative of Gaussian, sigma {} px", settings.gradient.sigma)
          : std::string("central differences"),
      settings.denoise.spatial_sigma, settings.denoise.range_sigma_deg);
  std::string header = fmt::format("{:<9} {:<8} {:<6} {:>6}", "object", "light", "noise", "valid");
  for (const Method& m : methods) header += fmt::format(" {:>9}", m.name);
  header += fmt::format(" {:>10}", "light est.");
  if (held_out) header += fmt::format(" {:>7}", "ref/fml");
  fmt::print("{}\n{}\n", header, std::string(header.size(), '-'));

  std::vector<double> sums(methods.size() + 1, 0.0);
  int rows = 0;
  for (const Object& object : objects)
    for (const Light& light : lights)
      for (bool noisy : {false, true}) {
        const auto place = std::find(all.begin(), all.end(), object.name) - all.begin();
        const unsigned seed =
            kSeed +
            unsigned(2 * (place * std::ptrdiff_t(lights.size()) + (&light - lights.data())) +
                     noisy);
        Case c{&object,
               &light,
               noisy,
               render(object.truth, light.direction, noisy, seed),
               mask_of(object.truth),
               calibrate(light.direction, noisy, seed + 1000),
               {}};
        c.estimated = estimate_light(c.intensity, c.mask, c.intensity.bounds());
        const Image first = formula(c, light.direction, settings);
        const AngularErrorStats coverage = angular_error(first, object.truth, first.bounds());
        std::int64_t masked = 0;
        for (int y = c.mask.bounds().y0; y < c.mask.bounds().y1; ++y)
          for (int x = c.mask.bounds().x0; x < c.mask.bounds().x1; ++x)
            masked += c.mask.at(x, y, 0) > 0.5f;
        std::string line = fmt::format("{:<9} {:<8} {:<6} {:>5.1f}%", object.name, light.name,
                                       noisy ? fmt::format("{}", kNoiseSigma) : "clean",
                                       100.0 * double(coverage.pixels) / double(masked));
        std::vector<double> errors;
        for (std::size_t m = 0; m < methods.size(); ++m) {
          const Image normals = methods[m].run(c, first);
          // Over the formula's valid pixels, so every column is measured on the same set.
          const double error =
              angular_error(normals, object.truth, normals.bounds(), mask_of(first)).mean_deg;
          sums[m] += error;
          errors.push_back(error);
          line += fmt::format(" {:>9.2f}", error);
        }
        const double light_error = angle_deg(c.estimated.light, light.direction);
        sums.back() += light_error;
        line += fmt::format(" {:>10.2f}", light_error);
        if (held_out) line += fmt::format(" {:>7.3f}", errors[2] / errors[0]);
        fmt::print("{}\n", line);
        std::fflush(stdout);
        ++rows;
      }
  std::string mean = fmt::format("{:<9} {:<8} {:<6} {:>6}", "mean", "", "", "");
  for (std::size_t m = 0; m < sums.size(); ++m)
    mean += m < methods.size() ? fmt::format(" {:>9.2f}", sums[m] / rows)
                               : fmt::format(" {:>10.2f}", sums[m] / rows);
  fmt::print("{}\n{}\n", std::string(header.size(), '-'), mean);

  // The same table, continued: photometric stereo, its methods in the rows.
  if (only.empty() || std::find(only.begin(), only.end(), "ball") != only.end()) {
    const fs::path ball = data / "diligent" / "ball";
    fmt::print("{:<9} {:<8} {:<6} {:>6} {:<26} {:>9} {:>9} {:>7} {:>7}\n", "ball", "96 real",
               "photos", "", "photometric stereo", "mean", "median", "<5 deg", "time s");
    photometric_stereo_rows(
        ball, [](const std::string& method, const AngularErrorStats& e, double seconds) {
          fmt::print("{:<9} {:<8} {:<6} {:>6} {:<26} {:>9.2f} {:>9.2f} {:>6.1f}% {:>7.2f}\n", "",
                     "", "", "", method, e.mean_deg, e.median_deg, 100 * e.within_5_deg, seconds);
        });
    fmt::print("{}\n", std::string(header.size(), '-'));
  }
  fmt::print("\n{} single-light rows in {:.1f} s\n", rows,
             std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}
