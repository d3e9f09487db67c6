// SPDX-License-Identifier: Apache-2.0
// Photometric stereo on DiLiGenT "ball" (Shi et al. 2016/2019), read in place from
// ../shared/data: mean and median angular error of plain least squares and of the robust fit,
// against the ground truth, beside the benchmark's own least-squares result.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "io/image_file.h"
#include "io/light_file.h"
#include "nodes/angular_error.h"
#include "nodes/copy_channels.h"
#include "nodes/error.h"
#include "nodes/photometric_stereo.h"

namespace fs = std::filesystem;
using namespace crease;

namespace {

fs::path shared_data() {
  if (const char* env = std::getenv("CREASE_SHARED_DATA"); env && *env) return env;
  return fs::path(CREASE_SOURCE_DIR) / "../shared/data";
}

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

struct Row {
  std::string method;
  AngularErrorStats error;
  double seconds = 0;
};

}  // namespace

int main() {
  const fs::path ball = shared_data() / "diligent/ball";
  if (!fs::is_directory(ball)) {
    std::printf("bench_ps_accuracy: skipped: no shared data (looked for %s)\n",
                ball.string().c_str());
    return 0;
  }
  try {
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

    std::vector<Row> rows;
    rows.push_back({"DiLiGenT's least squares (normal_l2_baseline.exr)",
                    angular_error(baseline, truth, region, mask), 0});
    auto run = [&](const std::string& method, const PhotometricStereoOptions& options) {
      Image normals(region, 4);
      auto t0 = std::chrono::steady_clock::now();
      photometric_stereo(normals, {}, views, lights, mask, region, options);
      double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      rows.push_back({method, angular_error(normals, truth, region, mask), s});
      return normals;
    };
    Image plain = run("least squares (Crease)", PhotometricStereoOptions::least_squares());
    PhotometricStereoOptions trimmed;
    trimmed.robust_iterations = 0;
    run("rank trimmed, no reweighting", trimmed);
    run("robust (defaults)", {});
    PhotometricStereoOptions clipped;
    clipped.saturation_level = 1.0f;  // 16-bit white: these values were clipped
    run("robust, clipped values rejected", clipped);
    AngularErrorStats agree = angular_error(plain, baseline, region, mask);

    std::printf("DiLiGenT ball, %zu photos, %lld pixels in the mask\n", photos.size(),
                (long long)rows[0].error.pixels);
    std::printf("%-52s %9s %9s %9s %8s %8s %8s\n", "method", "mean deg", "median", "max", "<5 deg",
                "pixels", "time s");
    for (const Row& r : rows)
      std::printf("%-52s %9.3f %9.3f %9.2f %7.1f%% %8lld %8.3f\n", r.method.c_str(),
                  r.error.mean_deg, r.error.median_deg, r.error.max_deg, 100 * r.error.within_5_deg,
                  (long long)r.error.pixels, r.seconds);
    std::printf("Crease least squares vs normal_l2_baseline.exr: %.3f deg mean, %.3f max\n",
                agree.mean_deg, agree.max_deg);
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_ps_accuracy: %s\n", e.what());
    return e.kind() == ErrorKind::BadInput ? 2 : 1;
  }
  return 0;
}
