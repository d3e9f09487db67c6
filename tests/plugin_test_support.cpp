// SPDX-License-Identifier: Apache-2.0
#include "tests/plugin_test_support.h"

#include <cmath>
#include <limits>

#include <Imath/half.h>
#include <gtest/gtest.h>

#include "io/atomic_output.h"
#include "io/image_file.h"

namespace crease::test {
namespace fs = std::filesystem;

fs::path write_exr(const fs::path& path, const ConstImageView& pixels,
                   std::vector<std::string> channels, const std::string& colorspace) {
  ImageHeader header;
  header.format = "openexr";
  header.display_window = pixels.bounds();
  header.channel_names = std::move(channels);
  header.colorspace = colorspace;
  fs::create_directories(path.parent_path());
  AtomicOutput out(path, {});
  write_image(out, pixels, header, {});
  return path;
}

Image half_resolution(const ConstImageView& image) {
  const Rect b = image.bounds();
  const Rect h{b.x0 / 2, b.y0 / 2, b.x1 / 2, b.y1 / 2};
  Image half(h, image.channels());
  for (int y = h.y0; y < h.y1; ++y)
    for (int x = h.x0; x < h.x1; ++x)
      for (int c = 0; c < image.channels(); ++c)
        half.at(x, y, c) =
            0.25f * (image.pixel(2 * x, 2 * y)[c] + image.pixel(2 * x + 1, 2 * y)[c] +
                     image.pixel(2 * x, 2 * y + 1)[c] + image.pixel(2 * x + 1, 2 * y + 1)[c]);
  return half;
}

Difference compare(const ConstImageView& a, const ConstImageView& b, const Rect& r) {
  Difference d;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x)
      for (int c = 0; c < 4; ++c) {
        const float u = a.pixel(x, y)[c], v = b.pixel(x, y)[c];
        if (u == v || (std::isnan(u) && std::isnan(v))) continue;
        ++d.differing;
        const double e = std::isnan(u) || std::isnan(v) ? std::numeric_limits<double>::infinity()
                                                        : std::abs(double(u) - double(v));
        d.max = std::max(d.max, e);
      }
  return d;
}

double mode_tolerance(const ofx_host::RenderMode& mode, double float_tolerance, double magnitude) {
  const bool half = mode.sloppy && mode.sloppy_depth == ofx::kOfxBitDepthHalf;
  return float_tolerance + (half ? std::ldexp(1.0, -11) * magnitude : 0.0);
}

Image read_rgba(const fs::path& path) {
  ImageFile f = read_image(path);
  Image rgba(f.pixels.bounds(), 4);
  const Rect b = f.pixels.bounds();
  for (int y = b.y0; y < b.y1; ++y)
    for (int x = b.x0; x < b.x1; ++x)
      for (int c = 0; c < 4; ++c)
        rgba.at(x, y, c) = c < f.pixels.channels() ? f.pixels.at(x, y, c) : 1.0f;
  return rgba;
}

ofx_host::InputImage at_scale(const Image& full, int top, const ofx_host::RenderMode& mode,
                              ofx_host::ImageLayout layout) {
  ofx_host::InputImage in{mode.scale == 1 ? full : half_resolution(full),
                          mode.scale == 1 ? top : top / 2, layout, 1};
  if (mode.sloppy && mode.sloppy_depth == ofx::kOfxBitDepthHalf) {
    float* p = in.pixels.data();
    for (std::size_t i = 0; i < in.pixels.size(); ++i) p[i] = float(Imath::half(p[i]));
  }
  return in;
}

int top_at_scale(int top, const ofx_host::RenderMode& mode) {
  return mode.scale == 1 ? top : top / 2;
}

std::vector<double> expect_matches_cli(
    const std::function<ofx_host::NodeRun(const ofx_host::RenderMode&)>& make_run,
    const std::function<fs::path(const ofx_host::RenderMode&, const ofx_host::NodeRun&)>& cli,
    double float_tolerance, double magnitude) {
  std::vector<double> worst;
  for (const ofx_host::RenderMode& mode : ofx_host::standard_modes()) {
    SCOPED_TRACE(mode.name);
    const ofx_host::NodeRun run = make_run(mode);
    const fs::path expected_path = cli(mode, run);
    if (expected_path.empty()) return worst;  // the program failed: cli() reported it
    const ofx_host::RunResult r = ofx_host::run_node(run, mode);
    EXPECT_EQ(r.status, 0) << ofx_host::describe(r);
    EXPECT_EQ(r.unreleased_images, 0u);
    if (r.status != 0) return worst;
    const Image expected = read_rgba(expected_path);
    // A strict host renders the node's region of definition; a sloppy one its own frame (the
    // union of the inputs', or the project's), where the node has nothing to say outside its
    // region of definition: RGBA = 0 there.
    const Rect common = intersect(r.output.bounds(), expected.bounds());
    if (mode.sloppy) {
      EXPECT_FALSE(common.empty());
      const Rect b = r.output.bounds();
      long nonzero = 0;
      for (int y = b.y0; y < b.y1; ++y)
        for (int x = b.x0; x < b.x1; ++x)
          if (!expected.bounds().contains(x, y))
            for (int c = 0; c < 4; ++c) nonzero += r.output.at(x, y, c) != 0;
      EXPECT_EQ(nonzero, 0) << "samples outside the node's region of definition are not 0";
    } else {
      EXPECT_EQ(r.output.bounds(), expected.bounds());
    }
    if (common.empty()) return worst;
    const Difference d = compare(r.output, expected, common);
    EXPECT_LE(d.max, mode_tolerance(mode, float_tolerance, magnitude))
        << d.differing << " samples differ";
    worst.push_back(d.max);
  }
  return worst;
}

}  // namespace crease::test
