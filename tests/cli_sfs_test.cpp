// SPDX-License-Identifier: Apache-2.0
// `crease sfs` as a user runs it (the built program, CREASE_EXE, via posix_spawn): normals of a
// rendered sphere round-trip within 1°, the light estimate is printed and stamped, calibration
// and denoising work from the command line, and each bad input exits 2 naming it, leaving
// nothing behind.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "evaluation/angular_error.h"
#include "evaluation/lambertian.h"
#include "evaluation/parametric_mesh.h"
#include "io/camera_file.h"
#include "io/image_file.h"
#include "io/mesh_file.h"
#include "nodes/mesh/depth_buffer.h"
#include "nodes/mesh/mesh_shading.h"
#include "tests/cli_run.h"
#include "tests/test_files.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;
using test::TempDir;

using test::run_crease;
using test::RunResult;

constexpr int kSize = 161;
constexpr double kRadius = 70;
const Eigen::Vector3f kLight = Eigen::Vector3f(0.4f, 0.3f, 0.866f).normalized();

Image sphere_normals() {
  Image n(Rect::from_size(kSize, kSize), 4);
  const double c = (kSize - 1) / 2.0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      double u = (x - c) / kRadius, v = (c - y) / kRadius, rr = u * u + v * v;
      if (rr >= 1) continue;
      float* p = n.pixel(x, y);
      p[0] = float(u), p[1] = float(v), p[2] = float(std::sqrt(1 - rr)), p[3] = 1;
    }
  return n;
}

// The pixels within 0.95 of the radius: where the formula is measured (see the node tests).
Image inner_disk() {
  Image m(Rect::from_size(kSize, kSize), 1);
  const double c = (kSize - 1) / 2.0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      m.at(x, y, 0) = std::hypot(x - c, y - c) < 0.95 * kRadius ? 1.0f : 0.0f;
  return m;
}

ImageHeader header_for(std::vector<std::string> channels, const Rect& frame) {
  ImageHeader h;
  h.data_window = h.display_window = frame;
  h.channel_types.assign(channels.size(), PixelType::Float);
  h.channel_names = std::move(channels);
  return h;
}

void write(const fs::path& path, const Image& pixels, std::vector<std::string> channels,
           PixelType type = PixelType::Float) {
  AtomicOutput out(path, {});
  WriteOptions options;
  options.type = type;
  write_image(out, pixels, header_for(std::move(channels), pixels.bounds()), options);
}

// A grey photo of the sphere as an RGB float EXR (untagged float: the working space), under
// `light` with this albedo and ambient, optionally with Gaussian noise.
void write_photo(const fs::path& path, const Eigen::Vector3f& light, float albedo = 1,
                 float ambient = 0, float noise = 0) {
  Image grey(Rect::from_size(kSize, kSize), 1);
  render_lambertian(grey, sphere_normals(), grey.bounds(), {light, albedo, ambient});
  std::mt19937 random(17);
  std::normal_distribution<float> gauss(0, noise > 0 ? noise : 1);
  Image rgb(grey.bounds(), 3);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      float v = grey.at(x, y, 0) + (noise > 0 ? gauss(random) : 0.0f);
      for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = v;
    }
  write(path, rgb, {"R", "G", "B"});
}

// The sphere's silhouette as an 8-bit PNG, as masks usually come.
void write_mask(const fs::path& path) {
  Image normals = sphere_normals(), mask(normals.bounds(), 1);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) mask.at(x, y, 0) = normals.at(x, y, 3);
  write(path, mask, {"Y"}, PixelType::UInt8);
}

double inner_error(const fs::path& normals) {
  ImageFile file = read_image(normals);
  EXPECT_EQ(file.header.channel_names, (std::vector<std::string>{"R", "G", "B", "A"}));
  return angular_error(file.pixels, sphere_normals(), file.pixels.bounds(), inner_disk()).mean_deg;
}

std::string metadata(const fs::path& path, const std::string& name) {
  ImageFile file = read_image(path);
  return std::string(file.header.metadata.get_string(name, ""));
}

class CliSfs : public ::testing::Test {
 protected:
  void SetUp() override {
    write_photo(dir / "sphere.exr", kLight);
    write_mask(dir / "mask.png");
  }
  std::string at(const std::string& name) const { return (dir / name).string(); }
  // Nothing but the inputs: no output, no temporary.
  void expect_only_inputs() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir.path()))
      names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"mask.png", "sphere.exr"}));
  }
  TempDir dir;
};

TEST_F(CliSfs, RoundTripOfARenderedSphereWithinOneDegree) {
  RunResult r = run_crease({"sfs", at("sphere.exr"), "-o", at("n.exr"), "--light", "0.4,0.3,0.866",
                            "--mask", at("mask.png"), "--range", "0,1"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_LT(inner_error(dir / "n.exr"), 1.0);
  EXPECT_EQ(metadata(dir / "n.exr", "crease:light_source"), "given");
  EXPECT_EQ(metadata(dir / "n.exr", "crease:range"), "0,1");
  EXPECT_NE(metadata(dir / "n.exr", "crease:command").find("sfs"), std::string::npos);
  // One progress line per unit: read, mask, range, shape from shading, write.
  EXPECT_NE(r.err.find("sfs 1/5"), std::string::npos) << r;
  EXPECT_NE(r.err.find("sfs 5/5"), std::string::npos) << r;
}

TEST_F(CliSfs, EstimatedLightIsPrintedAndStamped) {
  RunResult r = run_crease({"sfs", at("sphere.exr"), "-o", at("n.exr"), "--estimate-light",
                            "--mask", at("mask.png"), "--range", "0,1"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("estimated light"), std::string::npos) << r;
  EXPECT_EQ(metadata(dir / "n.exr", "crease:light_source"), "estimated");
  float x = 0, y = 0, z = 0;
  ASSERT_EQ(std::sscanf(metadata(dir / "n.exr", "crease:light").c_str(), "%f,%f,%f", &x, &y, &z),
            3);
  EXPECT_LT(
      std::acos(std::min(1.0f, Eigen::Vector3f(x, y, z).dot(kLight))) * 180 / std::numbers::pi,
      1.0);
  EXPECT_LT(inner_error(dir / "n.exr"), 1.5);
}

TEST_F(CliSfs, CalibrationSphereGivesTheRange) {
  // A dimmer photo with ambient: the range is measured from the same sphere as a target.
  write_photo(dir / "sphere.exr", kLight, 0.6f, 0.1f);
  fs::copy_file(dir / "sphere.exr", dir / "target.exr");
  fs::copy_file(dir / "mask.png", dir / "target_mask.png");
  RunResult r = run_crease({"sfs", at("sphere.exr"), "-o", at("n.exr"), "--light", "0.4,0.3,0.866",
                            "--mask", at("mask.png"), "--calibration", at("target.exr"),
                            "--calibration-mask", at("target_mask.png")});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_LT(inner_error(dir / "n.exr"), 1.0);
  float imin = 0, imax = 0;
  ASSERT_EQ(std::sscanf(metadata(dir / "n.exr", "crease:range").c_str(), "%f,%f", &imin, &imax), 2);
  EXPECT_NEAR(imin, 0.1f, 0.01f);
  EXPECT_NEAR(imax, 0.7f, 0.01f);
}

TEST_F(CliSfs, AnAlbedoMapIsDividedOut) {
  // The left half of the sphere has albedo 0.4: without the map its normals tilt toward shadow.
  Image photo = read_image(dir / "sphere.exr").pixels, albedo(photo.bounds(), 1);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      albedo.at(x, y, 0) = x < kSize / 2 ? 0.4f : 1.0f;
      for (int c = 0; c < 3; ++c) photo.at(x, y, c) *= albedo.at(x, y, 0);
    }
  write(dir / "sphere.exr", photo, {"R", "G", "B"});
  write(dir / "albedo.exr", albedo, {"Y"});
  std::vector<std::string> args{"sfs",    at("sphere.exr"), "--light", "0.4,0.3,0.866",
                                "--mask", at("mask.png"),   "--range", "0,1"};
  std::vector<std::string> blind = args, divided = args;
  blind.insert(blind.end(), {"-o", at("blind.exr")});
  divided.insert(divided.end(), {"-o", at("divided.exr"), "--albedo", at("albedo.exr")});
  ASSERT_EQ(run_crease(blind).code, 0);
  ASSERT_EQ(run_crease(divided).code, 0);
  EXPECT_LT(inner_error(dir / "divided.exr"), 1.0);
  EXPECT_GT(inner_error(dir / "blind.exr"), 5.0);
}

TEST_F(CliSfs, DenoiseLowersTheErrorOnANoisyPhoto) {
  write_photo(dir / "sphere.exr", kLight, 1, 0, 0.02f);
  std::vector<std::string> base{
      "sfs",          at("sphere.exr"), "--light", "0.4,0.3,0.866",    "--mask",
      at("mask.png"), "--range",        "0,1",     "--gradient-sigma", "1"};
  std::vector<std::string> plain = base, filtered = base;
  plain.insert(plain.end(), {"-o", at("plain.exr")});
  filtered.insert(filtered.end(), {"-o", at("filtered.exr"), "--denoise", "2,20"});
  ASSERT_EQ(run_crease(plain).code, 0);
  ASSERT_EQ(run_crease(filtered).code, 0);
  double before = inner_error(dir / "plain.exr"), after = inner_error(dir / "filtered.exr");
  EXPECT_LT(after, 0.8 * before) << before << "° → " << after << "°";
}

TEST_F(CliSfs, ThreadCountDoesNotChangeTheOutput) {
  for (const char* threads : {"1", "2"})
    ASSERT_EQ(run_crease({"--threads", threads, "-q", "sfs", at("sphere.exr"), "-o",
                          at(std::string("t") + threads + ".exr"), "--light", "0.4,0.3,0.866",
                          "--gradient-sigma", "1.5", "--denoise", "2"})
                  .code,
              0);
  Image one = read_image(dir / "t1.exr").pixels, two = read_image(dir / "t2.exr").pixels;
  ASSERT_EQ(one.bounds(), two.bounds());
  EXPECT_EQ(std::memcmp(one.data(), two.data(), std::size_t(one.bounds().area()) * 4 * 4), 0);
}

TEST_F(CliSfs, BadInputExitsTwoNamingItAndLeavesNothing) {
  const std::string out = at("n.exr");
  struct Case {
    std::vector<std::string> args;
    std::string named;
  };
  // A flat photo: Imax = Imin inside the mask.
  const std::vector<Case> cases{
      {{"--light", "0,0,0"}, "--light 0,0,0"},
      {{"--light", "nan,0,1"}, "--light nan,0,1"},
      {{"--light", "0.2,0.1"}, "--light 0.2,0.1"},
      {{"--light", "0,0.3,-1"}, "--light 0,0.3,-1"},
      {{"--light", "0,0,1", "--range", "0.6,0.2"}, "--range 0.6,0.2"},
      {{"--light", "0,0,1", "--mask", at("missing.png")}, "missing.png"},
      {{"--estimate-light"}, "--mask"},
      {{"--light", "0,0,1", "--estimate-light", "--mask", at("mask.png")}, "--light"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args{"sfs", at("sphere.exr"), "-o", out};
    args.insert(args.end(), c.args.begin(), c.args.end());
    RunResult r = run_crease(args);
    EXPECT_EQ(r.code, 2) << c.named << ": " << r;
    EXPECT_NE(r.err.find(c.named), std::string::npos) << r;
    expect_only_inputs();
  }

  RunResult missing = run_crease({"sfs", at("nothing.exr"), "-o", out, "--light", "0,0,1"});
  EXPECT_EQ(missing.code, 2) << missing;
  EXPECT_NE(missing.err.find("nothing.exr"), std::string::npos) << missing;
  expect_only_inputs();

  Image flat(Rect::from_size(kSize, kSize), 3, 0.5f);
  write(dir / "sphere.exr", flat, {"R", "G", "B"});
  RunResult constant = run_crease(
      {"sfs", at("sphere.exr"), "-o", out, "--light", "0,0,1", "--mask", at("mask.png")});
  EXPECT_EQ(constant.code, 2) << constant;
  EXPECT_NE(constant.err.find("sphere.exr"), std::string::npos) << constant;
  EXPECT_NE(constant.err.find("Imax"), std::string::npos) << constant;
  expect_only_inputs();
}

// Photometric stereo from the command line: six rendered photos under known lights (one of them
// at twice the intensity, given in the lights file) recover the sphere within 0.1°.
TEST_F(CliSfs, PhotometricStereoRecoversTheSphere) {
  const std::vector<Eigen::Vector3f> lights{{0.0f, 0.0f, 1.0f},    {0.5f, 0.0f, 0.866f},
                                            {-0.5f, 0.0f, 0.866f}, {0.0f, 0.5f, 0.866f},
                                            {0.0f, -0.5f, 0.866f}, {0.35f, 0.35f, 0.866f}};
  std::string lines;
  std::vector<std::string> args{"sfs"};
  for (std::size_t k = 0; k < lights.size(); ++k) {
    const float intensity = k == 2 ? 2.0f : 1.0f;
    write_photo(dir / fmt::format("ps{}.exr", k), lights[k].normalized(), intensity);
    lines += fmt::format("{} {} {} {} {} {}\n", lights[k].x(), lights[k].y(), lights[k].z(),
                         intensity, intensity, intensity);
    args.push_back(at(fmt::format("ps{}.exr", k)));
  }
  std::FILE* f = std::fopen(at("lights.txt").c_str(), "w");
  std::fputs(lines.c_str(), f);
  std::fclose(f);
  args.insert(args.end(), {"--lights", at("lights.txt"), "--mask", at("mask.png"), "-o",
                           at("n.exr"), "--albedo-output", at("albedo.exr")});
  RunResult r = run_crease(args);
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_LT(inner_error(dir / "n.exr"), 0.1);
  ImageFile albedo = read_image(dir / "albedo.exr");
  EXPECT_NEAR(albedo.pixels.at(kSize / 2, kSize / 2, 1), 1.0f, 1e-3f);

  // Fewer than three photos, and a light count that differs from the image count.
  RunResult two = run_crease(
      {"sfs", at("ps0.exr"), at("ps1.exr"), "--lights", at("lights.txt"), "-o", at("m.exr")});
  EXPECT_EQ(two.code, 2) << two;
  EXPECT_NE(two.err.find("three"), std::string::npos) << two;
  RunResult count = run_crease({"sfs", at("ps0.exr"), at("ps1.exr"), at("ps2.exr"), "--lights",
                                at("lights.txt"), "-o", at("m.exr")});
  EXPECT_EQ(count.code, 2) << count;
  EXPECT_NE(count.err.find("lights.txt"), std::string::npos) << count;
  // A photo of another size.
  write(dir / "ps5.exr", Image(Rect::from_size(kSize - 1, kSize), 3, 0.5f), {"R", "G", "B"});
  args.back() = at("a2.exr");
  args[args.size() - 3] = at("m.exr");
  RunResult size = run_crease(args);
  EXPECT_EQ(size.code, 2) << size;
  EXPECT_NE(size.err.find("ps5.exr"), std::string::npos) << size;
  EXPECT_FALSE(fs::exists(dir / "m.exr"));
  EXPECT_FALSE(fs::exists(dir / "a2.exr"));
}

// --refine runs the optimisation after the formula: on the sphere, where the formula is already
// accurate, it must stay within a degree and say so in its progress.
TEST_F(CliSfs, RefineKeepsTheSphereAccurate) {
  RunResult r = run_crease({"sfs", at("sphere.exr"), "-o", at("n.exr"), "--light", "0.4,0.3,0.866",
                            "--mask", at("mask.png"), "--range", "0,1", "--refine"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("refine"), std::string::npos) << r;
  EXPECT_LT(inner_error(dir / "n.exr"), 1.0);
}

// --silhouette: the mask's outline as occluding contour reaches the refinement (its normals
// change, and stay within a degree on the sphere, whose outline is one); without --refine or
// --mask it is refused.
TEST_F(CliSfs, SilhouetteReachesTheRefinementAndNeedsRefineAndMask) {
  const std::vector<std::string> common{"sfs",           at("sphere.exr"), "--light",
                                        "0.4,0.3,0.866", "--range",        "0,1",
                                        "--mask",        at("mask.png")};
  std::vector<std::string> plain = common, outline = common;
  plain.insert(plain.end(), {"--refine", "-o", at("plain.exr")});
  outline.insert(outline.end(), {"--refine", "--silhouette", "-o", at("outline.exr")});
  ASSERT_EQ(run_crease(plain).code, 0);
  const RunResult r = run_crease(outline);
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_LT(inner_error(dir / "outline.exr"), 1.0);
  const ImageFile a = read_image(dir / "plain.exr"), b = read_image(dir / "outline.exr");
  EXPECT_NE(std::memcmp(a.pixels.data(), b.pixels.data(),
                        sizeof(float) * std::size_t(a.pixels.channels()) *
                            std::size_t(a.pixels.bounds().area())),
            0);
  for (const std::vector<std::string>& bad :
       {std::vector<std::string>{"sfs", at("sphere.exr"), "--light", "0.4,0.3,0.866", "--range",
                                 "0,1", "--mask", at("mask.png"), "--silhouette", "-o",
                                 at("bad.exr")},
        std::vector<std::string>{"sfs", at("sphere.exr"), "--light", "0.4,0.3,0.866", "--range",
                                 "0,1", "--refine", "--silhouette", "-o", at("bad.exr")}}) {
    const RunResult e = run_crease(bad);
    EXPECT_EQ(e.code, 2) << e;
    EXPECT_NE(e.err.find("--silhouette"), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(dir / "bad.exr"));
  }
}

// --prior: a sphere mesh with a bump seen by a perspective camera, photographed as Lambert of
// its own interpolated normals, refined from the sphere without the bump: the refined normals
// find the bump, and the errors of the flags name what is wrong.
TEST_F(CliSfs, APriorMeshIsRefinedToThePhoto) {
  const Mesh prior = uv_sphere(50, 192, 384);
  // A Gaussian bump, 1.5 high with σ 6 (world units; about 1.3 and 5 pixels), pushed out along
  // the sphere's normal down and left of the view's centre, where the light is 48° off the
  // normal (where the normal faces the light, Lambert's cosine is flat to first order and a
  // single photo sees little of any detail).
  const Eigen::Vector3d top = Eigen::Vector3d(-0.25, -0.2, 1).normalized() * 50;
  Mesh truth = prior;
  for (Eigen::Vector3d& v : truth.positions)
    v += v.normalized() * 1.5 * std::exp(-(v - top).squaredNorm() / (2 * 36.0));
  const Camera camera = look_at({0, 0, 400}, {0, 0, 0}, {0, 1, 0}, 23, kSize, kSize);
  // A mesh's interpolated normals as the camera sees them.
  const auto seen_normals = [&](const Mesh& mesh) {
    const MeshShading shading(mesh, "mesh");
    const DepthBuffer seen(shading, camera);
    Image n(Rect::from_size(kSize, kSize), 4, 0.0f);
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x)
        if (const int t = seen.triangle(x, y); t >= 0) {
          const auto hit = seen.intersect(t, {x + 0.5, y + 0.5});
          const Eigen::Vector3d v =
              camera.image_vector_from_world(shading.evaluate(t, hit.barycentric).frame.normal)
                  .normalized();
          float* p = n.pixel(x, y);
          p[0] = float(v.x()), p[1] = float(v.y()), p[2] = float(v.z()), p[3] = 1;
        }
    return n;
  };
  const Image normals = seen_normals(truth), prior_normals = seen_normals(prior);
  Image grey(normals.bounds(), 1), rgb(normals.bounds(), 3), inner(normals.bounds(), 1, 0.0f);
  Image bump(normals.bounds(), 1, 0.0f);
  render_lambertian(grey, normals, grey.bounds(), {kLight, 0.8f, 0.05f});
  const Eigen::Vector2d centre = camera.project(top);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      for (int c = 0; c < 3; ++c) rgb.at(x, y, c) = grey.at(x, y, 0);
      inner.at(x, y, 0) = normals.at(x, y, 2) > 0.3f ? 1.0f : 0.0f;  // away from the outline
      bump.at(x, y, 0) = (Eigen::Vector2d(x + 0.5, y + 0.5) - centre).norm() < 12 ? 1.0f : 0.0f;
    }
  write(dir / "photo.exr", rgb, {"R", "G", "B"});
  write(dir / "inner.png", inner, {"Y"}, PixelType::UInt8);
  test::write_mesh(dir / "prior.obj", prior);
  {
    AtomicOutput out(dir / "camera.json", {});
    write_camera_file(out, camera);
  }
  const std::vector<std::string> common{"sfs",     at("photo.exr"), "-o",      at("n.exr"),
                                        "--light", "0.4,0.3,0.866", "--range", "0.05,0.85",
                                        "--mask",  at("inner.png")};
  std::vector<std::string> args = common;
  for (const char* a : {"--prior", "", "--camera", "", "--depth-output", ""}) args.push_back(a);
  args[args.size() - 5] = at("prior.obj");
  args[args.size() - 3] = at("camera.json");
  args[args.size() - 1] = at("z.exr");
  const RunResult r = run_crease(args);
  ASSERT_EQ(r.code, 0) << r;
  const ImageFile refined = read_image(dir / "n.exr");
  const double before = angular_error(prior_normals, normals, bump.bounds(), bump).mean_deg;
  const double after = angular_error(refined.pixels, normals, bump.bounds(), bump).mean_deg;
  const double elsewhere = angular_error(refined.pixels, normals, bump.bounds(), inner).mean_deg;
  std::printf("prior mesh: the bump %.2f° before, %.2f° refined; %.2f° over the sphere\n", before,
              after, elsewhere);
  EXPECT_GT(before, 3.0);
  EXPECT_LT(after, 0.3 * before);
  EXPECT_LT(elsewhere, 1.0);
  // The refined depth: camera z near the sphere's front (about 350 to 400).
  const ImageFile z = read_image(dir / "z.exr");
  const int c = kSize / 2;
  EXPECT_NEAR(z.pixels.at(c, c, 0), 350.0, 2.0);

  // Bad flags: exit 2 naming what is wrong, nothing written.
  fs::remove(dir / "n.exr");
  fs::remove(dir / "z.exr");
  struct Case {
    std::vector<std::string> extra;
    std::string named;
  };
  Camera small = camera;
  small.width = kSize - 1;
  {
    AtomicOutput out(dir / "small.json", {});
    write_camera_file(out, small);
  }
  const std::vector<Case> cases{
      {{"--prior", at("prior.obj")}, "--camera"},
      {{"--prior", at("prior.obj"), "--camera", at("small.json")}, "small.json"},
      {{"--prior", at("prior.obj"), "--camera", at("camera.json"), "--refine"}, "--refine"},
      {{"--prior", at("none.obj"), "--camera", at("camera.json")}, "none.obj"},
      {{"--prior", at("prior.obj"), "--prior-depth", at("photo.exr"), "--camera",
        at("camera.json")},
       "--prior-depth"},
      {{"--camera", at("camera.json")}, "--camera"},
      {{"--albedo-sigma", "3"}, "--albedo-sigma"},
  };
  for (const Case& k : cases) {
    std::vector<std::string> bad = common;
    bad.insert(bad.end(), k.extra.begin(), k.extra.end());
    const RunResult e = run_crease(bad);
    EXPECT_EQ(e.code, 2) << k.named << ": " << e;
    EXPECT_NE(e.err.find(k.named), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(dir / "n.exr"));
  }
}

}  // namespace
}  // namespace crease
