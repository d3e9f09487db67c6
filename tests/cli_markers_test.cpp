// SPDX-License-Identifier: Apache-2.0
// `crease markers detect` and `crease triangulate` as users and scripts see them: round trips on
// photos, markers and cameras the test writes (checked against the positions they were made
// from), tracking over a frame sequence, and bad input (exit 2, a message naming the
// file, nothing left behind).
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/atomic_output.h"
#include "io/camera_file.h"
#include "io/colour.h"
#include "io/image_file.h"
#include "io/json_file.h"
#include "io/marker_file.h"
#include "tests/cli_run.h"
#include "tests/synthetic_markers.h"
#include "tests/test_support.h"

namespace crease {
namespace {
namespace fs = std::filesystem;
using test::expect_bad_input;
using test::run_crease;
using test::RunResult;
using test::TempDir;
using test::write_text;

void write_markers(const fs::path& path, const Markers& markers) {
  AtomicOutput out(path, {});
  write_marker_file(out, markers);
}

/// An untagged float EXR: the working space, as a linear render is.
void write_exr(const fs::path& path, const Image& pixels,
               std::vector<std::string> channels = {"R", "G", "B"}) {
  ImageHeader header;
  header.format = "openexr";
  header.display_window = pixels.bounds();
  header.channel_names = std::move(channels);
  AtomicOutput out(path, {});
  write_image(out, pixels, header, {});
}

const ColourConfig& shipped_config() {
  static const auto config =
      ColourConfig::from_file(fs::path(CREASE_SOURCE_DIR) / "ocio_config/config.ocio");
  return *config;
}

/// The working-space `pixels` as an 8-bit sRGB PNG, as a camera's JPEG or PNG stores a photo.
void write_srgb_png(const fs::path& path, Image pixels) {
  convert_colour(shipped_config(), pixels, pixels, pixels.bounds(),
                 {"ACEScg", "sRGB - Texture", "", -1});
  ImageHeader header;
  header.format = "png";
  header.display_window = pixels.bounds();
  header.channel_names = {"R", "G", "B"};
  header.colorspace = "sRGB - Texture";
  AtomicOutput out(path, {});
  WriteOptions options;
  options.type = PixelType::UInt8;
  write_image(out, pixels, header, options);
}

std::string colour_arg(std::array<float, 3> c) {
  return fmt::format("{},{},{}", c[0], c[1], c[2]);
}

/// The largest distance between a named output marker and the truth row of the same name
/// (names "mNN" index the truth); fails when a name is not one of the truth's.
double worst_error(const Markers& found, const Eigen::MatrixXd& truth) {
  double worst = 0;
  for (int k = 0; k < found.size(); ++k) {
    const int i = std::stoi(found.names[std::size_t(k)].substr(1));
    EXPECT_LT(i, truth.rows());
    worst = std::max(worst, (found.positions.row(k) - truth.row(i)).norm());
  }
  return worst;
}

Eigen::MatrixXd turned(const Eigen::MatrixXd& p, double degrees, const Eigen::Vector2d& pivot,
                       const Eigen::Vector2d& shift) {
  const double a = degrees * std::numbers::pi / 180;
  Eigen::Matrix2d r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  Eigen::MatrixXd out = p;
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    out.row(i) = (pivot + shift + r * (p.row(i).transpose() - pivot)).transpose();
  return out;
}

// ---------------------------------------------------------------------------------------------
// markers detect

TEST(CliMarkersDetect, NamesTheDotsOfAPhotoAfterTheLayout) {
  TempDir dir;
  const Markers layout = test::dot_layout({60, 50, 260, 190}, 16, 30, 21);
  write_markers(dir / "layout.csv", layout);
  const Eigen::MatrixXd truth = turned(layout.positions, 12.0, {160, 120}, {6.5, -4.25});
  std::vector<test::Dot> dots;
  for (Eigen::Index i = 0; i < truth.rows(); ++i)
    if (i != 3) dots.push_back({truth.row(i).transpose(), 4.5});
  dots.push_back({{20.0, 220.0}, 4.5});  // a dot the layout does not have
  test::DotImageOptions options;
  write_exr(dir / "photo.exr", test::render_dots(dots, options));

  RunResult r = run_crease({"markers", "detect", (dir / "photo.exr").string(), "--layout",
                            (dir / "layout.csv").string(), "-o", (dir / "found.csv").string(),
                            "--color", colour_arg(options.dot_colour)});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("15 of 16 named"), std::string::npos) << r;
  EXPECT_NE(r.err.find("not found: m03"), std::string::npos) << r;
  EXPECT_NE(r.err.find("1 extra blob ignored"), std::string::npos) << r;
  const Markers found = read_marker_file(dir / "found.csv");
  EXPECT_EQ(found.size(), 15);
  EXPECT_LT(worst_error(found, truth), 0.1);
}

TEST(CliMarkersDetect, TracksNamesThroughAnSrgbFrameSequence) {
  TempDir dir;
  const Markers layout = test::dot_layout({60, 50, 260, 190}, 14, 32, 8);
  write_markers(dir / "layout.csv", layout);
  test::DotImageOptions options;
  std::vector<Eigen::MatrixXd> truth;
  Eigen::MatrixXd p = layout.positions;
  for (int frame = 1; frame <= 4; ++frame) {
    p = turned(p, 2.5, {160, 120}, {3.0, 1.5});
    truth.push_back(p);
    std::vector<test::Dot> dots;
    for (Eigen::Index i = 0; i < p.rows(); ++i)
      if (!(frame == 2 && i == 4)) dots.push_back({p.row(i).transpose(), 4.5});
    options.seed = std::uint32_t(frame);
    write_srgb_png(dir / fmt::format("side.{:04}.png", frame), test::render_dots(dots, options));
  }
  // The colour as the PNG stores it (sRGB-encoded), as a colour picker reads it.
  Image dot(Rect::from_size(1, 1), 3);
  for (int c = 0; c < 3; ++c) dot.at(0, 0, c) = options.dot_colour[std::size_t(c)];
  convert_colour(shipped_config(), dot, dot, dot.bounds(), {"ACEScg", "sRGB - Texture", "", -1});

  RunResult r = run_crease({"markers", "detect", (dir / "side.####.png").string(), "--layout",
                            (dir / "layout.csv").string(), "-o", (dir / "m.####.csv").string(),
                            "--frames", "1-4", "--color",
                            colour_arg({dot.at(0, 0, 0), dot.at(0, 0, 1), dot.at(0, 0, 2)})});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("markers detect 4/4 100%"), std::string::npos) << r;
  EXPECT_NE(r.err.find("side.0002.png: 13 of 14 named"), std::string::npos) << r;
  EXPECT_NE(r.err.find("not found: m04"), std::string::npos) << r;
  for (int frame = 1; frame <= 4; ++frame) {
    const Markers found = read_marker_file(dir / fmt::format("m.{:04}.csv", frame));
    EXPECT_EQ(found.size(), frame == 2 ? 13 : 14) << "frame " << frame;
    EXPECT_LT(worst_error(found, truth[std::size_t(frame - 1)]), 0.1) << "frame " << frame;
  }
}

TEST(CliMarkersDetect, BadInputNamesTheFile) {
  TempDir dir;
  const Markers layout = test::dot_layout({60, 50, 260, 190}, 8, 30, 2);
  write_markers(dir / "layout.csv", layout);
  const test::DotImageOptions options;
  const Image photo = test::render_dots(test::dots_at(layout.positions, 4.5), options);
  write_exr(dir / "photo.exr", photo);
  const std::string out = (dir / "out.csv").string();
  const std::string colour = colour_arg(options.dot_colour);
  auto detect = [&](const std::string& image, const std::string& layout_file,
                    std::vector<std::string> more = {}) {
    std::vector<std::string> args{"markers", "detect", image, "--layout", layout_file, "-o", out};
    args.insert(args.end(), more.begin(), more.end());
    return args;
  };
  const std::string p = (dir / "photo.exr").string(), l = (dir / "layout.csv").string();

  write_text(dir / "solid.csv", "name,x,y,z\na,1,2,3\nb,4,5,6\nc,7,8,0\n");
  expect_bad_input(detect(p, (dir / "solid.csv").string(), {"--color", colour}), out,
                   {"solid.csv", "2D markers"});
  write_text(dir / "broken.csv", "name,x,y\na,1,2\nb,4\n");
  expect_bad_input(detect(p, (dir / "broken.csv").string()), out, {"broken.csv:3:"});
  Image grey(photo.bounds(), 1, 0.3f);
  write_exr(dir / "grey.exr", grey, {"Y"});
  expect_bad_input(detect((dir / "grey.exr").string(), l), out, {"grey.exr", "1 channel"});
  expect_bad_input(detect(p, l, {"--color", "0.4,0.4,0.4"}), out, {"grey"});
  expect_bad_input(detect(p, l, {"--color", "0.4,0.4"}), out, {"--color"});
  // Blue markers are not there.
  expect_bad_input(detect(p, l, {"--color", "0.1,0.1,0.9"}), out, {"photo.exr", "no marker of"});
  expect_bad_input(detect(p, l, {"--frames", "1-3"}), out, {"frame token"});
  expect_bad_input(detect(p, l, {"--gate", "0.7"}), out, {"--gate"});
}

// ---------------------------------------------------------------------------------------------
// triangulate

struct StereoFiles {
  test::StereoRig rig;
  std::vector<Eigen::Vector3d> points;
  Markers left, right;
};

/// Face points seen by the rig, with N(0, σ²) pixel noise, named "mNN"; cams.json written.
StereoFiles stereo_files(const TempDir& dir, int count, double sigma) {
  StereoFiles s{test::stereo_rig(), test::face_points(count, 17), {}, {}};
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, sigma);
  for (Markers* m : {&s.left, &s.right}) m->positions.resize(count, 2);
  for (int i = 0; i < count; ++i) {
    const std::string name = fmt::format("m{:02}", i);
    s.left.names.push_back(name);
    s.right.names.push_back(name);
    const Eigen::Vector3d& X = s.points[std::size_t(i)];
    s.left.positions.row(i) =
        (s.rig.left.project(X) + Eigen::Vector2d(noise(rng), noise(rng))).transpose();
    s.right.positions.row(i) =
        (s.rig.right.project(X) + Eigen::Vector2d(noise(rng), noise(rng))).transpose();
  }
  for (const char* side : {"left", "right"}) {
    AtomicOutput out(dir / fmt::format("{}.json", side), {});
    write_camera_file(out, side[0] == 'l' ? s.rig.left : s.rig.right);
  }
  const nlohmann::json left = read_json_file(dir / "left.json");
  const nlohmann::json right = read_json_file(dir / "right.json");
  write_text(dir / "cams.json", nlohmann::json{{"left", left}, {"right", right}}.dump(2));
  return s;
}

TEST(CliTriangulate, PlacesTheMarkersAndReportsTheirErrors) {
  TempDir dir;
  const StereoFiles s = stereo_files(dir, 12, 0.3);
  Markers left = s.left, right = s.right;
  // A marker each camera alone sees.
  left.names.push_back("ear_l");
  left.positions.conservativeResize(13, 2);
  left.positions.row(12) << 700, 600;
  right.names.push_back("ear_r");
  right.positions.conservativeResize(13, 2);
  right.positions.row(12) << 900, 600;
  write_markers(dir / "left.csv", left);
  write_markers(dir / "right.csv", right);

  RunResult r =
      run_crease({"triangulate", (dir / "left.csv").string(), (dir / "right.csv").string(),
                  "--cameras", (dir / "cams.json").string(), "-o", (dir / "m3d.csv").string(),
                  "--report", (dir / "report.json").string()});
  ASSERT_EQ(r.code, 0) << r;
  EXPECT_NE(r.err.find("'ear_l' is in " + (dir / "left.csv").string() + " only: left out"),
            std::string::npos)
      << r;
  EXPECT_NE(r.err.find("'ear_r' is in " + (dir / "right.csv").string() + " only: left out"),
            std::string::npos)
      << r;
  EXPECT_NE(r.err.find("left px"), std::string::npos) << r;

  const Markers m3d = read_marker_file(dir / "m3d.csv");
  ASSERT_EQ(m3d.names, s.left.names);  // ear_l and ear_r absent
  const nlohmann::json report = read_json_file(dir / "report.json");
  ASSERT_EQ(report["markers"].size(), 12u);
  double sum = 0;
  for (int i = 0; i < 12; ++i) {
    const Eigen::Vector3d X = m3d.positions.row(i).transpose();
    // 0.3 px of noise moves a point by well under a millimetre at 600 mm.
    EXPECT_LT((X - s.points[std::size_t(i)]).norm(), 1.0) << m3d.names[std::size_t(i)];
    // The reported errors are the output point's own reprojection errors.
    const double el = (s.rig.left.project(X) - s.left.positions.row(i).transpose()).norm();
    const double er = (s.rig.right.project(X) - s.right.positions.row(i).transpose()).norm();
    const nlohmann::json& entry = report["markers"][std::size_t(i)];
    EXPECT_EQ(entry["name"], m3d.names[std::size_t(i)]);
    EXPECT_NEAR(entry["error_px"]["left"].get<double>(), el, 1e-9);
    EXPECT_NEAR(entry["error_px"]["right"].get<double>(), er, 1e-9);
    EXPECT_LE(entry["error_px"]["rms"].get<double>(), entry["dlt_rms_px"].get<double>() + 1e-12);
    sum += el * el + er * er;
    EXPECT_NE(r.err.find(m3d.names[std::size_t(i)]), std::string::npos) << r;
  }
  EXPECT_NEAR(report["rms_px"].get<double>(), std::sqrt(sum / 24), 1e-9);
  EXPECT_EQ(report["left_only"], nlohmann::json::array({"ear_l"}));
  EXPECT_EQ(report["right_only"], nlohmann::json::array({"ear_r"}));
  EXPECT_TRUE(report["rejected"].empty());
}

TEST(CliTriangulate, BadInputNamesTheFile) {
  TempDir dir;
  const StereoFiles s = stereo_files(dir, 6, 0.0);
  write_markers(dir / "left.csv", s.left);
  write_markers(dir / "right.csv", s.right);
  const std::string out = (dir / "m3d.csv").string();
  auto triangulate = [&](const std::string& left, const std::string& cams) {
    return std::vector<std::string>{
        "triangulate", left, (dir / "right.csv").string(), "--cameras", cams, "-o", out};
  };
  const std::string l = (dir / "left.csv").string();
  auto cams_with = [&](const std::string& side, const std::string& key,
                       const nlohmann::json& value) {
    nlohmann::json cams = read_json_file(dir / "cams.json");
    cams[side][key] = value;
    const fs::path path = dir / fmt::format("cams_{}_{}.json", side, key);
    write_text(path, cams.dump());
    return path.string();
  };
  const std::string singular = cams_with("right", "K", {{0, 0, 800}, {0, 2000, 600}, {0, 0, 1}});
  expect_bad_input(triangulate(l, singular), out, {singular, "right: K is singular"});
  const std::string skewed = cams_with("left", "R", {{1, 0.1, 0}, {0, 1, 0}, {0, 0, 1}});
  expect_bad_input(triangulate(l, skewed), out, {skewed, "left: R is not orthonormal"});
  const std::string cams = (dir / "cams.json").string();
  write_text(dir / "bad.csv", "name,x,y\nm00,1,2\nm01,3\n");
  expect_bad_input(triangulate((dir / "bad.csv").string(), cams), out, {"bad.csv:3:", "field"});
  write_text(dir / "solid.csv", "name,x,y,z\nm00,1,2,3\n");
  expect_bad_input(triangulate((dir / "solid.csv").string(), cams), out,
                   {"solid.csv", "3D markers"});
  write_text(dir / "other.csv", "name,x,y\nzz,1,2\n");
  expect_bad_input(triangulate((dir / "other.csv").string(), cams), out,
                   {"other.csv", "no marker could be triangulated"});

  // A name that is not UTF-8 failed the JSON report after the markers were written: now the
  // file is refused, and neither output appears.
  std::string bytes;
  {
    std::ifstream in(dir / "left.csv");
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  bytes.replace(bytes.find("m00"), 3,
                "m\xff"
                "0");
  write_text(dir / "latin.csv", bytes);
  std::vector<std::string> args = triangulate((dir / "latin.csv").string(), cams);
  args.insert(args.end(), {"--report", (dir / "report.json").string()});
  expect_bad_input(args, out, {"latin.csv:2:", "not UTF-8", "\\xff"});
  EXPECT_FALSE(fs::exists(dir / "report.json"));

  // Two outputs naming one file.
  args = triangulate(l, cams);
  args.insert(args.end(), {"--report", out});
  expect_bad_input(args, out, {"is also another output"});
}

}  // namespace
}  // namespace crease
