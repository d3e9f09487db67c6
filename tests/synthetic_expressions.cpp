// SPDX-License-Identifier: Apache-2.0
#include "tests/synthetic_expressions.h"

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include <Eigen/Geometry>
#include <fmt/format.h>

namespace crease::test {

namespace {

constexpr double kPi = std::numbers::pi;

// Where each latent parameter moves a face marker whose neutral position is p.
Eigen::Vector3d displacement(int k, const Eigen::Vector3d& p) {
  const double x = p.x(), y = p.y();
  if (k == 0) {  // brow raise: the upper face goes up
    const double g = std::exp(-(y - 4) * (y - 4) / 4);
    return {0, 0.8 * g, 0.1 * g};
  }
  if (k == 1) {  // smile: the mouth corners go out and up
    const double g = std::exp(-((std::abs(x) - 2.5) * (std::abs(x) - 2.5) + (y + 2) * (y + 2)) / 3);
    const double side = x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0);
    return {0.6 * side * g, 0.5 * g, -0.2 * g};
  }
  const double g = 1 / (1 + std::exp(2 * (y + 1)));  // jaw open: the lower face goes down
  return {0, -1.2 * g, -0.3 * g};
}

// The wrinkle height field at face position (x right, y up), each pattern at its depth.
double height(const Eigen::Vector3d& depth, double x, double y) {
  const double brow =
      0.04 * std::cos(2 * kPi * y / 0.7) * std::exp(-((y - 3.5) * (y - 3.5) / 1.2 + x * x / 8));
  double smile = 0;
  for (double side : {-1.0, 1.0}) {
    const double d = x - side * (1.5 + 0.25 * (y + 1.5));
    smile += 0.06 * std::exp(-d * d / 0.08) * std::exp(-(y + 1.5) * (y + 1.5) / 6);
  }
  const double jaw = 0.03 * std::cos(2 * kPi * x / 0.8) * std::cos(2 * kPi * y / 0.8) *
                     std::exp(-(x * x / 2 + (y + 4.5) * (y + 4.5) / 0.8));
  return depth[0] * brow + depth[1] * smile + depth[2] * jaw;
}

Eigen::Vector3d normal(const Eigen::Vector3d& depth, double x, double y) {
  const double e = 1e-4;
  const double hx = (height(depth, x + e, y) - height(depth, x - e, y)) / (2 * e);
  const double hy = (height(depth, x, y + e) - height(depth, x, y - e)) / (2 * e);
  return Eigen::Vector3d(-hx, -hy, 1).normalized();
}

}  // namespace

Markers synthetic_markers(const Eigen::Vector3d& z, const Eigen::Matrix3d& rotation,
                          const Eigen::Vector3d& translation) {
  Markers m;
  std::vector<Eigen::Vector3d> p = {{-3, 6, 2}, {0, 6.5, 2.5}, {3, 6, 2},
                                    {0, 2, 4},  {-7, 0, -3},   {7, 0, -3}};
  m.names = {"forehead_l", "forehead_c", "forehead_r", "nose_bridge", "ear_l", "ear_r"};
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 9; ++c) {
      const double x = c - 4.0, y = -5 + 1.8 * r;
      Eigen::Vector3d q(x, y, 3 - 0.04 * (x * x + y * y));
      Eigen::Vector3d moved = q;
      for (int k = 0; k < 3; ++k) moved += z[k] * displacement(k, q);
      p.push_back(moved);
      m.names.push_back(fmt::format("face_{}_{}", r, c));
    }
  m.positions.resize(Eigen::Index(p.size()), 3);
  for (std::size_t i = 0; i < p.size(); ++i)
    m.positions.row(Eigen::Index(i)) = (rotation * p[i] + translation).transpose();
  return m;
}

void random_head_pose(std::uint32_t seed, double scale, Eigen::Matrix3d& rotation,
                      Eigen::Vector3d& translation) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Vector3d axis(u(rng), u(rng), u(rng));
  if (axis.norm() < 1e-3) axis = Eigen::Vector3d::UnitY();
  const double angle = scale * u(rng) * 6 * kPi / 180;
  rotation = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  translation = scale * Eigen::Vector3d(u(rng), u(rng), u(rng));
}

std::vector<Markers> synthetic_sequence(int frames, double noise, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, noise);
  std::vector<Markers> out;
  for (int t = 0; t < frames; ++t) {
    const double s = frames > 1 ? t / double(frames - 1) : 0.0;
    Eigen::Matrix3d rotation;
    Eigen::Vector3d translation;
    random_head_pose(seed * 1000 + std::uint32_t(t), 0.5, rotation, translation);
    Markers m = synthetic_markers({0.2 + 0.5 * s, 0.6 - 0.4 * s, 0.3 + 0.2 * std::sin(6 * s)},
                                  rotation, translation);
    for (Eigen::Index k = 0; k < m.positions.size(); ++k) m.positions.data()[k] += n(rng);
    out.push_back(std::move(m));
  }
  return out;
}

Image synthetic_detail(const Eigen::Vector3d& z, int size, double exponent) {
  const Eigen::Vector3d depth = z.array().pow(exponent);
  Image d(Rect::from_size(size, size), 4, 0.0f);
  for (int py = 0; py < size; ++py)
    for (int px = 0; px < size; ++px) {
      const double x = ((px + 0.5) / size - 0.5) * 10, y = (0.5 - (py + 0.5) / size) * 12;
      if (x * x / 25 + y * y / 36 >= 0.95) continue;  // off the face: invalid
      const Eigen::Vector3d delta = normal(depth, x, y) - Eigen::Vector3d::UnitZ();
      float* p = d.pixel(px, py);
      for (int c = 0; c < 3; ++c) p[c] = float(delta[c]);
      p[3] = 1.0f;
    }
  return d;
}

SyntheticExpressionSet make_synthetic_expressions(const SyntheticExpressionOptions& options) {
  SyntheticExpressionSet s;
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<double> unit(0, 1);
  std::mt19937 noise_rng(options.seed + 7919);  // its own stream: noise does not change the set
  std::normal_distribution<double> noise(0, 1);
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  s.space.neutral = synthetic_markers(Eigen::Vector3d::Zero(), identity, Eigen::Vector3d::Zero());
  s.space.rigid = {"forehead_l", "forehead_c", "forehead_r", "nose_bridge", "ear_l", "ear_r"};
  s.region = Rect::from_size(options.size, options.size);
  for (int i = 0; i <= options.examples; ++i) {
    Eigen::Vector3d z = Eigen::Vector3d::Zero();
    Eigen::Matrix3d rotation = identity;
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    if (i > 0) {
      z = {unit(rng), unit(rng), unit(rng)};
      random_head_pose(options.seed * 1000 + std::uint32_t(i), options.head_motion, rotation,
                       translation);
    }
    Markers m = synthetic_markers(z, rotation, translation);
    if (options.marker_noise > 0)
      for (Eigen::Index k = 0; k < m.positions.size(); ++k)
        m.positions.data()[k] += options.marker_noise * noise(noise_rng);
    s.space.examples.push_back(std::move(m));
    s.space.names.push_back(i == 0 ? "neutral" : fmt::format("expression_{:02}", i));
    s.details.push_back(synthetic_detail(z, options.size, options.detail_exponent));
    s.latent.push_back(z);
  }
  return s;
}

}  // namespace crease::test
