// SPDX-License-Identifier: Apache-2.0
#include "tests/synthetic_markers.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <fmt/format.h>

namespace crease::test {

Image render_dots(const std::vector<Dot>& dots, const DotImageOptions& options) {
  const Rect& b = options.bounds;
  Image image(b, 3);
  std::mt19937 rng(options.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double skin[3] = {0.46, 0.25, 0.17};
  auto shading = [&](double x, double y) {
    return 0.8 + 0.2 * std::sin(0.011 * x + 0.4) * std::cos(0.008 * y - 0.3);
  };
  for (int y = b.y0; y < b.y1; ++y)
    for (int x = b.x0; x < b.x1; ++x) {
      const double blotch = 1.0 + 0.08 * std::sin(0.05 * x + 0.9 * std::sin(0.03 * y)) +
                            0.05 * std::cos(0.07 * y - 0.02 * x);
      const double pore = 1.0 + options.texture * gauss(rng);
      const double light = shading(x + 0.5, y + 0.5);
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = float(skin[c] * blotch * pore * light);
    }
  const int k = options.supersampling;
  for (const Dot& dot : dots) {
    const Rect box = intersect(b, {int(std::floor(dot.centre.x() - dot.radius)) - 1,
                                   int(std::floor(dot.centre.y() - dot.radius)) - 1,
                                   int(std::ceil(dot.centre.x() + dot.radius)) + 1,
                                   int(std::ceil(dot.centre.y() + dot.radius)) + 1});
    for (int y = box.y0; y < box.y1; ++y)
      for (int x = box.x0; x < box.x1; ++x) {
        int inside = 0;
        for (int sy = 0; sy < k; ++sy)
          for (int sx = 0; sx < k; ++sx) {
            const Eigen::Vector2d p(x + (sx + 0.5) / k, y + (sy + 0.5) / k);
            inside += (p - dot.centre).squaredNorm() < dot.radius * dot.radius;
          }
        const double a = double(inside) / (k * k);
        const double light = shading(x + 0.5, y + 0.5);
        for (int c = 0; c < 3; ++c) {
          float& v = image.at(x, y, c);
          v = float(a * options.dot_colour[std::size_t(c)] * light + (1 - a) * v);
        }
      }
  }
  for (int y = b.y0; y < b.y1; ++y)
    for (int x = b.x0; x < b.x1; ++x)
      for (int c = 0; c < 3; ++c) image.at(x, y, c) += float(options.noise * gauss(rng));
  return image;
}

Markers dot_layout(const Rect& area, int count, double spacing, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(area.x0, area.x1), uy(area.y0, area.y1);
  Markers m;
  std::vector<Eigen::Vector2d> points;
  for (int attempt = 0; int(points.size()) < count && attempt < 100000; ++attempt) {
    const Eigen::Vector2d p(ux(rng), uy(rng));
    if (std::all_of(points.begin(), points.end(),
                    [&](const Eigen::Vector2d& q) { return (p - q).norm() >= spacing; }))
      points.push_back(p);
  }
  m.positions.resize(Eigen::Index(points.size()), 2);
  for (std::size_t i = 0; i < points.size(); ++i) {
    m.names.push_back(fmt::format("m{:02}", i));
    m.positions.row(Eigen::Index(i)) = points[i].transpose();
  }
  return m;
}

std::vector<Dot> dots_at(const Eigen::MatrixXd& positions, double radius) {
  std::vector<Dot> dots;
  for (Eigen::Index i = 0; i < positions.rows(); ++i)
    dots.push_back({positions.row(i).transpose(), radius});
  return dots;
}

namespace {

Camera looking_at_origin(const Eigen::Vector3d& centre) {
  Camera c;
  c.width = 1600;
  c.height = 1200;
  c.K << 2000, 0, 800, 0, 2000, 600, 0, 0, 1;
  const Eigen::Vector3d forward = -centre.normalized();
  const Eigen::Vector3d right = Eigen::Vector3d(0, -1, 0).cross(forward).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  c.R.row(0) = right.transpose();
  c.R.row(1) = down.transpose();
  c.R.row(2) = forward.transpose();
  c.t = -c.R * centre;
  return c;
}

}  // namespace

StereoRig stereo_rig(double half_angle_deg) {
  const double a = half_angle_deg * std::numbers::pi / 180;
  return {looking_at_origin(600 * Eigen::Vector3d(-std::sin(a), 0, std::cos(a))),
          looking_at_origin(600 * Eigen::Vector3d(std::sin(a), 0, std::cos(a)))};
}

std::vector<Eigen::Vector3d> face_points(int count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double min_cos = std::cos(50 * std::numbers::pi / 180);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) {
    // Uniform on the cap: z = cos θ uniform in [cos 50°, 1], azimuth uniform.
    const double z = min_cos + (1 - min_cos) * u(rng);
    const double phi = 2 * std::numbers::pi * u(rng);
    const double s = std::sqrt(1 - z * z);
    points.push_back(80 * Eigen::Vector3d(s * std::cos(phi), s * std::sin(phi), z));
  }
  return points;
}

}  // namespace crease::test
