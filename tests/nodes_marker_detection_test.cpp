// SPDX-License-Identifier: Apache-2.0
// Marker detection on rendered photos: the chroma score against hand-computed values, blob
// centres against the known sub-pixel centres of anti-aliased dots on textured, noisy skin,
// the area and roundness limits, naming under a moved layout, and tracking over frames.
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "nodes/capture/blob_detection.h"
#include "nodes/capture/marker_naming.h"
#include "nodes/capture/marker_score.h"
#include "tests/expect_error.h"
#include "tests/synthetic_markers.h"

namespace crease {
namespace {
using test::Dot;
using test::expect_bad_input;

const std::array<float, 3> kGreen = test::DotImageOptions{}.dot_colour;

Image score_of(const Image& photo) {
  Image score(photo.bounds(), 1);
  marker_score(score, photo, photo.bounds(), {kGreen});
  return score;
}

/// The one blob within `tolerance` of `truth`, or nullptr.
const Blob* blob_near(const BlobDetection& found, const Eigen::Vector2d& truth, double tolerance) {
  const Blob* hit = nullptr;
  for (const Blob& b : found.blobs)
    if ((b.centre - truth).norm() < tolerance) {
      if (hit) return nullptr;
      hit = &b;
    }
  return hit;
}

Eigen::Matrix2d rotation(double degrees) {
  const double a = degrees * std::numbers::pi / 180;
  Eigen::Matrix2d r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return r;
}

/// The rows of `positions` turned by `degrees` and scaled by `scale` about `pivot`, then moved.
Eigen::MatrixXd moved(const Eigen::MatrixXd& positions, double degrees, double scale,
                      const Eigen::Vector2d& pivot, const Eigen::Vector2d& shift) {
  Eigen::MatrixXd out = positions;
  for (Eigen::Index i = 0; i < out.rows(); ++i)
    out.row(i) =
        (pivot + shift + scale * rotation(degrees) * (positions.row(i).transpose() - pivot))
            .transpose();
  return out;
}

std::vector<Eigen::Vector2d> centres(const BlobDetection& found) {
  std::vector<Eigen::Vector2d> c;
  for (const Blob& b : found.blobs) c.push_back(b.centre);
  return c;
}

// ---------------------------------------------------------------------------------------------
// The score

TEST(MarkerScore, IsOneOnTheMarkerZeroOnGreyAndLinearInCoverage) {
  const std::array<float, 3> m{0.1f, 0.6f, 0.2f};
  Image photo(Rect::from_size(5, 1), 3);
  const float pixels[5][3] = {{0.1f, 0.6f, 0.2f},
                              {0.3f, 0.3f, 0.3f},
                              {0.2f, 0.45f, 0.25f},  // half marker, half grey 0.3
                              {0.5f, 0.3f, 0.2f},    // skin-like
                              {std::numeric_limits<float>::quiet_NaN(), 0.5f, 0.5f}};
  for (int x = 0; x < 5; ++x)
    for (int c = 0; c < 3; ++c) photo.at(x, 0, c) = pixels[x][c];
  Image score(photo.bounds(), 1);
  marker_score(score, photo, photo.bounds(), {m});
  // d = m − mean(m) = (−0.2, 0.3, −0.1), |d|² = 0.14; skin: (−0.1 + 0.09 − 0.02)/0.14.
  EXPECT_NEAR(score.at(0, 0, 0), 1.0f, 1e-6f);
  EXPECT_NEAR(score.at(1, 0, 0), 0.0f, 1e-6f);
  EXPECT_NEAR(score.at(2, 0, 0), 0.5f, 1e-6f);
  EXPECT_NEAR(score.at(3, 0, 0), -0.03f / 0.14f, 1e-6f);
  EXPECT_TRUE(std::isnan(score.at(4, 0, 0)));

  expect_bad_input(
      [&] {
        marker_score(score, photo, photo.bounds(), {{0.4f, 0.4f, 0.4f}});
      },
      {"grey"});
}

TEST(MarkerScore, TilesGiveTheWholeImagesBits) {
  const Image photo = test::render_dots({{{40.3, 30.7}, 5}});
  const Image whole = score_of(photo);
  Image tiled(photo.bounds(), 1);
  const Rect b = photo.bounds();
  for (int y = b.y0; y < b.y1; y += 37)
    for (int x = b.x0; x < b.x1; x += 53)
      marker_score(tiled, photo, intersect(b, {x, y, x + 53, y + 37}), {kGreen});
  for (int y = b.y0; y < b.y1; ++y)
    for (int x = b.x0; x < b.x1; ++x) ASSERT_EQ(tiled.at(x, y, 0), whole.at(x, y, 0));
}

// ---------------------------------------------------------------------------------------------
// Blobs

TEST(BlobDetection, FindsEveryDotWithinATenthOfAPixel) {
  test::DotImageOptions options;
  options.bounds = {100, 40, 420, 280};  // absolute coordinates away from the origin
  const Markers layout = test::dot_layout(options.bounds.padded(-15), 24, 24, 7);
  ASSERT_EQ(layout.size(), 24);
  std::vector<Dot> dots;
  for (int i = 0; i < layout.size(); ++i)
    dots.push_back({layout.positions.row(i).transpose(), 4.0 + 0.125 * i});  // radius 4 to 7
  for (bool clean : {true, false}) {
    options.noise = clean ? 0.0 : 0.005;
    options.texture = clean ? 0.0 : 0.04;
    const BlobDetection found =
        detect_blobs(score_of(test::render_dots(dots, options)), options.bounds, {});
    EXPECT_EQ(found.blobs.size(), dots.size()) << (clean ? "clean" : "noisy");
    double worst = 0;
    for (const Dot& dot : dots) {
      const Blob* b = blob_near(found, dot.centre, 1.0);
      ASSERT_NE(b, nullptr) << "no blob near (" << dot.centre.transpose() << ")";
      worst = std::max(worst, (b->centre - dot.centre).norm());
      EXPECT_GT(b->roundness, 0.8);
    }
    // Clean, what remains is the shading's slope across each dot (the renderer shades the dot
    // too, ~0.2% per pixel, which pulls a radius-7 dot's centroid by ~0.03 px) and the pixel
    // grid's sampling of its edge; texture and noise add theirs.
    EXPECT_LT(worst, clean ? 0.05 : 0.1) << (clean ? "clean" : "noisy");
  }
}

TEST(BlobDetection, SetsAsideBlobsOutsideTheLimits) {
  std::vector<Dot> dots = {{{60.2, 60.6}, 4.5},
                           {{150.5, 60.5}, 1.0},                             // a dot, a speck
                           {{240.0, 120.0}, 30.0},                           // a patch
                           {{2.0, 200.0}, 5.0}};                             // cut by the edge
  for (int k = 0; k < 8; ++k) dots.push_back({{40.0 + 3 * k, 180.0}, 2.5});  // a stroke
  const test::DotImageOptions options;
  BlobOptions limits;
  limits.max_area = 1000;
  const BlobDetection found =
      detect_blobs(score_of(test::render_dots(dots, options)), options.bounds, limits);
  ASSERT_EQ(found.blobs.size(), 1u);
  EXPECT_LT((found.blobs[0].centre - dots[0].centre).norm(), 0.1);
  EXPECT_EQ(found.too_small, 1);
  EXPECT_EQ(found.too_large, 1);
  EXPECT_EQ(found.not_round, 1);
  EXPECT_EQ(found.unmeasurable, 1);

  const Image score(Rect::from_size(4, 4), 1);
  BlobOptions bad;
  bad.min_area = 10;
  bad.max_area = 5;
  expect_bad_input([&] { detect_blobs(score, score.bounds(), bad); }, {"max_area 5", "10"});
  bad = {};
  bad.min_roundness = 1.5;
  expect_bad_input([&] { detect_blobs(score, score.bounds(), bad); }, {"min_roundness"});
}

// ---------------------------------------------------------------------------------------------
// Naming and tracking

TEST(MarkerNaming, NamesDotsOfAMovedLayoutAndReportsTheMissingAndExtra) {
  test::DotImageOptions options;
  options.bounds = Rect::from_size(400, 320);
  const Markers layout = test::dot_layout({90, 70, 310, 250}, 20, 30, 11);
  ASSERT_EQ(layout.size(), 20);
  for (double degrees : {20.0, -35.0}) {
    const Eigen::MatrixXd truth = moved(layout.positions, degrees, 1.12, {200, 160}, {14.0, -9.5});
    std::vector<Dot> dots;
    for (int i = 0; i < layout.size(); ++i)
      if (i != 5) dots.push_back({truth.row(i).transpose(), 4.2});  // m05 is hidden
    dots.push_back({{25.0, 30.0}, 4.0});  // two dots the layout does not have
    dots.push_back({{370.0, 290.0}, 4.0});
    const BlobDetection found =
        detect_blobs(score_of(test::render_dots(dots, options)), options.bounds, {});
    ASSERT_EQ(found.blobs.size(), dots.size());

    const NamedMarkers named = name_markers(layout, centres(found), {}, "layout.csv");
    EXPECT_EQ(named.unmatched, std::vector<std::string>{"m05"}) << degrees << "°";
    EXPECT_EQ(named.extra, 2);
    ASSERT_EQ(named.named.size(), 19);
    for (int k = 0; k < named.named.size(); ++k) {
      const std::string& name = named.named.names[std::size_t(k)];
      const int i = std::stoi(name.substr(1));
      EXPECT_LT((named.named.positions.row(k) - truth.row(i)).norm(), 0.1)
          << name << " at " << degrees << "°";
    }
    EXPECT_NEAR(named.transform.scale, 1.12, 1e-3);
    // The hidden marker is predicted where the transform puts it.
    EXPECT_LT((named.tracked.positions.row(5) - truth.row(5)).norm(), 0.1);
  }
}

TEST(MarkerNaming, TrackingKeepsNamesThroughMotionAndAHiddenFrame) {
  test::DotImageOptions options;
  options.bounds = Rect::from_size(360, 300);
  const Markers layout = test::dot_layout({80, 70, 280, 230}, 16, 32, 3);
  ASSERT_EQ(layout.size(), 16);
  Markers current = layout;  // the reference frame's names are the layout
  Eigen::MatrixXd truth = layout.positions;
  for (int frame = 1; frame <= 5; ++frame) {
    // Head motion (3°, a few pixels) and each dot's own motion (expression) of up to 3 px.
    truth = moved(truth, 3.0, 1.01, {180, 150}, {4.0, -2.5});
    for (Eigen::Index i = 0; i < truth.rows(); ++i)
      truth.row(i) +=
          3.0 * Eigen::RowVector2d(std::sin(1.7 * i + frame), std::cos(2.3 * i - frame));
    const bool hidden = frame == 3;
    std::vector<Dot> dots;
    for (Eigen::Index i = 0; i < truth.rows(); ++i)
      if (!(hidden && i == 9)) dots.push_back({truth.row(i).transpose(), 4.0});
    options.seed = std::uint32_t(frame);
    const BlobDetection found =
        detect_blobs(score_of(test::render_dots(dots, options)), options.bounds, {});
    MarkerNamingOptions tracking;
    tracking.track = true;
    const NamedMarkers named = name_markers(current, centres(found), tracking, "previous frame");
    EXPECT_EQ(named.unmatched.size(), hidden ? 1u : 0u) << "frame " << frame;
    if (hidden) {
      EXPECT_EQ(named.unmatched, std::vector<std::string>{"m09"});
    }
    EXPECT_EQ(named.named.size(), hidden ? 15 : 16) << "frame " << frame;
    for (int k = 0; k < named.named.size(); ++k) {
      const int i = std::stoi(named.named.names[std::size_t(k)].substr(1));
      EXPECT_LT((named.named.positions.row(k) - truth.row(i)).norm(), 0.1)
          << named.named.names[std::size_t(k)] << " in frame " << frame;
    }
    current = named.tracked;
  }
}

TEST(MarkerNaming, RefusesLayoutsAndOptionsItCannotUse) {
  Markers layout;
  layout.names = {"a", "b", "c"};
  layout.positions.resize(3, 2);
  layout.positions << 0, 0, 10, 0, 0, 10;
  const std::vector<Eigen::Vector2d> none;
  MarkerNamingOptions wide;
  wide.gate = 0.6;
  expect_bad_input([&] { name_markers(layout, none, wide, "ref.csv"); }, {"ref.csv", "gate"});

  Markers two = layout;
  two.names.pop_back();
  two.positions.conservativeResize(2, 2);
  expect_bad_input([&] { name_markers(two, none, {}, "ref.csv"); }, {"ref.csv", "3 markers"});

  Markers same = layout;
  same.positions.row(2) = same.positions.row(0);
  expect_bad_input([&] { name_markers(same, none, {}, "ref.csv"); },
                   {"ref.csv", "'a' and 'c'", "same place"});

  Markers solid;
  solid.names = layout.names;
  solid.positions = Eigen::MatrixXd::Zero(3, 3);
  expect_bad_input([&] { name_markers(solid, none, {}, "ref.csv"); }, {"ref.csv", "2D"});

  // With no detections every layout marker is unmatched; nothing is invented.
  const NamedMarkers empty = name_markers(layout, none, {}, "ref.csv");
  EXPECT_EQ(empty.named.size(), 0);
  EXPECT_EQ(empty.unmatched, layout.names);
}

}  // namespace
}  // namespace crease
