// SPDX-License-Identifier: Apache-2.0
#include "nodes/capture/blob_detection.h"

#include <algorithm>
#include <climits>
#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>

namespace crease {
namespace {

constexpr int kNoLabel = -1;

/// Pixels (as indices into the region, row-major) of one 8-connected component.
using Component = std::vector<int>;

/// Distances on a small grid to the cells marked in `seed`, in thirds of a pixel (INT_MAX / 2
/// when none): the two-pass 3-4 chamfer transform of Borgefors, "Distance transformations in
/// digital images", CVGIP 34, 1986, within 8% of the Euclidean distance. Euclidean rather than
/// chessboard, so that the sets it bounds around a round dot are round: corners would only add
/// noise to the centroid, far from the dot.
std::vector<int> chamfer_distance(const std::vector<char>& seed, int w, int h) {
  constexpr int kFar = INT_MAX / 2;
  std::vector<int> d(seed.size());
  for (std::size_t i = 0; i < seed.size(); ++i) d[i] = seed[i] ? 0 : kFar;
  auto relax = [&](int x, int y, int dx, int dy) {
    int nx = x + dx, ny = y + dy;
    if (nx < 0 || ny < 0 || nx >= w || ny >= h) return;
    int& here = d[std::size_t(y * w + x)];
    here = std::min(here, d[std::size_t(ny * w + nx)] + (dx != 0 && dy != 0 ? 4 : 3));
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      relax(x, y, -1, 0);
      relax(x, y, -1, -1);
      relax(x, y, 0, -1);
      relax(x, y, 1, -1);
    }
  for (int y = h - 1; y >= 0; --y)
    for (int x = w - 1; x >= 0; --x) {
      relax(x, y, 1, 0);
      relax(x, y, 1, 1);
      relax(x, y, 0, 1);
      relax(x, y, -1, 1);
    }
  return d;
}

void check_options(const BlobOptions& o) {
  auto fail = [](const std::string& problem) {
    throw_bad_input(fmt::format("blob detection: {}", problem));
  };
  if (!std::isfinite(o.threshold)) fail("the threshold must be a finite number");
  if (o.min_area < 1) fail(fmt::format("min_area must be at least 1 pixel, got {}", o.min_area));
  if (o.max_area < o.min_area)
    fail(fmt::format("max_area {} is below min_area {}", o.max_area, o.min_area));
  if (!(o.min_roundness >= 0 && o.min_roundness <= 1))
    fail(fmt::format("min_roundness must be in [0, 1], got {}", o.min_roundness));
  if (o.margin < 0 || o.ring < 1)
    fail(fmt::format("margin must be ≥ 0 and ring ≥ 1 pixels, got {} and {}", o.margin, o.ring));
}

}  // namespace

BlobDetection detect_blobs(const ConstImageView& score, const Rect& region,
                           const BlobOptions& options) {
  require_covers(score, region, "blob detection", "score");
  check_options(options);
  BlobDetection result;
  if (region.empty()) return result;
  const int width = region.width(), height = region.height();
  auto value = [&](int i) { return score.pixel(region.x0 + i % width, region.y0 + i / width)[0]; };
  auto above = [&](int i) { return value(i) > options.threshold; };  // false for NaN

  // 8-connected components of the pixels above the threshold, by flood fill.
  std::vector<int> label(std::size_t(width) * std::size_t(height), kNoLabel);
  std::vector<Component> components;
  std::vector<int> stack;
  for (int start = 0; start < width * height; ++start) {
    if (label[std::size_t(start)] != kNoLabel || !above(start)) continue;
    const int id = int(components.size());
    Component pixels;
    label[std::size_t(start)] = id;
    stack.push_back(start);
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      pixels.push_back(i);
      const int x = i % width, y = i / width;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
          const int n = ny * width + nx;
          if (label[std::size_t(n)] != kNoLabel || !above(n)) continue;
          label[std::size_t(n)] = id;
          stack.push_back(n);
        }
    }
    components.push_back(std::move(pixels));
  }

  const int reach = options.margin + options.ring;
  for (std::size_t id = 0; id < components.size(); ++id) {
    const Component& pixels = components[id];
    const int area = int(pixels.size());
    if (area < options.min_area) {
      ++result.too_small;
      continue;
    }
    if (area > options.max_area) {
      ++result.too_large;
      continue;
    }
    // Second moments of the thresholded pixels (centres), for the roundness and the frame of
    // the background plane.
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    int x0 = width, y0 = height, x1 = -1, y1 = -1;
    for (int i : pixels) {
      const int x = i % width, y = i / width;
      mean += Eigen::Vector2d(x, y);
      x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
    }
    mean /= area;
    Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
    for (int i : pixels) {
      const Eigen::Vector2d d = Eigen::Vector2d(i % width, i / width) - mean;
      second += d * d.transpose();
    }
    // A single pixel (or a line) has no spread in some direction; a pixel is a unit square, whose
    // own second moment 1/12 per axis keeps the ratio meaningful for tiny blobs.
    second = second / area + Eigen::Matrix2d::Identity() / 12.0;
    const Eigen::Vector2d axes =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(second).eigenvalues();
    const double roundness = std::sqrt(axes[0] / axes[1]);
    if (roundness < options.min_roundness) {
      ++result.not_round;
      continue;
    }
    if (x0 == 0 || y0 == 0 || x1 == width - 1 || y1 == height - 1) {
      ++result.unmeasurable;
      continue;
    }

    // The window the centroid and the background read, and one margin more, so that pixels
    // near another blob just outside the window are known.
    const int wx0 = std::max(0, x0 - reach - options.margin);
    const int wy0 = std::max(0, y0 - reach - options.margin);
    const int wx1 = std::min(width - 1, x1 + reach + options.margin);
    const int wy1 = std::min(height - 1, y1 + reach + options.margin);
    const int ww = wx1 - wx0 + 1, wh = wy1 - wy0 + 1;
    std::vector<char> own(std::size_t(ww) * std::size_t(wh)), other(own.size());
    for (int y = 0; y < wh; ++y)
      for (int x = 0; x < ww; ++x) {
        const int i = (wy0 + y) * width + wx0 + x;
        const int l = label[std::size_t(i)];
        own[std::size_t(y * ww + x)] = l == int(id);
        other[std::size_t(y * ww + x)] = l != kNoLabel && l != int(id);
      }
    const std::vector<int> to_own = chamfer_distance(own, ww, wh);
    const std::vector<int> to_other = chamfer_distance(other, ww, wh);
    const int margin = 3 * options.margin, outer = 3 * reach;  // in thirds of a pixel

    // Background plane on the ring, in coordinates centred on the blob (pixel centres).
    const Eigen::Vector2d centre0 = mean + Eigen::Vector2d(0.5, 0.5);
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    double ring_sum = 0;
    int ring_count = 0;
    for (int y = 0; y < wh; ++y)
      for (int x = 0; x < ww; ++x) {
        const std::size_t k = std::size_t(y * ww + x);
        const int d = to_own[k];
        if (d <= margin || d > outer || to_other[k] <= margin) continue;
        const double s = value((wy0 + y) * width + wx0 + x);
        if (!std::isfinite(s)) continue;
        const Eigen::Vector3d basis(1.0, wx0 + x + 0.5 - centre0.x(), wy0 + y + 0.5 - centre0.y());
        normal += basis * basis.transpose();
        rhs += s * basis;
        ring_sum += s;
        ++ring_count;
      }
    if (ring_count == 0) {
      ++result.unmeasurable;
      continue;
    }
    Eigen::Vector3d plane(ring_sum / ring_count, 0.0, 0.0);
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(normal);
    if (lu.rank() == 3) plane = lu.solve(rhs);

    double total = 0;
    Eigen::Vector2d moment = Eigen::Vector2d::Zero();
    for (int y = 0; y < wh; ++y)
      for (int x = 0; x < ww; ++x) {
        const std::size_t k = std::size_t(y * ww + x);
        if (to_own[k] > margin || (to_other[k] <= margin && !own[k])) continue;
        const double s = value((wy0 + y) * width + wx0 + x);
        if (!std::isfinite(s)) continue;
        const Eigen::Vector2d p(wx0 + x + 0.5 - centre0.x(), wy0 + y + 0.5 - centre0.y());
        const double w = s - plane.dot(Eigen::Vector3d(1.0, p.x(), p.y()));
        total += w;
        moment += w * p;
      }
    if (!(total > 0)) {
      ++result.unmeasurable;
      continue;
    }
    Blob blob;
    blob.centre = centre0 + moment / total + Eigen::Vector2d(region.x0, region.y0);
    blob.area = area;
    blob.roundness = roundness;
    result.blobs.push_back(blob);
  }
  return result;
}

}  // namespace crease
