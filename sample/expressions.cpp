// SPDX-License-Identifier: Apache-2.0
#include "sample/expressions.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "nodes/mesh/uv_layout.h"
#include "sample/face_model.h"

namespace crease::sample {
namespace {

constexpr double kPi = std::numbers::pi;

double smoothstep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// 1 between a and b, easing in over `ramp` mm on either side.
double band(double x, double a, double b, double ramp) {
  return smoothstep(a - ramp, a, x) * (1 - smoothstep(b, b + ramp, x));
}

double gauss(double d, double sigma) {
  return std::exp(-0.5 * d * d / (sigma * sigma));
}

// Weights of the face's moving parts at (x, y); |x| mirrors the right side onto the left.
double mouth_corners(double x, double y) {
  return gauss(std::hypot(std::abs(x) - 26, y + 45), 10);
}
double cheeks(double x, double y) {
  return gauss(std::hypot(std::abs(x) - 38, y + 8), 14);
}
double lower_lids(double x, double y) {
  return gauss(std::abs(x) - 31, 9) * gauss(y - 11, 4);
}

// The crow's feet around an outer eye corner: lines radiating from (±47, 22) toward the
// temple, about 4.5 mm apart 10 mm out.
double crow_region(double x, double y) {
  const double dx = std::abs(x) - 47, dy = y - 22, r = std::hypot(dx, dy);
  return smoothstep(3, 6, r) * (1 - smoothstep(14, 20, r)) * gauss(std::atan2(dy, dx), 0.7);
}
double crow_pattern(double x, double y) {
  return -std::cos(14 * std::atan2(y - 22, std::abs(x) - 47));
}

// The nasolabial fold: from beside the nose wing (±15, −14) down and out to (±31, −52), a groove
// with the cheek's fullness beside it.
double nasolabial_offset(double x, double y) {
  return std::abs(x) - (15 + 0.42 * (-14 - y));
}
double nasolabial_region(double x, double y) {
  return band(y, -50, -14, 4) * gauss(nasolabial_offset(x, y) - 1, 6);
}
double nasolabial_pattern(double x, double y) {
  const double d = nasolabial_offset(x, y);
  return -1.1 * gauss(d, 2.2) + 0.4 * gauss(d - 4, 3);
}

double forehead_region(double x, double y) {
  return band(y, 52, 76, 5) * gauss(x, 30);
}
double under_eye_region(double x, double y) {
  return gauss(std::abs(x) - 31, 8) * band(y, 4, 11, 2);
}
double glabella_region(double x, double y) {
  return gauss(x, 12) * band(y, 35, 51, 3);
}

// Latent k's wrinkle pattern times its region (mm).
double wrinkles(int k, double x, double y) {
  switch (k) {
    case 0:  // forehead lines, curving down toward the temples
      return 0.45 * std::cos(2 * kPi * (y - 53 + 0.004 * x * x) / 7.5) * forehead_region(x, y);
    case 1:  // two vertical frown lines between the brows
      return -0.9 * (gauss(x - 6.5, 1.6) + gauss(x + 6.5, 1.6)) * glabella_region(x, y);
    case 2:  // nasolabial folds and light crow's feet
      return nasolabial_pattern(x, y) * nasolabial_region(x, y) +
             0.2 * crow_pattern(x, y) * crow_region(x, y);
    default:  // deep crow's feet and lines under the eyes
      return 0.3 * crow_pattern(x, y) * crow_region(x, y) +
             0.2 *
                 std::cos(2 * kPi * (y - 8 + 0.01 * (std::abs(x) - 31) * (std::abs(x) - 31)) /
                          3.5) *
                 under_eye_region(x, y);
  }
}

}  // namespace

const std::array<std::string, kLatentCount>& latent_names() {
  static const std::array<std::string, kLatentCount> names{"brow_raise", "frown", "smile",
                                                           "squint"};
  return names;
}

std::vector<SampleExpression> sample_expressions() {
  std::vector<SampleExpression> list{{"neutral", Latent::Zero(), ExpressionRole::Neutral}};
  for (int k = 0; k < kLatentCount; ++k)
    list.push_back({latent_names()[std::size_t(k)], Latent::Unit(k), ExpressionRole::Example});
  list.push_back({"held_out", Latent(0.45, 0.0, 0.35, 0.2), ExpressionRole::HeldOut});
  return list;
}

Eigen::Vector3d expression_displacement(const Latent& z, const Eigen::Vector2d& xy) {
  const double x = xy.x(), y = xy.y();
  // Brow raise: the brows and the forehead above them slide up, less and less toward the
  // hairline (a slope the markers' rows resolve: they are ~14 mm apart).
  const double brow = smoothstep(22, 42, y) * (1 - smoothstep(46, 72, y)) *
                      gauss(std::max(0.0, std::abs(x) - 30), 12);
  // Frown: the inner brows pull down and together.
  const double frown = gauss(std::abs(x) - 13, 10) * gauss(y - 43, 7);
  const double outer_brow = gauss(std::hypot(std::abs(x) - 40, y - 42), 8);
  const double m = mouth_corners(x, y), c = cheeks(x, y), l = lower_lids(x, y);
  Eigen::Vector3d d = z[0] * Eigen::Vector3d(0, 6 * brow, 0.6 * brow);
  d += z[1] * Eigen::Vector3d(-2.5 * std::tanh(x / 4) * frown, -3.5 * frown, 0.8 * frown);
  d += z[2] * (Eigen::Vector3d(3.2 * std::tanh(x / 6) * m, 2.8 * m, -1.0 * m) +
               Eigen::Vector3d(0, 2.5 * c, 1.8 * c) + Eigen::Vector3d(0, 1.0 * l, 0));
  d += z[3] * (Eigen::Vector3d(0, 2.8 * l, 0.6 * l) + Eigen::Vector3d(0, 1.2 * c, 0.6 * c) +
               Eigen::Vector3d(0, -1.5 * outer_brow, 0));
  return d;
}

double wrinkle_region(int k, const Eigen::Vector2d& xy) {
  const double x = xy.x(), y = xy.y();
  switch (k) {
    case 0:
      return forehead_region(x, y);
    case 1:
      return glabella_region(x, y);
    case 2:
      return std::max(nasolabial_region(x, y), crow_region(x, y));
    default:
      return std::max(crow_region(x, y), under_eye_region(x, y));
  }
}

double wrinkle_height(const Latent& z, const Eigen::Vector2d& xy) {
  double h = 0;
  for (int k = 0; k < kLatentCount; ++k)
    if (z[k] != 0) h += z[k] * wrinkles(k, xy.x(), xy.y());
  return h;
}

Mesh expression_mesh(const Latent& z) {
  Mesh mesh = generic_face_mesh();
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const Eigen::Vector2d xy = face_plane_point(vertex_uv(v));
    const Eigen::Vector3d d = expression_displacement(z, xy);
    const Eigen::Vector3d skin = generic_face_point(face_plane_uv(xy + d.head<2>()));
    mesh.positions[std::size_t(v)] = subject_from_generic(skin + Eigen::Vector3d(0, 0, d.z()));
  }
  return mesh;
}

Image detail_map(const Latent& z, int size) {
  Image map(Rect::from_size(size, size), 4);
  // Derivatives by central differences of the analytic surface and height (a step far below
  // the wrinkles' scale of millimetres: 1e-5 of the sheet is about 2 µm).
  const double e = 1e-5;
  auto height = [&](const Eigen::Vector2d& uv) { return wrinkle_height(z, face_plane_point(uv)); };
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) {
      const Eigen::Vector2d uv = texel_centre_uv(i, j, size);
      const Eigen::Vector2d du(e, 0), dv(0, e);
      const Eigen::Vector3d pu =
          (generic_face_point(uv + du) - generic_face_point(uv - du)) / (2 * e);
      const Eigen::Vector3d pv =
          (generic_face_point(uv + dv) - generic_face_point(uv - dv)) / (2 * e);
      const Eigen::Vector2d hg((height(uv + du) - height(uv - du)) / (2 * e),
                               (height(uv + dv) - height(uv - dv)) / (2 * e));
      // The surface gradient of h: J (JᵀJ)⁻¹ ∇_uv h with J = [P_u P_v]; displacing the surface
      // by h along its normal N turns N to N − ∇h (to first order in h).
      Eigen::Matrix<double, 3, 2> jacobian;
      jacobian << pu, pv;
      const Eigen::Vector3d gradient = jacobian * (jacobian.transpose() * jacobian).inverse() * hg;
      const Eigen::Vector3d n = pu.cross(pv).normalized();
      const Eigen::Vector3d t = (pu - pu.dot(n) * n).normalized();
      const Eigen::Vector3d b = n.cross(t);
      const Eigen::Vector3d detailed =
          Eigen::Vector3d(-gradient.dot(t), -gradient.dot(b), 1).normalized();
      float* p = map.pixel(i, j);
      p[0] = float(detailed.x());
      p[1] = float(detailed.y());
      p[2] = float(detailed.z() - 1);
      p[3] = 1;
    }
  return map;
}

}  // namespace crease::sample
