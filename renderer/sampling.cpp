// SPDX-License-Identifier: Apache-2.0
#include "renderer/sampling.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace crease::renderer {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

std::vector<float> row_sums(const std::vector<float>& weights, int width, int height) {
  std::vector<float> sums(std::size_t(height), 0.0f);
  for (int y = 0; y < height; ++y) {
    double s = 0;
    for (int x = 0; x < width; ++x)
      s += weights[std::size_t(y) * std::size_t(width) + std::size_t(x)];
    sums[std::size_t(y)] = float(s);
  }
  return sums;
}

}  // namespace

Eigen::Vector3f cosine_hemisphere(const Eigen::Vector2f& u) {
  // Concentric map of [0,1)² onto the unit disk, then lift to the hemisphere.
  const float a = 2 * u.x() - 1, b = 2 * u.y() - 1;
  float r = 0, phi = 0;
  if (a == 0 && b == 0) return Eigen::Vector3f::UnitZ();
  if (std::abs(a) > std::abs(b)) {
    r = a;
    phi = (kPi / 4) * (b / a);
  } else {
    r = b;
    phi = kPi / 2 - (kPi / 4) * (a / b);
  }
  const float x = r * std::cos(phi), y = r * std::sin(phi);
  return {x, y, std::sqrt(std::max(0.0f, 1 - x * x - y * y))};
}

Eigen::Vector3f uniform_sphere(const Eigen::Vector2f& u) {
  const float z = 1 - 2 * u.x();
  const float r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 2 * kPi * u.y();
  return {r * std::cos(phi), r * std::sin(phi), z};
}

Eigen::Vector3f uniform_cone(const Eigen::Vector2f& u, float cos_max) {
  const float z = 1 - u.x() * (1 - cos_max);
  const float r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 2 * kPi * u.y();
  return {r * std::cos(phi), r * std::sin(phi), z};
}

void orthonormal_basis(const Eigen::Vector3f& n, Eigen::Vector3f& t, Eigen::Vector3f& b) {
  const float sign = std::copysign(1.0f, n.z());
  const float a = -1 / (sign + n.z()), c = n.x() * n.y() * a;
  t = {1 + sign * n.x() * n.x() * a, sign * c, -sign * n.x()};
  b = {c, sign + n.y() * n.y() * a, -n.y()};
}

Distribution1D::Distribution1D(std::vector<float> weights) {
  weights_.assign(weights.begin(), weights.end());
  double total = 0;
  for (double w : weights_) total += w;
  if (!(total > 0)) {
    std::fill(weights_.begin(), weights_.end(), 1.0);
    total = double(weights_.size());
  }
  mean_ = total / double(weights_.size());
  cdf_.resize(weights_.size() + 1);
  cdf_[0] = 0;
  for (std::size_t i = 0; i < weights_.size(); ++i) cdf_[i + 1] = cdf_[i] + weights_[i] / total;
  cdf_.back() = 1;
}

float Distribution1D::sample(float u, float& pdf, int& index) const {
  // The last step whose CDF start is ≤ u (steps of weight 0 are never chosen).
  auto it = std::upper_bound(cdf_.begin(), cdf_.end(), double(u));
  index = std::clamp(int(it - cdf_.begin()) - 1, 0, size() - 1);
  const double lo = cdf_[std::size_t(index)], width = cdf_[std::size_t(index) + 1] - lo;
  const double offset = width > 0 ? (double(u) - lo) / width : 0.0;
  pdf = this->pdf(index);
  return std::min(float((index + offset) / size()), std::nextafter(1.0f, 0.0f));
}

Distribution2D::Distribution2D(const std::vector<float>& weights, int width, int height)
    : width_(width), height_(height), marginal_(row_sums(weights, width, height)) {
  rows_.reserve(std::size_t(height));
  for (int y = 0; y < height; ++y)
    rows_.emplace_back(std::vector<float>(weights.begin() + std::ptrdiff_t(y) * width,
                                          weights.begin() + std::ptrdiff_t(y + 1) * width));
}

Eigen::Vector2f Distribution2D::sample(const Eigen::Vector2f& u, float& pdf) const {
  float pdf_y = 0, pdf_x = 0;
  int row = 0, column = 0;
  const float y = marginal_.sample(u.y(), pdf_y, row);
  const float x = rows_[std::size_t(row)].sample(u.x(), pdf_x, column);
  pdf = pdf_x * pdf_y;
  return {x, y};
}

float Distribution2D::pdf(const Eigen::Vector2f& p) const {
  const int x = std::clamp(int(p.x() * float(width_)), 0, width_ - 1);
  const int y = std::clamp(int(p.y() * float(height_)), 0, height_ - 1);
  return marginal_.pdf(y) * rows_[std::size_t(y)].pdf(x);
}

}  // namespace crease::renderer
