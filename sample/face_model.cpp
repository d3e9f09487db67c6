// SPDX-License-Identifier: Apache-2.0
#include "sample/face_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>

#include "evaluation/parametric_mesh.h"

namespace crease::sample {
namespace {

constexpr double kPi = std::numbers::pi;
// The head's ellipsoid (half-width, half-height, depth) and the angles the sheet spans.
constexpr double kHalfWidth = 78, kHalfHeight = 112, kDepth = 90;
constexpr double kLongitude = 70 * kPi / 180, kLatitude = 60 * kPi / 180;

// A Gaussian bump of height 1 at (cx, cy), deviations sx, sy (mm).
double bump(double x, double y, double cx, double cy, double sx, double sy) {
  const double dx = (x - cx) / sx, dy = (y - cy) / sy;
  return std::exp(-0.5 * (dx * dx + dy * dy));
}

// The same on both sides of the face (x = ±cx).
double pair(double x, double y, double cx, double cy, double sx, double sy) {
  return bump(x, y, cx, cy, sx, sy) + bump(x, y, -cx, cy, sx, sy);
}

// The features' height above the ellipsoid at (x, y), mm. Every term is a smooth bump, so the
// surface has no creases for shading to trip on; the nose falls more steeply below its tip than
// above it (two deviations, which keeps the slope continuous: both halves are flat at the tip).
double feature_height(double x, double y) {
  const double below_tip = y < -8 ? 5.0 : 16.0;
  const double nose = 16 * bump(x, y, 0, -8, 7.5, below_tip) + 3 * bump(x, y, 0, 30, 7, 10) +
                      4 * pair(x, y, 13, -15, 5, 5);
  const double eyes = -11 * pair(x, y, 31, 24, 13, 9) + 6 * pair(x, y, 31, 22, 8, 6);
  const double brows = 4 * pair(x, y, 26, 40, 16, 6);
  const double cheeks = 5 * pair(x, y, 42, 0, 13, 13);
  const double mouth = 5 * bump(x, y, 0, -40, 15, 4.5) + 4.5 * bump(x, y, 0, -52, 13, 4.5);
  const double chin = 7 * bump(x, y, 0, -82, 17, 12);
  return nose + eyes + brows + cheeks + mouth + chin;
}

struct Place {
  const char* name;
  double x, y;
  bool rigid;
};

// Where the markers go (face plane, mm); mirrored pairs are listed as _l (x < 0) and _r.
constexpr Place kPlaces[] = {
    {"forehead_top_l", -24, 74, true}, {"forehead_top_c", 0, 77, true},
    {"forehead_top_r", 24, 74, true},  {"nose_bridge", 0, 20, true},
    {"nose_tip", 0, -8, true},         {"forehead_l2", -32, 58, false},
    {"forehead_l1", -14, 56, false},   {"forehead_r1", 14, 56, false},
    {"forehead_r2", 32, 58, false},    {"forehead_l3", -20, 67, false},
    {"forehead_c", 0, 60, false},      {"forehead_r3", 20, 67, false},
    {"glabella", 0, 44, false},        {"brow_l_inner", -13, 45, false},
    {"brow_l_mid", -28, 48, false},    {"brow_l_outer", -35, 41, false},
    {"brow_r_inner", 13, 45, false},   {"brow_r_mid", 28, 48, false},
    {"brow_r_outer", 35, 41, false},   {"eye_l_outer", -44, 22, false},
    {"eye_r_outer", 44, 22, false},    {"lid_l_lower", -31, 12, false},
    {"lid_l_upper", -30, 32, false},   {"lid_r_upper", 30, 32, false},
    {"lid_r_lower", 31, 12, false},    {"cheek_l_upper", -40, 0, false},
    {"cheek_r_upper", 40, 0, false},   {"nose_wing_l", -18, -16, false},
    {"nose_wing_r", 18, -16, false},   {"cheek_l", -36, -18, false},
    {"cheek_r", 36, -18, false},       {"nasolabial_l", -22, -30, false},
    {"nasolabial_r", 22, -30, false},  {"lip_upper", 0, -38, false},

    {"mouth_l", -26, -45, false},      {"mouth_r", 26, -45, false},
    {"lip_lower", 0, -53, false},      {"cheek_l_low", -36, -34, false},
    {"cheek_r_low", 36, -34, false},   {"jaw_l", -34, -58, false},
    {"jaw_r", 34, -58, false},         {"chin_l", -18, -72, false},
    {"chin_c", 0, -80, false},         {"chin_r", 18, -72, false},
};

}  // namespace

Eigen::Vector2d face_plane_point(const Eigen::Vector2d& uv) {
  const double phi = (2 * uv.x() - 1) * kLongitude, theta = (2 * uv.y() - 1) * kLatitude;
  return {kHalfWidth * std::cos(theta) * std::sin(phi), kHalfHeight * std::sin(theta)};
}

Eigen::Vector2d face_plane_uv(const Eigen::Vector2d& xy) {
  const double theta = std::asin(std::clamp(xy.y() / kHalfHeight, -1.0, 1.0));
  const double phi = std::asin(std::clamp(xy.x() / (kHalfWidth * std::cos(theta)), -1.0, 1.0));
  return {(phi / kLongitude + 1) / 2, (theta / kLatitude + 1) / 2};
}

Eigen::Vector3d generic_face_point(const Eigen::Vector2d& uv) {
  const double phi = (2 * uv.x() - 1) * kLongitude, theta = (2 * uv.y() - 1) * kLatitude;
  const Eigen::Vector2d p = face_plane_point(uv);
  // The features fade out toward the sheet's rim, which stays on the ellipsoid.
  const double rim = std::cos(theta) * std::cos(phi);
  const double fade = rim > 0.25 ? 1.0 : std::pow(std::max(rim, 0.0) / 0.25, 2);
  return {p.x(), p.y(), kDepth * rim + fade * feature_height(p.x(), p.y())};
}

Mesh generic_face_mesh() {
  return grid_mesh(generic_face_point, kFaceGrid);
}

Eigen::Vector3d subject_from_generic(const Eigen::Vector3d& g) {
  // Proportions and a fuller nose and chin, then a small head turn and offset (the generic is
  // authored in its own frame; the fit's similarity removes pose, the spline the rest).
  Eigen::Vector3d s(1.05 * g.x(), 0.96 * g.y(), 1.03 * g.z());
  s.z() += 2.5 * bump(g.x(), g.y(), 0, -6, 9, 14) + 2 * bump(g.x(), g.y(), 0, -80, 20, 12);
  s.x() += 4e-4 * g.x() * g.y();
  const Eigen::Matrix3d turn = (Eigen::AngleAxisd(3 * kPi / 180, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(-2 * kPi / 180, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  return turn * s + Eigen::Vector3d(1.5, -2, -40);
}

Eigen::Vector2d vertex_uv(int vertex) {
  const int n = kFaceGrid + 1;
  return {double(vertex % n) / kFaceGrid, double(vertex / n) / kFaceGrid};
}

std::vector<FaceMarker> face_markers() {
  std::vector<FaceMarker> markers;
  const int n = kFaceGrid + 1;
  for (const Place& place : kPlaces) {
    int best = 0;
    double best_distance = std::numeric_limits<double>::infinity();
    for (int v = 0; v < n * n; ++v) {
      const double d = (face_plane_point(vertex_uv(v)) - Eigen::Vector2d(place.x, place.y)).norm();
      if (d < best_distance) {
        best_distance = d;
        best = v;
      }
    }
    markers.push_back({place.name, best, place.rigid});
  }
  return markers;
}

}  // namespace crease::sample
