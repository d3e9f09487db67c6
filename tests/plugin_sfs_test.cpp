// SPDX-License-Identifier: Apache-2.0
// The normals-from-photos nodes rendered through the test host in every mode equal `crease sfs`
// on the same photos; bad parameters and inputs come back as an error status and a message.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Core>
#include <Eigen/LU>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "io/atomic_output.h"
#include "io/camera_file.h"
#include "tests/cli_run.h"
#include "tests/plugin_test_support.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;
using namespace test::ofx_host;
using test::TempDir;

constexpr Rect kData{-8, 6, 64, 58};  // rows (y down), even
constexpr int kTop = 60;
const Eigen::Vector3f kLight = Eigen::Vector3f(0.35f, 0.25f, 0.9f).normalized();

// A bumpy ellipsoid under `light` (Lambert, ambient 0.05), RGB in the working space, and its
// silhouette: a photo with shading detail at several scales, and a dark backdrop.
struct Photo {
  Image rgb, mask;
};
Photo bumpy_photo(const Rect& w, const Eigen::Vector3f& light, double albedo = 0.9) {
  Photo p{Image(w, 3), Image(w, 1)};
  const double cx = 0.5 * (w.x0 + w.x1), cy = 0.5 * (w.y0 + w.y1);
  const double rx = 0.42 * w.width(), ry = 0.44 * w.height();
  for (int y = w.y0; y < w.y1; ++y)
    for (int x = w.x0; x < w.x1; ++x) {
      const double u = (x + 0.5 - cx) / rx, v = -(y + 0.5 - cy) / ry;
      const double r2 = u * u + v * v;
      double intensity = 0.02;
      if (r2 < 1) {
        Eigen::Vector3d n(u + 0.12 * std::sin(0.7 * x), v + 0.1 * std::cos(0.5 * y),
                          std::sqrt(1 - r2));
        n.normalize();
        intensity = 0.05 + albedo * std::max(0.0, n.dot(light.cast<double>()));
      }
      const float rgb[3] = {0.9f, 0.75f, 0.6f};
      for (int c = 0; c < 3; ++c) p.rgb.at(x, y, c) = float(intensity) * rgb[c];
      p.mask.at(x, y, 0) = r2 < 1 ? 1.0f : 0.0f;
    }
  return p;
}

std::string light_text(const Eigen::Vector3f& s) {
  return fmt::format("{},{},{}", s.x(), s.y(), s.z());
}

fs::path run_cli(const std::vector<std::string>& args, const fs::path& output) {
  const test::RunResult r = test::run_crease(args);
  EXPECT_EQ(r.code, 0) << r;
  return r.code == 0 ? output : fs::path();
}

// `crease sfs` on the node run's Source (its RGB or RGBA, ACEScg) and Mask, written to files
// named after `prefix`, with `args` after them: the output's path (empty when the program failed).
fs::path cli_sfs(const std::string& prefix, const NodeRun& run,
                 const std::vector<std::string>& args) {
  const Image& source = run.inputs.at("Source").pixels;
  std::vector<std::string> channels{"R", "G", "B", "A"};
  channels.resize(std::size_t(source.channels()));
  test::write_exr(prefix + "_photo.exr", source, channels, "ACEScg");
  test::write_exr(prefix + "_mask.exr", run.inputs.at("Mask").pixels, {"Y"});
  std::vector<std::string> line{"sfs",    prefix + "_photo.exr", "-o", prefix + "_n.exr",
                                "--mask", prefix + "_mask.exr"};
  line.insert(line.end(), args.begin(), args.end());
  return run_cli(line, prefix + "_n.exr");
}

ImageLayout components(const char* c) {
  ImageLayout l;
  l.components = c;
  return l;
}

NodeRun sfs_run(const Photo& photo, const RenderMode& mode, int top = kTop) {
  NodeRun run;
  run.plugin = "org.crease.ShapeFromShading";
  run.inputs["Source"] = test::at_scale(photo.rgb, top, mode, components("OfxImageComponentRGB"));
  run.inputs["Mask"] = test::at_scale(photo.mask, top, mode, components("OfxImageComponentAlpha"));
  run.values["light"] = {kLight.x(), kLight.y(), kLight.z()};
  run.output_top = test::top_at_scale(top, mode);
  return run;
}

bool has_message(const RunResult& r, const std::string& needle) {
  return std::any_of(r.messages.begin(), r.messages.end(),
                     [&](const std::string& m) { return m.find(needle) != std::string::npos; });
}

// The node fails on `run` with a message containing `needle`.
void expect_failure(const NodeRun& run, const RenderMode& mode, const std::string& needle) {
  const RunResult r = run_node(run, mode);
  EXPECT_EQ(r.status, 1) << describe(r);
  EXPECT_TRUE(has_message(r, needle)) << describe(r);
}

TEST(PluginShapeFromShading, EqualsCreaseSfsInEveryModeWithAutoRangeAndDenoise) {
  TempDir dir;
  const Photo photo = bumpy_photo(kData, kLight);
  const auto worst = test::expect_matches_cli(
      [&](const RenderMode& mode) {
        NodeRun run = sfs_run(photo, mode);
        run.values["denoise"] = {1};
        run.values["denoise_spatial"] = {2};
        run.values["gradient_sigma"] = {1.5};
        return run;
      },
      [&](const RenderMode& mode, const NodeRun& run) {
        const double k = mode.scale;
        return cli_sfs((dir / mode.name).string(), run,
                       {"--light", light_text(kLight), "--gradient-sigma",
                        fmt::format("{}", 1.5 * k), "--denoise", fmt::format("{},30", 2 * k)});
      },
      0, 2);
  ASSERT_EQ(worst.size(), 4u);
  EXPECT_EQ(worst[0], 0);
}

// A host offering only the Filter context (Source in, Output out) loads the node and renders it
// as the General context does: as the program does.
TEST(PluginShapeFromShading, AFilterOnlyHostRendersItAsTheCli) {
  TempDir dir;
  const Photo photo = bumpy_photo(kData, kLight);
  test::expect_matches_cli(
      [&](const RenderMode& mode) {
        NodeRun run = sfs_run(photo, mode);
        run.context = kOfxImageEffectContextFilter;
        run.host_contexts = {kOfxImageEffectContextFilter};
        return run;
      },
      [&](const RenderMode& mode, const NodeRun& run) {
        // The default gradient sigma, 1 full-resolution pixel, at the mode's scale.
        return cli_sfs(
            (dir / mode.name).string(), run,
            {"--light", light_text(kLight), "--gradient-sigma", fmt::format("{}", mode.scale)});
      },
      0, 2);
}

// With Estimate light the node fits the light to the Mask's silhouette and shading, as
// `crease sfs --estimate-light` does (on the image each mode holds), and ignores the light
// parameter; without a Mask it fails with a message.
TEST(PluginShapeFromShading, AnEstimatedLightEqualsCreaseSfsEstimateLight) {
  TempDir dir;
  const Photo photo = bumpy_photo(kData, kLight);
  const auto worst = test::expect_matches_cli(
      [&](const RenderMode& mode) {
        NodeRun run = sfs_run(photo, mode);
        run.values["estimate_light"] = {1};
        run.values["light"] = {0, 0, 1};  // not used
        return run;
      },
      [&](const RenderMode& mode, const NodeRun& run) {
        return cli_sfs((dir / mode.name).string(), run,
                       {"--estimate-light", "--gradient-sigma", fmt::format("{}", mode.scale)});
      },
      0, 2);
  ASSERT_EQ(worst.size(), 4u);
  EXPECT_EQ(worst[0], 0);

  const RenderMode mode = standard_modes()[0];
  NodeRun run = sfs_run(photo, mode);
  run.values["estimate_light"] = {1};
  run.inputs.erase("Mask");
  const RunResult r = run_node(run, mode);
  EXPECT_EQ(r.status, 1) << describe(r);
  EXPECT_TRUE(has_message(r, "Estimate light needs the Mask")) << describe(r);
}

TEST(PluginShapeFromShading, ManualRangeAndAPremultipliedSourceEqualTheCli) {
  // A premultiplied Source (A = 0.5 everywhere) is unpremultiplied before the luminance, so the
  // result is the straight photo's; the division rounds, hence the tolerance.
  TempDir dir;
  const Photo photo = bumpy_photo(kData, kLight);
  Image rgba(kData, 4);
  for (int y = kData.y0; y < kData.y1; ++y)
    for (int x = kData.x0; x < kData.x1; ++x) {
      for (int c = 0; c < 3; ++c) rgba.at(x, y, c) = photo.rgb.at(x, y, c);
      rgba.at(x, y, 3) = 0.5f;
    }
  ImageLayout premultiplied;
  premultiplied.premultiplied = true;
  test::expect_matches_cli(
      [&](const RenderMode& mode) {
        NodeRun run = sfs_run(photo, mode);
        run.inputs["Source"] = test::at_scale(rgba, kTop, mode, premultiplied);
        run.values["range"] = {1};
        run.values["imin"] = {0.04};
        run.values["imax"] = {0.85};
        return run;
      },
      [&](const RenderMode& mode, const NodeRun& run) {
        return cli_sfs((dir / mode.name).string(), run,
                       {"--light", light_text(kLight), "--range", "0.04,0.85", "--gradient-sigma",
                        fmt::format("{}", mode.scale)});
      },
      0, 2);
}

TEST(PluginShapeFromShading, ByteAndShortPhotosClipAtTheTopCodeAsTheCliDoes) {
  // An integer image's top code is a clipped intensity: the node drops those pixels, as the
  // program drops the pixels of a float file at --saturation 1 (here the same values).
  TempDir dir;
  Photo photo = bumpy_photo(kData, kLight, 1.3);  // bright enough to clip near the highlight
  for (const char* depth : {"OfxBitDepthByte", "OfxBitDepthShort"}) {
    SCOPED_TRACE(depth);
    const double levels = std::string(depth) == "OfxBitDepthByte" ? 255 : 65535;
    Image quantised = photo.rgb;
    long clipped = 0;
    for (std::size_t i = 0; i < quantised.size(); ++i) {
      float& v = quantised.data()[i];
      v = float(std::lround(std::clamp(double(v), 0.0, 1.0) * levels)) / float(levels);
      clipped += v >= 1.0f;
    }
    ASSERT_GT(clipped, 10);
    const RenderMode mode = standard_modes()[0];
    ImageLayout layout = components("OfxImageComponentRGB");
    layout.depth = depth;
    layout.fixed_depth = true;
    NodeRun run = sfs_run(photo, mode);
    run.inputs["Source"] = {photo.rgb, kTop, layout, 1};
    const RunResult r = run_node(run, mode);
    ASSERT_EQ(r.status, 0) << describe(r);
    const std::string p = (dir / depth).string();
    test::write_exr(p + "_photo.exr", quantised, {"R", "G", "B"}, "ACEScg");
    test::write_exr(p + "_mask.exr", photo.mask, {"Y"});
    const fs::path out =
        run_cli({"sfs", p + "_photo.exr", "-o", p + "_n.exr", "--light", light_text(kLight),
                 "--mask", p + "_mask.exr", "--saturation", "1"},
                p + "_n.exr");
    ASSERT_FALSE(out.empty());
    const Image expected = test::read_rgba(out);
    // The host's conversion (v / 255) and the file's may round the last bit differently.
    EXPECT_LE(test::compare(r.output, expected, kData).max, 1e-4);
  }
}

TEST(PluginShapeFromShading, CalibrationSphereEqualsTheCli) {
  TempDir dir;
  const Photo photo = bumpy_photo(kData, kLight);
  const Photo sphere = bumpy_photo(Rect{0, 0, 48, 48}, kLight, 0.7);
  test::expect_matches_cli(
      [&](const RenderMode& mode) {
        NodeRun run = sfs_run(photo, mode);
        run.inputs["Calibration"] =
            test::at_scale(sphere.rgb, 48, mode, components("OfxImageComponentRGB"));
        run.inputs["CalibrationMask"] =
            test::at_scale(sphere.mask, 48, mode, components("OfxImageComponentAlpha"));
        run.values["calibration"] = {1};
        return run;
      },
      [&](const RenderMode& mode, const NodeRun& run) {
        const std::string p = (dir / mode.name).string();
        test::write_exr(p + "_sphere.exr", run.inputs.at("Calibration").pixels, {"R", "G", "B"},
                        "ACEScg");
        test::write_exr(p + "_sphere_mask.exr", run.inputs.at("CalibrationMask").pixels, {"Y"});
        return cli_sfs(p, run,
                       {"--light", light_text(kLight), "--calibration", p + "_sphere.exr",
                        "--calibration-mask", p + "_sphere_mask.exr", "--gradient-sigma",
                        fmt::format("{}", mode.scale)});
      },
      0, 2);
}

TEST(PluginShapeFromShading, BadParametersAndMissingInputsAreErrorsWithMessages) {
  const Photo photo = bumpy_photo(kData, kLight);
  for (const RenderMode& mode : standard_modes()) {
    SCOPED_TRACE(mode.name);
    NodeRun behind = sfs_run(photo, mode);
    behind.values["light"] = {0.2, 0.1, -0.9};
    RunResult r = run_node(behind, mode);
    EXPECT_EQ(r.status, 1) << describe(r);
    EXPECT_TRUE(has_message(r, "light")) << describe(r);

    NodeRun no_target = sfs_run(photo, mode);
    no_target.values["calibration"] = {2};
    r = run_node(no_target, mode);
    EXPECT_EQ(r.status, 1) << describe(r);
    EXPECT_TRUE(has_message(r, "Calibration input is not connected")) << describe(r);

    NodeRun wide = sfs_run(photo, mode);  // the gradient's sigma is in square pixels
    wide.inputs["Source"].par = wide.inputs["Mask"].par = 2.0;
    r = run_node(wide, mode);
    EXPECT_EQ(r.status, 1) << describe(r);
    EXPECT_TRUE(has_message(r, "pixel aspect ratio of 2")) << describe(r);

    NodeRun flat = sfs_run(photo, mode);  // Imax below Imin
    flat.values["range"] = {1};
    flat.values["imin"] = {0.5};
    flat.values["imax"] = {0.2};
    r = run_node(flat, mode);
    EXPECT_EQ(r.status, 1) << describe(r);
    EXPECT_TRUE(has_message(r, "must exceed Imin")) << describe(r);

    // Values the host let through beyond the declared bounds (a 10000 px Gaussian allocated
    // about 24 GB) or past a menu's end are errors naming the parameter.
    NodeRun wider = sfs_run(photo, mode);
    wider.values["gradient_sigma"] = {10000};
    r = run_node(wider, mode);
    EXPECT_EQ(r.status, 1) << describe(r);
    EXPECT_TRUE(has_message(r, "Gradient sigma: 10000 is outside its range 0 to 100"))
        << describe(r);
    NodeRun past = sfs_run(photo, mode);
    past.values["range"] = {7};
    r = run_node(past, mode);
    EXPECT_EQ(r.status, 1) << describe(r);
    EXPECT_TRUE(has_message(r, "Intensity range: option 7 does not exist")) << describe(r);
    EXPECT_EQ(r.unreleased_images, 0u);
  }
}

// With the PriorDepth input and the photo's camera file, the node refines the prior against
// the photo as `crease sfs --prior-depth --camera` does, in every mode (a proxy render's camera
// scaled with it); without the camera file, it fails with a message.
TEST(PluginShapeFromShading, APriorDepthEqualsCreaseSfsPriorDepth) {
  TempDir dir;
  constexpr int kWidth = 48, kHeight = 40;
  const Photo photo = bumpy_photo(Rect::from_size(kWidth, kHeight), kLight);
  // The prior: the bumpy ellipsoid's smooth base as depth, about 100 units from the camera.
  const Camera camera = look_at({0, 0, 100}, {0, 0, 0}, {0, 1, 0}, 30, kWidth, kHeight);
  Image depth(photo.mask.bounds(), 1, std::numeric_limits<float>::quiet_NaN());
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const double u = (x + 0.5 - 0.5 * kWidth) / (0.42 * kWidth);
      const double v = (y + 0.5 - 0.5 * kHeight) / (0.44 * kHeight);
      if (u * u + v * v < 1) depth.at(x, y, 0) = float(100 - 12 * std::sqrt(1 - u * u - v * v));
    }
  const auto write_camera = [](const fs::path& path, Camera c, double scale) {
    c.width = int(std::lround(c.width * scale));
    c.height = int(std::lround(c.height * scale));
    c.K.row(0) *= scale;
    c.K.row(1) *= scale;
    AtomicOutput out(path, {});
    write_camera_file(out, c);
  };
  write_camera(dir / "camera.json", camera, 1);
  const auto node_run = [&](const RenderMode& mode) {
    NodeRun run = sfs_run(photo, mode, kHeight);
    run.inputs["PriorDepth"] =
        test::at_scale(depth, kHeight, mode, components("OfxImageComponentAlpha"));
    run.strings["camera_file"] = (dir / "camera.json").string();
    run.values["prior_iterations"] = {3};
    return run;
  };
  const auto worst = test::expect_matches_cli(
      node_run,
      [&](const RenderMode& mode, const NodeRun& run) {
        const std::string p = (dir / mode.name).string();
        write_camera(p + "_camera.json", camera, mode.scale);
        test::write_exr(p + "_depth.exr", run.inputs.at("PriorDepth").pixels, {"Y"});
        return cli_sfs(p, run,
                       {"--light", light_text(kLight), "--prior-depth", p + "_depth.exr",
                        "--camera", p + "_camera.json", "--prior-iterations", "3", "--albedo-sigma",
                        fmt::format("{}", 6 * mode.scale)});
      },
      0, 2);
  ASSERT_EQ(worst.size(), 4u);
  EXPECT_EQ(worst[0], 0);

  const RenderMode mode = standard_modes()[0];
  NodeRun no_camera = node_run(mode);
  no_camera.strings.erase("camera_file");
  expect_failure(no_camera, mode, "camera file");
}

// With Refine and Silhouette mask, the node refines the formula's normals over the whole photo
// as `crease sfs --refine --silhouette` does, in every mode (a proxy render refines the halved
// photo, as the program does on it).
NodeRun refine_run(const Photo& photo, const RenderMode& mode) {
  NodeRun run = sfs_run(photo, mode);
  run.values["refine"] = {1};
  run.values["refine_iterations"] = {20};
  run.values["silhouette"] = {1};
  run.values["denoise"] = {1};
  return run;
}

TEST(PluginShapeFromShading, RefineEqualsCreaseSfsRefineWithSilhouetteAndDenoise) {
  TempDir dir;
  const Photo photo = bumpy_photo(kData, kLight);
  const auto worst = test::expect_matches_cli(
      [&](const RenderMode& mode) { return refine_run(photo, mode); },
      [&](const RenderMode& mode, const NodeRun& run) {
        return cli_sfs((dir / mode.name).string(), run,
                       {"--light", light_text(kLight), "--gradient-sigma",
                        fmt::format("{}", mode.scale), "--refine", "--refine-iterations", "20",
                        "--silhouette", "--denoise", fmt::format("{},30", 2 * mode.scale)});
      },
      0, 2);
  ASSERT_EQ(worst.size(), 4u);
  EXPECT_EQ(worst[0], 0);
}

// Silhouette without the Mask input, and Refine with the PriorDepth input, fail with messages.
TEST(PluginShapeFromShading, RefineFailsWithoutItsMaskOrWithAPrior) {
  const Photo photo = bumpy_photo(kData, kLight);
  const RenderMode mode = standard_modes()[0];
  NodeRun no_mask = refine_run(photo, mode);
  no_mask.inputs.erase("Mask");
  expect_failure(no_mask, mode, "needs the Mask input");
  NodeRun with_prior = refine_run(photo, mode);
  with_prior.inputs["PriorDepth"] =
      test::at_scale(photo.mask, kTop, mode, components("OfxImageComponentAlpha"));
  expect_failure(with_prior, mode, "exclude each other");
}

// Lights with their RGB intensities (by default four), and the photos they give.
struct LightSet {
  std::vector<Eigen::Vector3f> directions{
      {0.5f, 0.3f, 0.81f}, {-0.45f, 0.35f, 0.82f}, {0.05f, -0.55f, 0.83f}, {0.3f, -0.1f, 0.95f}};
  std::vector<Eigen::Vector3f> intensities{
      {1.0f, 1.0f, 1.0f}, {0.8f, 0.9f, 1.1f}, {1.2f, 1.1f, 0.9f}, {0.6f, 0.6f, 0.7f}};
  std::vector<Image> photos;
  Image mask;
  LightSet() { shoot(); }
  LightSet(std::vector<Eigen::Vector3f> d, std::vector<Eigen::Vector3f> e)
      : directions(std::move(d)), intensities(std::move(e)) {
    shoot();
  }
  void shoot() {
    for (std::size_t i = 0; i < directions.size(); ++i) {
      Photo p = bumpy_photo(kData, directions[i].normalized());
      for (int y = kData.y0; y < kData.y1; ++y)
        for (int x = kData.x0; x < kData.x1; ++x)
          for (int c = 0; c < 3; ++c) p.rgb.at(x, y, c) *= intensities[i][c];
      photos.push_back(std::move(p.rgb));
      mask = std::move(p.mask);
    }
  }
  std::string file_text() const {
    std::string text;
    for (std::size_t i = 0; i < directions.size(); ++i)
      text += fmt::format("{} {} {} {} {} {}\n", directions[i].x(), directions[i].y(),
                          directions[i].z(), intensities[i].x(), intensities[i].y(),
                          intensities[i].z());
    return text;
  }
};

NodeRun stereo_run(const LightSet& set, const RenderMode& mode) {
  NodeRun run;
  run.plugin = "org.crease.PhotometricStereo";
  for (std::size_t i = 0; i < set.photos.size(); ++i) {
    const std::string n = std::to_string(i + 1);
    run.inputs["Light" + n] =
        test::at_scale(set.photos[i], kTop, mode, components("OfxImageComponentRGB"));
    const Eigen::Vector3f& d = set.directions[i];
    const Eigen::Vector3f& e = set.intensities[i];
    run.values["light" + n + "_direction"] = {d.x(), d.y(), d.z()};
    run.values["light" + n + "_intensity"] = {e.x(), e.y(), e.z()};
  }
  run.inputs["Mask"] = test::at_scale(set.mask, kTop, mode, components("OfxImageComponentAlpha"));
  run.output_top = test::top_at_scale(kTop, mode);
  return run;
}

std::vector<std::string> stereo_cli_args(const LightSet& set, const NodeRun& run,
                                         const std::string& p) {
  std::vector<std::string> args{"sfs"};
  for (std::size_t i = 0; i < set.photos.size(); ++i) {
    const std::string file = fmt::format("{}_photo{}.exr", p, i + 1);
    test::write_exr(file, run.inputs.at("Light" + std::to_string(i + 1)).pixels, {"R", "G", "B"},
                    "ACEScg");
    args.push_back(file);
  }
  test::write_exr(p + "_mask.exr", run.inputs.at("Mask").pixels, {"Y"});
  test::write_text(p + "_lights.txt", set.file_text());
  for (const std::string& a :
       {std::string("--lights"), p + "_lights.txt", std::string("--mask"), p + "_mask.exr"})
    args.push_back(a);
  return args;
}

TEST(PluginPhotometricStereo, NormalsWithDenoiseEqualCreaseSfsInEveryMode) {
  TempDir dir;
  const LightSet set;
  const auto worst = test::expect_matches_cli(
      [&](const RenderMode& mode) {
        NodeRun run = stereo_run(set, mode);
        run.values["denoise"] = {1};
        return run;
      },
      [&](const RenderMode& mode, const NodeRun& run) {
        const std::string p = (dir / mode.name).string();
        std::vector<std::string> args = stereo_cli_args(set, run, p);
        for (const std::string& a : {std::string("-o"), p + "_n.exr", std::string("--denoise"),
                                     fmt::format("{},30", 2 * mode.scale)})
          args.push_back(a);
        return run_cli(args, p + "_n.exr");
      },
      0, 2);
  ASSERT_EQ(worst.size(), 4u);
  EXPECT_EQ(worst[0], 0);
}

TEST(PluginPhotometricStereo, AlbedoEqualsCreaseSfsAlbedoOutputInEveryMode) {
  TempDir dir;
  const LightSet set;
  test::expect_matches_cli(
      [&](const RenderMode& mode) {
        NodeRun run = stereo_run(set, mode);
        run.values["output"] = {1};
        return run;
      },
      [&](const RenderMode& mode, const NodeRun& run) {
        const std::string p = (dir / mode.name).string();
        std::vector<std::string> args = stereo_cli_args(set, run, p);
        for (const std::string& a :
             {std::string("-o"), p + "_n.exr", std::string("--albedo-output"), p + "_a.exr"})
          args.push_back(a);
        return run_cli(args, p + "_a.exr");
      },
      0, 1);
}

// A fresh node (no parameter touched) with its three required photos connected works: the
// default directions of those lights are far from coplanar, and the node equals the program
// given them as its lights file.
TEST(PluginPhotometricStereo, AFreshNodeWithThreePhotosWorksWithTheDefaultLights) {
  const PluginDeclaration d = declare_plugin("org.crease.PhotometricStereo");
  ASSERT_EQ(d.status, 0) << d.failed_action;
  std::vector<Eigen::Vector3f> directions;
  for (int i = 1; i <= 3; ++i)
    for (const DeclaredParam& p : d.params)
      if (p.name == fmt::format("light{}_direction", i)) {
        ASSERT_EQ(p.value.size(), 3u) << p.name;
        directions.push_back(
            Eigen::Vector3f(float(p.value[0]), float(p.value[1]), float(p.value[2])));
      }
  ASSERT_EQ(directions.size(), 3u);
  Eigen::Matrix3f m;
  for (int i = 0; i < 3; ++i) m.col(i) = directions[std::size_t(i)].normalized();
  EXPECT_GT(std::abs(m.determinant()), 0.3f) << "the default lights are nearly coplanar";

  TempDir dir;
  const LightSet set(directions, std::vector<Eigen::Vector3f>(3, Eigen::Vector3f::Ones()));
  test::expect_matches_cli(
      [&](const RenderMode& mode) {
        NodeRun run = stereo_run(set, mode);
        run.values.clear();  // a fresh node
        return run;
      },
      [&](const RenderMode& mode, const NodeRun& run) {
        const std::string p = (dir / mode.name).string();
        std::vector<std::string> args = stereo_cli_args(set, run, p);
        args.push_back("-o");
        args.push_back(p + "_n.exr");
        return run_cli(args, p + "_n.exr");
      },
      0, 2);
}

TEST(PluginPhotometricStereo, TooFewPhotosOrAMissingLightAreErrorsWithMessages) {
  const LightSet set;
  const RenderMode mode = standard_modes()[0];
  NodeRun run = stereo_run(set, mode);
  run.inputs.erase("Light3");
  RunResult r = run_node(run, mode);
  EXPECT_EQ(r.status, 1) << describe(r);
  EXPECT_TRUE(has_message(r, "the Light3 input is not connected")) << describe(r);
  run = stereo_run(set, mode);
  run.values["light2_direction"] = {0, 0, 0};
  r = run_node(run, mode);
  EXPECT_EQ(r.status, 1) << describe(r);
  EXPECT_TRUE(has_message(r, "light 2")) << describe(r);
}

// The normal output in another channel order, sign and packing (R = -y, G = x, B = z, packed
// 0-1) is the native output so stored, bit for bit; invalid pixels stay A = 0.
TEST(PluginShapeFromShading, NormalChannelsStoreTheOutputInTheirConvention) {
  const Photo photo = bumpy_photo(kData, kLight);
  const RenderMode mode = standard_modes()[0];
  const RunResult native = run_node(sfs_run(photo, mode), mode);
  ASSERT_EQ(native.status, 0) << describe(native);
  NodeRun run = sfs_run(photo, mode);
  run.values["normal_x"] = {1};
  run.values["normal_y"] = {3};
  run.values["normal_z"] = {2};
  run.values["normal_packed"] = {1};
  const RunResult r = run_node(run, mode);
  ASSERT_EQ(r.status, 0) << describe(r);
  ASSERT_EQ(r.output.bounds(), native.output.bounds());
  const Rect& b = r.output.bounds();
  long differing = 0;
  for (int y = b.y0; y < b.y1; ++y)
    for (int x = b.x0; x < b.x1; ++x) {
      const float* n = native.output.pixel(x, y);
      const float expected[4] = {-n[1] * 0.5f + 0.5f, n[0] * 0.5f + 0.5f, n[2] * 0.5f + 0.5f, n[3]};
      for (int k = 0; k < 4; ++k) differing += r.output.at(x, y, k) != expected[k];
    }
  EXPECT_EQ(differing, 0);
}

}  // namespace
}  // namespace crease
