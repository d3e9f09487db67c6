// SPDX-License-Identifier: Apache-2.0
// Accuracy of the shape-from-shading refinement: Lambertian renders of known normal maps (Mozart
// from its depth, DiLiGenT ground truth), frontal and oblique light, clean and noisy; mean
// angular error of the closed-form estimate (the start) and of the refinement, and its time.
//   bench_sfs_refinement [OBJECT ...]   OBJECT: mozart or a DiLiGenT name (default: mozart ball
//   bear cat); data: $CREASE_SHARED_DATA or <source>/../shared/data, "skipped" when absent.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "evaluation/angular_error.h"
#include "evaluation/lambertian.h"
#include "io/image_file.h"
#include "nodes/image/image.h"
#include "nodes/normals/normal_integration.h"
#include "nodes/normals/shape_from_shading_refinement.h"

namespace fs = std::filesystem;
using crease::ConstImageView;
using crease::Image;
using crease::Rect;

namespace {

fs::path data_dir() {
  if (const char* env = std::getenv("CREASE_SHARED_DATA"); env && *env) return env;
  fs::path p = fs::path(CREASE_SOURCE_DIR) / "../shared/data";
  std::error_code ec;
  return fs::is_directory(p, ec) ? p : fs::path();
}

struct Object {
  std::string name;
  Image truth;  // 4 channels, A = mask
  Image mask;   // 1 channel
};

// Mozart's depth is a height in pixel units toward the camera, 0 outside the object.
Object mozart(const fs::path& dir) {
  Image depth = crease::read_image(dir / "depth.exr").pixels;
  const Rect r = depth.bounds();
  Image heights(r, 2), mask(r, 1);
  auto object = [&](int x, int y) { return r.contains(x, y) && depth.at(x, y, 0) > 0; };
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) {
      heights.at(x, y, 0) = depth.at(x, y, 0);
      heights.at(x, y, 1) = object(x, y) ? 1.0f : 0.0f;
    }
  Image truth(r, 4);
  crease::normals_from_heights(truth, heights, {}, r);
  // Only where central differences exist: the convention the data's images were made with.
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) {
      bool in = object(x, y) && object(x - 1, y) && object(x + 1, y) && object(x, y - 1) &&
                object(x, y + 1);
      mask.at(x, y, 0) = truth.at(x, y, 3) = in ? 1.0f : 0.0f;
    }
  // The data's own check of the convention: these normals reproduce its first photo.
  std::ifstream lights(dir / "light_directions.txt");
  crease::LambertianOptions lo;
  lights >> lo.light.x() >> lo.light.y() >> lo.light.z();
  Image photo = crease::read_image(dir / "image_01.exr").pixels, render(r, 1);
  crease::render_lambertian(render, truth, r, lo);
  double sum = 0;
  long count = 0;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x)
      if (truth.at(x, y, 3) > 0.5f) {
        sum += std::abs(render.at(x, y, 0) - photo.at(x, y, 0));
        ++count;
      }
  std::printf("mozart: normals from depth.exr reproduce image_01 to %.4f mean absolute error\n",
              sum / double(std::max(count, 1L)));
  return {"mozart", std::move(truth), std::move(mask)};
}

Object diligent(const fs::path& dir, const std::string& name) {
  Image truth = crease::read_image(dir / name / "normal_gt.exr").pixels;
  Image png = crease::read_image(dir / name / "mask.png").pixels;
  const Rect r = truth.bounds();
  Image mask(r, 1);
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) {
      bool in = png.at(x, y, 0) > 0.5f && truth.at(x, y, 3) > 0.5f;
      mask.at(x, y, 0) = in ? 1.0f : 0.0f;
      truth.at(x, y, 3) = in ? 1.0f : 0.0f;
    }
  return {name, std::move(truth), std::move(mask)};
}

// The closed-form estimate (the method's equations 1-2 with the minus sign), written here apart
// from nodes/normals/shape_from_shading.h as a second implementation: N = C·S − sqrt(1 − C²)·G/|G|,
// C = (I − Imin)/(Imax − Imin), G = ∇I − (∇I·S)S with ∇I by central differences (one-sided at the
// mask's edge) in camera y-up.
Image formula(const Image& intensity, const Image& mask, const Eigen::Vector3d& s, double imin,
              double imax) {
  const Rect r = intensity.bounds();
  Image n(r, 4, 0.0f);
  auto in = [&](int x, int y) { return r.contains(x, y) && mask.at(x, y, 0) > 0.5f; };
  auto d = [&](bool m, bool p, double vm, double vc, double vp) {
    return m && p ? 0.5 * (vp - vm) : p ? vp - vc : m ? vc - vm : 0.0;
  };
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) {
      if (!in(x, y)) continue;
      double i = intensity.at(x, y, 0);
      if (!(i > imin)) continue;
      auto at = [&](int xx, int yy) { return in(xx, yy) ? double(intensity.at(xx, yy, 0)) : 0.0; };
      Eigen::Vector3d grad(d(in(x - 1, y), in(x + 1, y), at(x - 1, y), i, at(x + 1, y)),
                           d(in(x, y + 1), in(x, y - 1), at(x, y + 1), i, at(x, y - 1)), 0.0);
      Eigen::Vector3d g = grad - grad.dot(s) * s;
      double c = std::min(1.0, (i - imin) / (imax - imin));
      if (!(g.norm() > 0)) continue;
      Eigen::Vector3d v = c * s - std::sqrt(1 - c * c) * g.normalized();
      for (int k = 0; k < 3; ++k) n.at(x, y, k) = float(v[k]);
      n.at(x, y, 3) = 1.0f;
    }
  return n;
}

// Gaussian noise by Box–Muller on a fixed 64-bit generator, so every run sees the same image.
void add_noise(Image& image, double sigma, std::uint64_t seed) {
  auto next = [&] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double((seed >> 11) & ((1ULL << 53) - 1)) + 0.5) / double(1ULL << 53);
  };
  const Rect r = image.bounds();
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) {
      double u = next(), v = next();
      image.at(x, y, 0) +=
          float(sigma * std::sqrt(-2 * std::log(u)) * std::cos(6.283185307179586 * v));
    }
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path data = data_dir();
  if (data.empty() || !fs::is_directory(data / "mozart") || !fs::is_directory(data / "diligent")) {
    std::printf("skipped: no shared data (set CREASE_SHARED_DATA or put it at ../shared/data)\n");
    return 0;
  }
  std::vector<std::string> names;
  for (int i = 1; i < argc; ++i) names.emplace_back(argv[i]);
  if (names.empty()) names = {"mozart", "ball", "bear", "cat"};

  const double sigma = 0.01;
  struct Light {
    const char* name;
    Eigen::Vector3d s;
  };
  const Light lights[] = {{"frontal", {0, 0, 1}},
                          {"oblique", Eigen::Vector3d(0.3536, 0.3536, 0.8660).normalized()}};
  std::printf(
      "Mean angular error (degrees) of the closed-form estimate and of its refinement, on\n"
      "Lambertian renders (albedo 1, no ambient) with Gaussian noise of sigma 0.01 or none;\n"
      "frontal light (0,0,1), oblique 30 deg toward the upper right. Goal: refined <= 0.6 x\n"
      "formula. wall/cpu: refinement time (cpu summed over threads); cover: share of the\n"
      "formula's pixels that the refinement kept.\n");
  std::printf("%-8s %-8s %-6s %8s %8s %6s %6s %7s %6s %5s\n", "object", "light", "noise", "formula",
              "refined", "ratio", "goal", "wall_s", "cpu_s", "cover");
  int met = 0, total = 0;
  for (const std::string& name : names) {
    Object obj = name == "mozart" ? mozart(data / "mozart") : diligent(data / "diligent", name);
    const Rect r = obj.truth.bounds();
    for (const Light& light : lights)
      for (bool noisy : {false, true}) {
        crease::LambertianOptions lo;
        lo.light = light.s.cast<float>();
        Image image(r, 1);
        crease::render_lambertian(image, obj.truth, r, lo);
        if (noisy) add_noise(image, sigma, 12345);
        Image start = formula(image, obj.mask, light.s, 0.0, 1.0);

        crease::SfsRefinementOptions ro;
        ro.light = light.s;
        Image refined(r, 4);
        const auto t0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();
        crease::refine_shape_from_shading(refined, start, image, obj.mask, r, ro);
        const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        // Both on the pixels both estimated (the refinement drops initial normals facing away
        // from the camera), so the two numbers compare alike.
        Image compare(r, 1);
        std::int64_t formula_pixels = 0, common = 0;
        for (int y = r.y0; y < r.y1; ++y)
          for (int x = r.x0; x < r.x1; ++x) {
            bool f = start.at(x, y, 3) > 0.5f, both = f && refined.at(x, y, 3) > 0.5f;
            formula_pixels += f;
            common += both;
            compare.at(x, y, 0) = both ? 1.0f : 0.0f;
          }
        auto before = crease::angular_error(start, obj.truth, r, compare);
        auto after = crease::angular_error(refined, obj.truth, r, compare);
        double ratio = after.mean_deg / before.mean_deg;
        bool ok = ratio <= 0.6;
        met += ok;
        ++total;
        std::printf("%-8s %-8s %-6s %8.2f %8.2f %6.2f %6s %7.2f %6.2f %5.3f\n", name.c_str(),
                    light.name, noisy ? "0.01" : "clean", before.mean_deg, after.mean_deg, ratio,
                    ok ? "met" : "MISSED", seconds, cpu,
                    double(common) / double(std::max<std::int64_t>(formula_pixels, 1)));
        std::fflush(stdout);
      }
  }
  std::printf("goal (refined <= 0.6 x formula) met on %d of %d cases\n", met, total);
  return 0;
}
