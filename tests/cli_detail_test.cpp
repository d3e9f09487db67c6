// SPDX-License-Identifier: Apache-2.0
// `crease diff`, `apply` and `blend` as users and scripts see them: round trips on small
// generated maps (checked against the formulas and the nodes called directly) and the
// bad-input cases (exit 2, a message naming the file, nothing left behind).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/atomic_output.h"
#include "io/image_file.h"
#include "nodes/detail/normal_difference.h"
#include "tests/cli_run.h"
#include "tests/synthetic_normals.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;
using test::expect_bad_input;
using test::run_crease;
using test::RunResult;
using test::TempDir;
using test::write_text;

constexpr Rect kDisplay{0, 0, 56, 40};
constexpr Rect kData{6, 4, 46, 32};

/// Unit normals that differ per `seed`, with A = 0 on a few pixels.
Image normals(double seed, const Rect& window = kData) {
  return test::wavy_normals(seed, window);
}

fs::path write_exr(const fs::path& path, const ConstImageView& pixels,
                   std::vector<std::string> channels = {"R", "G", "B", "A"},
                   const Rect& display = kDisplay) {
  ImageHeader header;
  header.format = "openexr";
  header.display_window = display;
  header.channel_names = std::move(channels);
  fs::create_directories(path.parent_path());
  AtomicOutput out(path, {});
  write_image(out, pixels, header, {});
  return path;
}

double max_difference(const ConstImageView& a, const ConstImageView& b, const Rect& r) {
  double worst = 0;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x)
      for (int c = 0; c < 4; ++c)
        worst = std::max(worst, std::abs(double(a.pixel(x, y)[c]) - b.pixel(x, y)[c]));
  return worst;
}

// ---------------------------------------------------------------------------------------------
// diff

TEST(CliDiff, WritesTheDifferenceAsDataWithTheInputsWindows) {
  TempDir dir;
  Image e = normals(0.4), n = normals(2.1);
  write_exr(dir / "expression.exr", e);
  write_exr(dir / "neutral.exr", n);
  RunResult r = run_crease({"diff", (dir / "expression.exr").string(),
                            (dir / "neutral.exr").string(), "-o", (dir / "diff.exr").string()});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("diff 4/4 100%"), std::string::npos) << r;

  ImageFile d = read_image(dir / "diff.exr");
  EXPECT_EQ(d.header.channel_names, (std::vector<std::string>{"R", "G", "B", "A"}));
  EXPECT_EQ(d.header.colorspace, "Raw");
  EXPECT_EQ(d.header.data_window, kData);
  EXPECT_EQ(d.header.display_window, kDisplay);
  for (PixelType t : d.header.channel_types) EXPECT_EQ(t, PixelType::Float);
  for (int y = kData.y0; y < kData.y1; ++y)
    for (int x = kData.x0; x < kData.x1; ++x) {
      const bool valid = e.at(x, y, 3) > 0 && n.at(x, y, 3) > 0;
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(d.pixels.at(x, y, c), valid ? e.at(x, y, c) - n.at(x, y, c) : 0.0f);
      ASSERT_EQ(d.pixels.at(x, y, 3), valid ? 1.0f : 0.0f);
    }
}

TEST(CliDiff, MaskHighpassAndANormalLayerGiveWhatTheNodeGives) {
  TempDir dir;
  Image e = normals(0.9), n = normals(-1.3);
  // The expression's normals in an "N" layer after other channels: --channels picks them.
  Image layered(kData, 5);
  for (int y = kData.y0; y < kData.y1; ++y)
    for (int x = kData.x0; x < kData.x1; ++x) {
      float* p = layered.pixel(x, y);
      p[0] = 0.5f;
      std::copy(e.pixel(x, y), e.pixel(x, y) + 4, p + 1);
    }
  write_exr(dir / "expression.exr", layered, {"Z", "N.x", "N.y", "N.z", "N.w"});
  write_exr(dir / "neutral.exr", n, {"Z", "N.x", "N.y", "N.z"});  // 4 channels: Z, then xyz
  Image mask(kDisplay, 1);
  for (int y = kDisplay.y0; y < kDisplay.y1; ++y)
    for (int x = kDisplay.x0; x < kDisplay.x1; ++x) mask.at(x, y, 0) = float(x) / 56;
  write_exr(dir / "mask.exr", mask, {"Y"});

  // The neutral file's first channel is Z, not x: its normals are at channels 1-3.
  Image n_xyz(kData, 4);
  for (int y = kData.y0; y < kData.y1; ++y)
    for (int x = kData.x0; x < kData.x1; ++x) {
      float* p = n_xyz.pixel(x, y);
      p[0] = n.at(x, y, 1), p[1] = n.at(x, y, 2), p[2] = n.at(x, y, 3), p[3] = 1;
    }
  RunResult r =
      run_crease({"diff", (dir / "expression.exr").string(), (dir / "neutral.exr").string(), "-o",
                  (dir / "diff.exr").string(), "--channels", "N.x,N.y,N.z", "--mask",
                  (dir / "mask.exr").string(), "--highpass", "5"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("high-pass radius 5"), std::string::npos) << r;

  Image e_xyz(kData, 4);
  for (int y = kData.y0; y < kData.y1; ++y)
    for (int x = kData.x0; x < kData.x1; ++x) {
      std::copy(e.pixel(x, y), e.pixel(x, y) + 3, e_xyz.pixel(x, y));
      e_xyz.at(x, y, 3) = 1;  // --channels N.x,N.y,N.z: no validity read
    }
  Image want(kData, 4);
  normal_difference(want, e_xyz, n_xyz, mask, kData, {5});
  ImageFile d = read_image(dir / "diff.exr");
  EXPECT_EQ(max_difference(d.pixels, want, kData), 0.0);
  EXPECT_FLOAT_EQ(d.pixels.at(28, 10, 3), 0.5f);  // A = the mask at x = 28
}

// ---------------------------------------------------------------------------------------------
// apply

TEST(CliApply, AddAndRnmPutTheDetailBack) {
  TempDir dir;
  Image e = normals(0.4), n = normals(2.1);
  // Everything valid here: where the difference is invalid apply keeps the base, not E.
  for (Image* image : {&e, &n})
    for (int y = kData.y0; y < kData.y1; ++y)
      for (int x = kData.x0; x < kData.x1; ++x) image->at(x, y, 3) = 1;
  const std::string expression = write_exr(dir / "expression.exr", e).string();
  const std::string neutral = write_exr(dir / "neutral.exr", n).string();
  const std::string diff = (dir / "diff.exr").string();
  ASSERT_EQ(run_crease({"diff", expression, neutral, "-o", diff}).code, 0);

  for (const std::vector<std::string>& extra : std::vector<std::vector<std::string>>{
           {}, {"--mode", "rnm"}, {"--mode", "rnm", "--neutral", neutral}}) {
    const fs::path out = dir / "applied.exr";
    std::vector<std::string> args{"apply", neutral, diff, "-o", out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    RunResult r = run_crease(args);
    ASSERT_EQ(r.code, 0) << r;
    EXPECT_NE(r.err.find("apply"), std::string::npos) << r;
    ImageFile back = read_image(out);
    EXPECT_EQ(back.header.colorspace, "Raw");
    EXPECT_LT(max_difference(back.pixels, e, kData), 2e-6) << r;
    fs::remove(out);
  }

  // Strength 0 leaves the base.
  RunResult r = run_crease({"apply", neutral, diff, "-o", (dir / "zero.exr").string(), "--strength",
                            "0", "--mode", "rnm"});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_LT(max_difference(read_image(dir / "zero.exr").pixels, n, kData), 1e-6);

  expect_bad_input({"apply", neutral, diff, "-o", (dir / "x.exr").string(), "--neutral", neutral},
                   dir / "x.exr", {"--neutral", "rnm"});
  expect_bad_input({"apply", neutral, diff, "-o", (dir / "x.exr").string(), "--mode", "slerp"},
                   dir / "x.exr", {"--mode"});
}

// ---------------------------------------------------------------------------------------------
// blend

struct Space {
  fs::path examples;
  std::vector<Image> details;  ///< a, b, c
};

/// An expression space of three examples (a, b, c) with markers and difference maps; `json`
/// replaces EXAMPLES.json's text when given.
Space write_space(const TempDir& dir, const std::string& json = {}) {
  Space s;
  const fs::path root = dir / "space";
  write_text(root / "neutral.csv", "name,x,y\nbrow,10,5\nmouth,10,25\nnose,10,15\n");
  write_text(root / "a.csv", "name,x,y\nbrow,10,3\nmouth,10,25\nnose,10,15\n");
  write_text(root / "b.csv", "name,x,y\nnose,10,15\nmouth,12,27\nbrow,10,5\n");
  write_text(root / "c.csv", "name,x,y\nbrow,9,4\nmouth,8,23\nnose,10,15\n");
  const char* names[] = {"a", "b", "c"};
  for (int i = 0; i < 3; ++i) {
    Image d(kData, 4);
    Image e = normals(0.5 + i), n = normals(-0.7);
    normal_difference(d, e, n, {}, kData);
    write_exr(root / (std::string(names[i]) + "_diff.exr"), d);
    s.details.push_back(std::move(d));
  }
  s.examples = write_text(root / "EXAMPLES.json", json.empty() ? R"({
  "neutral": {"markers": "neutral.csv"},
  "examples": [
    {"name": "a", "markers": "a.csv", "detail": "a_diff.exr"},
    {"name": "b", "markers": "b.csv", "detail": "b_diff.exr"},
    {"name": "c", "markers": "c.csv", "detail": "c_diff.exr"}
  ],
  "rigid": ["nose"]
})"
                                                               : json);
  return s;
}

TEST(CliBlend, WeightsGiveTheWeightedSumAndOnlyWeightedMapsAreRead) {
  TempDir dir;
  Space s = write_space(dir);
  const fs::path weights = write_text(
      dir / "w.json", R"({"weights": {"neutral": 0.2, "a": 0.5, "c": 0.3}, "residual": 0.01})");
  const fs::path out = dir / "blend.exr";
  RunResult r =
      run_crease({"blend", s.examples.string(), "--weights", weights.string(), "-o", out.string()});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("a_diff.exr"), std::string::npos) << r;
  EXPECT_EQ(r.err.find("b_diff.exr"), std::string::npos) << r;  // weight 0: not read
  EXPECT_NE(r.err.find("blend 6/6 100%"), std::string::npos) << r;

  ImageFile d = read_image(out);
  EXPECT_EQ(d.header.colorspace, "Raw");
  EXPECT_EQ(d.header.data_window, kData);
  EXPECT_EQ(d.header.display_window, kDisplay);
  const Image& a = s.details[0];
  const Image& c = s.details[2];
  for (int y = kData.y0; y < kData.y1; ++y)
    for (int x = kData.x0; x < kData.x1; ++x) {
      for (int ch = 0; ch < 3; ++ch)
        ASSERT_NEAR(d.pixels.at(x, y, ch), 0.5f * a.at(x, y, ch) + 0.3f * c.at(x, y, ch), 1e-7);
      ASSERT_EQ(d.pixels.at(x, y, 3), std::min(a.at(x, y, 3), c.at(x, y, 3)));
    }

  // Weights that do not sum to 1: refused, or rescaled with --normalize.
  const fs::path doubled =
      write_text(dir / "doubled.json", R"({"weights": {"neutral": 1, "b": 1}})");
  expect_bad_input(
      {"blend", s.examples.string(), "--weights", doubled.string(), "-o", (dir / "x.exr").string()},
      dir / "x.exr", {doubled.string(), "sum to 2", "--normalize"});
  r = run_crease({"blend", s.examples.string(), "--weights", doubled.string(), "-o",
                  (dir / "half.exr").string(), "--normalize"});
  ASSERT_EQ(r.code, 0) << r;
  ImageFile half = read_image(dir / "half.exr");
  EXPECT_NEAR(half.pixels.at(20, 20, 0), 0.5f * s.details[1].at(20, 20, 0), 1e-7);
}

TEST(CliBlend, RegionsBlendEachRegionsWeights) {
  TempDir dir;
  Space s = write_space(dir);
  const fs::path root = dir / "space";
  Image left(kData, 1), right(kData, 1);
  for (int y = kData.y0; y < kData.y1; ++y)
    for (int x = kData.x0; x < kData.x1; ++x) {
      left.at(x, y, 0) = float(kData.x1 - 1 - x) / float(kData.width() - 1);
      right.at(x, y, 0) = 1 - left.at(x, y, 0);
    }
  write_exr(root / "left.exr", left, {"Y"}, kData);
  write_exr(root / "right.exr", right, {"Y"}, kData);
  const std::string regions =
      R"(, "regions": [{"mask": "left.exr", "markers": ["brow"]}, {"mask": "right.exr", "markers": ["mouth"]}]})";
  std::ifstream in(s.examples);
  std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  json = json.substr(0, json.rfind('}')) + regions;
  write_text(s.examples, json);
  const fs::path weights = write_text(dir / "w.json", R"({"weights": {"neutral": 1},
    "regions": [{"mask": "left.exr", "weights": {"a": 1}},
                {"mask": "right.exr", "weights": {"b": 0.4, "c": 0.6}}]})");
  const fs::path out = dir / "blend.exr";
  RunResult r =
      run_crease({"blend", s.examples.string(), "--weights", weights.string(), "-o", out.string()});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("per-region weights"), std::string::npos) << r;
  ImageFile d = read_image(out);
  double worst = 0;
  for (int y = kData.y0; y < kData.y1; ++y)
    for (int x = kData.x0; x < kData.x1; ++x) {
      const double m = left.at(x, y, 0);
      for (int ch = 0; ch < 3; ++ch) {
        const double want =
            m * s.details[0].at(x, y, ch) +
            (1 - m) * (0.4 * s.details[1].at(x, y, ch) + 0.6 * s.details[2].at(x, y, ch));
        worst = std::max(worst, std::abs(d.pixels.at(x, y, ch) - want));
      }
    }
  EXPECT_LT(worst, 1e-6);

  // Weights recorded for other masks, a count that differs, masks that do not sum to 1.
  const fs::path swapped = write_text(dir / "swapped.json", R"({"weights": {"neutral": 1},
    "regions": [{"mask": "right.exr", "weights": {"a": 1}}, {"weights": {"b": 1}}]})");
  expect_bad_input(
      {"blend", s.examples.string(), "--weights", swapped.string(), "-o", (dir / "x.exr").string()},
      dir / "x.exr", {swapped.string(), "regions[0]", "left.exr"});
  const fs::path one = write_text(
      dir / "one.json", R"({"weights": {"neutral": 1}, "regions": [{"weights": {"a": 1}}]})");
  expect_bad_input(
      {"blend", s.examples.string(), "--weights", one.string(), "-o", (dir / "x.exr").string()},
      dir / "x.exr", {one.string(), "1 region(s)", "defines 2"});
  write_exr(root / "right.exr", left, {"Y"}, kData);  // now both masks are `left`
  expect_bad_input(
      {"blend", s.examples.string(), "--weights", weights.string(), "-o", (dir / "x.exr").string()},
      dir / "x.exr", {s.examples.string(), "region masks sum to 1"});
}

TEST(CliBlend, AllWeightOnTheNeutralIsZeroDetail) {
  TempDir dir;
  Space s = write_space(dir);
  const fs::path weights = write_text(dir / "w.json", R"({"weights": {"neutral": 1}})");
  RunResult r = run_crease({"blend", s.examples.string(), "--weights", weights.string(), "-o",
                            (dir / "zero.exr").string()});
  ASSERT_EQ(r.code, 0) << r;
  ImageFile d = read_image(dir / "zero.exr");
  EXPECT_EQ(d.pixels.bounds(), kData);
  for (int y = kData.y0; y < kData.y1; ++y)
    for (int x = kData.x0; x < kData.x1; ++x)
      for (int c = 0; c < 4; ++c) ASSERT_EQ(d.pixels.at(x, y, c), c == 3 ? 1.0f : 0.0f);
}

// ---------------------------------------------------------------------------------------------
// Bad input: exit 2, the file named, nothing left behind.

TEST(CliDetailBadInput, MarkerNamesThatDoNotMatchAreListed) {
  TempDir dir;
  Space s = write_space(dir);
  write_text(dir / "space/b.csv", "name,x,y\nnose,10,15\nlip,12,27\n");
  const fs::path weights = write_text(dir / "w.json", R"({"weights": {"a": 1}})");
  expect_bad_input(
      {"blend", s.examples.string(), "--weights", weights.string(), "-o",
       (dir / "out.exr").string()},
      dir / "out.exr",
      {s.examples.string(), "examples[1].markers", "b.csv", "lacks brow, mouth", "has lip"});
}

TEST(CliDetailBadInput, MapsOfDifferentSizes) {
  TempDir dir;
  write_exr(dir / "expression.exr", normals(0.1));
  write_exr(dir / "neutral.exr", normals(0.2, Rect{6, 4, 40, 32}));
  expect_bad_input({"diff", (dir / "expression.exr").string(), (dir / "neutral.exr").string(), "-o",
                    (dir / "out.exr").string()},
                   dir / "out.exr",
                   {"neutral.exr: covers 34x28 at (6, 4)", "expression.exr covers 40x28"});
  expect_bad_input({"apply", (dir / "expression.exr").string(), (dir / "neutral.exr").string(),
                    "-o", (dir / "out.exr").string()},
                   dir / "out.exr", {"neutral.exr", "expression.exr", "same data window"});

  Space s = write_space(dir);
  Image small(Rect{6, 4, 30, 32}, 4, 0.0f);
  write_exr(dir / "space/c_diff.exr", small);
  const fs::path weights = write_text(dir / "w.json", R"({"weights": {"a": 1}})");
  expect_bad_input({"blend", s.examples.string(), "--weights", weights.string(), "-o",
                    (dir / "out.exr").string()},
                   dir / "out.exr",
                   {s.examples.string(), "examples[2].detail", "c_diff.exr covers 24x28",
                    "a_diff.exr (examples[0]) covers 40x28"});
}

TEST(CliDetailBadInput, ExamplesAndWeightsFiles) {
  TempDir dir;
  Space s = write_space(dir);
  const fs::path out = dir / "out.exr";
  auto blend = [&](const fs::path& examples, const fs::path& weights) {
    return std::vector<std::string>{"blend", examples.string(), "--weights", weights.string(),
                                    "-o",    out.string()};
  };
  const fs::path good = write_text(dir / "good.json", R"({"weights": {"a": 1}})");

  const fs::path none = write_text(dir / "space/none.json",
                                   R"({"neutral": {"markers": "neutral.csv"}, "examples": []})");
  expect_bad_input(blend(none, good), out, {none.string(), "examples: holds no examples"});

  const fs::path unknown =
      write_text(dir / "unknown.json", R"({"weights": {"a": 0.5, "smirk": 0.25, "frown": 0.25}})");
  expect_bad_input(blend(s.examples, unknown), out,
                   {unknown.string(), "unknown names frown, smirk", "neutral, a, b, c"});
  const fs::path negative =
      write_text(dir / "negative.json", R"({"weights": {"a": 1.5, "b": -0.5}})");
  expect_bad_input(blend(s.examples, negative), out,
                   {negative.string(), "weights.b: the weight -0.5 is negative"});

  const fs::path broken = write_text(dir / "space/broken.json",
                                     "{\n  \"neutral\": {\"markers\": \"neutral.csv\"}\n  "
                                     "\"examples\": []\n}\n");
  expect_bad_input(blend(broken, good), out, {broken.string() + ":3:12:", "not valid JSON"});
  const fs::path broken_weights = write_text(dir / "broken_w.json", "{\"weights\": {\"a\": 1,}}");
  expect_bad_input(blend(s.examples, broken_weights), out,
                   {broken_weights.string() + ":1:21:", "not valid JSON"});

  expect_bad_input(blend(dir / "space/absent.json", good), out, {"absent.json", "no such file"});
  fs::remove(dir / "space/c_diff.exr");
  expect_bad_input(blend(s.examples, good), out,
                   {"examples[2].detail", "c_diff.exr: no such file"});
}

TEST(CliDetailBadInput, OutputsThatAreInputsOrNotExr) {
  TempDir dir;
  const std::string e = write_exr(dir / "expression.exr", normals(0.1)).string();
  const std::string n = write_exr(dir / "neutral.exr", normals(0.2)).string();
  expect_bad_input({"diff", e, n, "-o", (dir / "diff.png").string()}, dir / "diff.png",
                   {"diff.png", "EXR"});
  const std::string before = [&] {
    std::ifstream in(n, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }();
  RunResult r = run_crease({"diff", e, n, "-o", n});
  EXPECT_EQ(r.code, 2) << r;
  EXPECT_NE(r.err.find("never overwrites"), std::string::npos) << r;
  std::ifstream in(n, std::ios::binary);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()),
            before);

  Space s = write_space(dir);
  const fs::path weights = write_text(dir / "w.json", R"({"weights": {"a": 1}})");
  r = run_crease({"blend", s.examples.string(), "--weights", weights.string(), "-o",
                  (dir / "space/b_diff.exr").string()});
  EXPECT_EQ(r.code, 2) << r;  // a detail map of the space is an input too
  EXPECT_NE(r.err.find("b_diff.exr"), std::string::npos) << r;
}

// ---------------------------------------------------------------------------------------------
// solve, and blend --markers

/// 3D markers: three rigid ones (r1-r3) and two that move with the expression (brow, mouth).
std::string marker_csv(const Eigen::Matrix<double, 5, 3>& p) {
  const char* names[] = {"r1", "r2", "r3", "brow", "mouth"};
  std::string text = "name,x,y,z\n";
  for (int i = 0; i < 5; ++i)
    text += fmt::format("{},{:.17g},{:.17g},{:.17g}\n", names[i], p(i, 0), p(i, 1), p(i, 2));
  return text;
}

struct Space3d {
  fs::path examples;
  Eigen::Matrix<double, 5, 3> neutral, a, b;
};

Space3d write_space_3d(const TempDir& dir) {
  Space3d s;
  s.neutral << 0, 0, 0, 4, 0, 0, 0, 3, 1, 2, 5, 0.5, 2, -3, 0.2;
  s.a = s.neutral;
  s.a.row(3) += Eigen::RowVector3d(0, 1.0, 0.2);  // brow raise
  s.b = s.neutral;
  s.b.row(4) += Eigen::RowVector3d(0.8, -0.5, 0);  // mouth open
  const fs::path root = dir / "space3d";
  write_text(root / "neutral.csv", marker_csv(s.neutral));
  write_text(root / "a.csv", marker_csv(s.a));
  write_text(root / "b.csv", marker_csv(s.b));
  for (const char* name : {"a", "b"}) {
    Image d(kData, 4);
    normal_difference(d, normals(name[0] == 'a' ? 0.3 : 1.7), normals(-0.7), {}, kData);
    write_exr(root / (std::string(name) + "_diff.exr"), d);
  }
  s.examples = write_text(root / "EXAMPLES.json", R"({
  "neutral": {"markers": "neutral.csv"},
  "examples": [
    {"name": "a", "markers": "a.csv", "detail": "a_diff.exr"},
    {"name": "b", "markers": "b.csv", "detail": "b_diff.exr"}
  ],
  "rigid": ["r1", "r2", "r3"]
})");
  return s;
}

/// The mix c0 neutral + c1 a + c2 b, moved by a head rotation about z and a translation.
Eigen::Matrix<double, 5, 3> frame(const Space3d& s, double c1, double c2, double angle) {
  Eigen::Matrix<double, 5, 3> mix = (1 - c1 - c2) * s.neutral + c1 * s.a + c2 * s.b;
  Eigen::Matrix3d rotation;
  rotation << std::cos(angle), -std::sin(angle), 0, std::sin(angle), std::cos(angle), 0, 0, 0, 1;
  Eigen::Matrix<double, 5, 3> moved = mix * rotation.transpose();
  moved.rowwise() += Eigen::RowVector3d(1.5, -2, 0.5);
  return moved;
}

std::vector<double> weights_in(const fs::path& path) {
  nlohmann::json j = nlohmann::json::parse(std::ifstream(path));
  return {j["weights"]["neutral"], j["weights"]["a"], j["weights"]["b"]};
}

TEST(CliSolve, RecoversTheMixThroughHeadMotion) {
  TempDir dir;
  Space3d s = write_space_3d(dir);
  const fs::path markers = write_text(dir / "frame.csv", marker_csv(frame(s, 0.25, 0.5, 0.3)));
  const fs::path out = dir / "w.json";
  RunResult r = run_crease({"solve", s.examples.string(), markers.string(), "-o", out.string()});
  ASSERT_EQ(r.code, 0) << r;
  std::vector<double> w = weights_in(out);
  EXPECT_NEAR(w[0], 0.25, 1e-9);
  EXPECT_NEAR(w[1], 0.25, 1e-9);
  EXPECT_NEAR(w[2], 0.5, 1e-9);
  EXPECT_LT(double(nlohmann::json::parse(std::ifstream(out))["residual"]), 1e-9);

  // blend --markers gives the map that blend --weights gives for the solved weights.
  const fs::path by_markers = dir / "m.exr", by_weights = dir / "w.exr";
  r = run_crease(
      {"blend", s.examples.string(), "--markers", markers.string(), "-o", by_markers.string()});
  ASSERT_EQ(r.code, 0) << r;
  r = run_crease(
      {"blend", s.examples.string(), "--weights", out.string(), "-o", by_weights.string()});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_EQ(max_difference(read_image(by_markers).pixels, read_image(by_weights).pixels, kData),
            0.0);
}

TEST(CliSolve, FrameSetsWriteOneWeightsFilePerFrameAndLambdaSmooths) {
  TempDir dir;
  Space3d s = write_space_3d(dir);
  for (int f = 1; f <= 4; ++f)
    write_text(dir / fmt::format("frame.{:04d}.csv", f),
               marker_csv(frame(s, 0.2 + 0.05 * (f % 2), 0.3 + 0.1 * (f % 2), 0.1 * f)));
  auto mean_flicker = [&](const std::string& lambda) {
    RunResult r = run_crease({"solve", s.examples.string(), (dir / "frame.####.csv").string(), "-o",
                              (dir / ("w" + lambda + ".####.json")).string(), "--frames", "1-4",
                              "--lambda", lambda});
    EXPECT_EQ(r.code, 0) << r;
    EXPECT_NE(r.err.find("solve 4/4"), std::string::npos) << r;
    double flicker = 0;
    for (int f = 2; f <= 4; ++f) {
      std::vector<double> now = weights_in(dir / fmt::format("w{}.{:04d}.json", lambda, f));
      std::vector<double> before = weights_in(dir / fmt::format("w{}.{:04d}.json", lambda, f - 1));
      for (int i = 0; i < 3; ++i) flicker += std::abs(now[i] - before[i]);
    }
    return flicker / 3;
  };
  const double free = mean_flicker("0"), smooth = mean_flicker("10");
  EXPECT_NEAR(free, 0.3, 1e-6);  // the true weights alternate by 0.05 + 0.1 + 0.15
  EXPECT_LT(smooth, 0.5 * free);

  expect_bad_input({"solve", s.examples.string(), (dir / "frame.0001.csv").string(), "-o",
                    (dir / "x.json").string(), "--lambda", "1"},
                   dir / "x.json", {"--lambda", "--frames"});
  expect_bad_input({"solve", s.examples.string(), (dir / "frame.0001.csv").string(), "-o",
                    (dir / "x.json").string(), "--frames", "1-4"},
                   dir / "x.json", {"frame token"});
  const fs::path missing = write_text(dir / "missing.csv", "name,x,y,z\nr1,0,0,0\n");
  expect_bad_input(
      {"solve", s.examples.string(), missing.string(), "-o", (dir / "x.json").string()},
      dir / "x.json", {"missing.csv", "r2"});
}

}  // namespace
}  // namespace crease
