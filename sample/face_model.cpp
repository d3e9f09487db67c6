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
// The head's ellipsoid (half-width, half-height, depth), the longitude the sheet reaches round
// it and the heights of the sheet's top and bottom rows (mm): the sheet runs from the top of the
// forehead down past the chin and jaw to the neck.
constexpr double kHalfWidth = 78, kHalfHeight = 112, kDepth = 90;
constexpr double kLongitude = 70 * kPi / 180;
constexpr double kTop = 104, kBottom = -130;

double smoothstep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// A smooth maximum of a and b: within ~k of the larger, and C∞.
double soft_max(double a, double b, double k) {
  const double high = std::max(a, b);
  return high + k * std::log1p(std::exp(-std::abs(a - b) / k));
}

// A Gaussian bump of height 1 at (cx, cy), deviations sx, sy (mm).
double bump(double x, double y, double cx, double cy, double sx, double sy) {
  const double dx = (x - cx) / sx, dy = (y - cy) / sy;
  return std::exp(-0.5 * (dx * dx + dy * dy));
}

// The same on both sides of the face (x = ±cx).
double pair(double x, double y, double cx, double cy, double sx, double sy) {
  return bump(x, y, cx, cy, sx, sy) + bump(x, y, -cx, cy, sx, sy);
}

// A groove's (or ridge's) profile across it: 1 on its centre line, deviation `width`.
double line(double distance, double width) {
  return std::exp(-0.5 * distance * distance / (width * width));
}

// 1 for |t| < a, easing to 0 by a + ramp.
double within(double t, double a, double ramp) {
  return 1 - smoothstep(a, a + ramp, std::abs(t));
}

// The head's 1 − (x/a)² − |y/b|^p: positive on the head, 0 on its outline. An ellipsoid above
// y = 0, the cheekbones' level (p = 2); below it p = 3, so the lower face stays broad down to
// the jaw instead of narrowing to an egg's point.
double head_q(double x, double y) {
  const double t = std::abs(y / kHalfHeight);
  return 1 - (x / kHalfWidth) * (x / kHalfWidth) - (y > 0 ? t * t : t * t * t);
}

// The head's depth at (x, y), kDepth √q; past q0 (toward and beyond the outline) it goes on
// receding along its tangent, so the sheet stays C¹ wherever it reaches.
double head_depth(double x, double y) {
  constexpr double q0 = 0.04;
  const double q = head_q(x, y);
  return q > q0 ? kDepth * std::sqrt(q) : kDepth * (std::sqrt(q0) + (q - q0) / (2 * std::sqrt(q0)));
}

// How far (mm) (x, y) lies below the jaw line: the chin's underside at y = −88 in the middle,
// the jaw rising to its angle (|x| ≈ 60, y ≈ −52) and from there curving up toward the ear
// (y ≈ −23 at |x| = 70, where it meets the sheet's side).
double below_jaw(double x, double y) {
  const double t = std::abs(x) / 55;
  const double jaw = -88 + 30 * t * t + 20 * smoothstep(58, 74, std::abs(x));
  return jaw - y;
}

// The neck's half-width at height y: 48 mm at the bottom, widening under the ears to meet the
// jaw's back edge.
double neck_half_width(double y) {
  return 48 + 18 * smoothstep(-100, -40, y);
}

// The neck: a column in front of the head's centre, its front 30 mm out, its sides turning back
// (an ellipse across x, continued along its tangent near its edge as head_depth is).
double neck_depth(double x, double y) {
  constexpr double q0 = 0.04;
  const double t = x / neck_half_width(y), q = 1 - t * t;
  return -25 + 55 * (q > q0 ? std::sqrt(q) : std::sqrt(q0) + (q - q0) / (2 * std::sqrt(q0)));
}

// The eye's lids over the eyeball, about the eye's centre (±31, 21): the line where the closed
// lids meet (a shallow groove along a flat curve from the inner to the outer corner) and the
// upper lid's crease, an arc 7 mm above it.
double eyelids(double x, double y) {
  const double ex = std::abs(x) - 31;
  const double fissure = 19.5 + 0.012 * ex * ex, crease = 27.5 - 0.018 * ex * ex;
  return -1.4 * line(y - fissure, 1.3) * within(ex, 11, 3) -
         1.1 * line(y - crease, 1.4) * within(ex, 10, 5);
}

// The nose: a bridge rising from the nasion (y = 28) to the tip (y = −4),
// widening as it goes, a rounded tip, the alae (the wings either side of the tip's base) with the
// groove round them, and the nostrils, two steep dimples in the underside between the tip and the
// upper lip.
double nose(double x, double y) {
  const double rise = smoothstep(28, -4, y);
  const double height = 4 + 15 * rise, width = 6.5 + 3.5 * rise;
  double below = 1;
  if (y < -4) below = std::exp(-0.5 * (y + 4) * (y + 4) / 64);
  if (y > 28) below = std::exp(-0.5 * (y - 28) * (y - 28) / 36);
  const double bridge = height * below * std::exp(-0.5 * x * x / (width * width));
  const double tip = 4 * bump(x, y, 0, -4, 8, 6.5);
  const double alae = 5.5 * pair(x, y, 12.5, -10, 5, 4.5);
  const double ax = std::abs(x) - 13, ay = y + 10, r = std::hypot(ax, ay);
  const double alar_groove = -1.6 * line(r - 6.8, 1.3) * smoothstep(-4, 1, ax);
  const double nostrils = -6.5 * pair(x, y, 6, -13.5, 2.6, 1.9);
  return bridge + tip + alae + alar_groove + nostrils;
}

// The mouth: the muzzle's fullness, the upper and lower lips' vermilion with the raised border
// above the upper (Cupid's bow), the mouth line between the lips, the corners' dimples, the
// philtrum (two ridges and the groove between, from the nose down to the lip) and the fold
// between the lower lip and the chin.
double mouth(double x, double y) {
  const double muzzle = 3.5 * bump(x, y, 0, -40, 22, 13);
  const double upper = 4 * bump(x, y, 0, -40.5, 15, 3.2), lower = 4.5 * bump(x, y, 0, -49, 13, 3.6);
  const double bow = -37.5 + 1.5 * line(std::abs(x) - 4.5, 2.5) - 1.0 * line(x, 1.5);
  const double border = 0.8 * line(y - bow, 1.1) * within(x, 14, 5);
  const double mouth_line = -2.4 * line(y + 44.5, 1.3) * within(x, 22, 5);
  const double corners = -1.5 * pair(x, y, 26, -44.5, 2.5, 2.5);
  const double philtrum = (1.2 * pair(x, y, 4.5, -27, 1.6, 5) - 0.6 * bump(x, y, 0, -27, 2, 5));
  const double labiomental = -2 * bump(x, y, 0, -58, 14, 3);
  return muzzle + upper + lower + border + mouth_line + corners + philtrum + labiomental;
}

// The features' height above the head at (x, y), mm. Every term is smooth, so the surface
// has no creases for shading to trip on.
double feature_height(double x, double y) {
  const double sockets = -10 * pair(x, y, 31, 23, 14, 10);
  const double eyeballs = 6.5 * pair(x, y, 31, 21, 9.5, 6.5);
  const double brows = 4 * pair(x, y, 27, 38, 16, 6);
  const double cheekbones = 7.5 * pair(x, y, 47, 8, 12, 8) + 3 * pair(x, y, 36, -15, 14, 13) -
                            2.5 * pair(x, y, 50, -28, 9, 12);
  const double temples = -4 * pair(x, y, 62, 40, 10, 16);
  const double chin = 9 * bump(x, y, 0, -76, 16, 9);
  return sockets + eyeballs + eyelids(x, y) + brows + nose(x, y) + cheekbones + temples +
         mouth(x, y) + chin;
}

// The half-width w(y) the sheet wraps round to kLongitude at height y: the head's outline, and
// from there down to the jaw's angle it narrows to the neck's, so that the sheet's side follows
// the jaw line's back part (which meets it at y ≈ −23) instead of reaching past it.
double half_width(double y) {
  const double head = kHalfWidth * std::sqrt(std::max(0.0, head_q(0, y)));
  return head + (neck_half_width(y) - head) * smoothstep(-10, -60, y);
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
    {"nose_tip", 0, -4, true},         {"forehead_l2", -32, 58, false},
    {"forehead_l1", -14, 56, false},   {"forehead_r1", 14, 56, false},
    {"forehead_r2", 32, 58, false},    {"forehead_l3", -20, 67, false},
    {"forehead_c", 0, 60, false},      {"forehead_r3", 20, 67, false},
    {"glabella", 0, 44, false},        {"brow_l_inner", -13, 45, false},
    {"brow_l_mid", -28, 48, false},    {"brow_l_outer", -35, 41, false},
    {"brow_r_inner", 13, 45, false},   {"brow_r_mid", 28, 48, false},
    {"brow_r_outer", 35, 41, false},   {"eye_l_outer", -45, 22, false},
    {"eye_r_outer", 45, 22, false},    {"lid_l_lower", -31, 12, false},
    {"lid_l_upper", -30, 32, false},   {"lid_r_upper", 30, 32, false},
    {"lid_r_lower", 31, 12, false},    {"cheek_l_upper", -40, 0, false},
    {"cheek_r_upper", 40, 0, false},   {"nose_wing_l", -20, -14, false},
    {"nose_wing_r", 20, -14, false},   {"cheek_l", -36, -18, false},
    {"cheek_r", 36, -18, false},       {"nasolabial_l", -22, -30, false},
    {"nasolabial_r", 22, -30, false},  {"lip_upper", 0, -34, false},

    {"mouth_l", -26, -45, false},      {"mouth_r", 26, -45, false},
    {"lip_lower", 0, -51, false},      {"cheek_l_low", -39, -34, false},
    {"cheek_r_low", 39, -34, false},   {"jaw_l", -40, -60, false},
    {"jaw_r", 40, -60, false},         {"chin_l", -18, -72, false},
    {"chin_c", 0, -80, false},         {"chin_r", 18, -72, false},
};

}  // namespace

Eigen::Vector2d face_plane_point(const Eigen::Vector2d& uv) {
  const double y = kBottom + uv.y() * (kTop - kBottom);
  return {half_width(y) * std::sin((2 * uv.x() - 1) * kLongitude), y};
}

Eigen::Vector2d face_plane_uv(const Eigen::Vector2d& xy) {
  const double phi = std::asin(std::clamp(xy.x() / half_width(xy.y()), -1.0, 1.0));
  return {(phi / kLongitude + 1) / 2, (xy.y() - kBottom) / (kTop - kBottom)};
}

namespace {

// The generic face's z at face-plane point xy.
double generic_face_height(const Eigen::Vector2d& xy) {
  const double x = xy.x(), y = xy.y();
  // The features fade out toward the head's outline; below the jaw line the face turns under
  // (steeply, over ~14 mm) and the neck takes over.
  const double fade = smoothstep(0.02, 0.12, head_q(x, y));
  const double face =
      head_depth(x, y) + fade * feature_height(x, y) - 150 * smoothstep(-4, 10, below_jaw(x, y));
  return soft_max(face, neck_depth(x, y), 3);
}

}  // namespace

Eigen::Vector3d generic_face_point(const Eigen::Vector2d& uv) {
  const Eigen::Vector2d p = face_plane_point(uv);
  return {p.x(), p.y(), generic_face_height(p)};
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
