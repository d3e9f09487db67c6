// SPDX-License-Identifier: Apache-2.0
#include "nodes/capture/triangulation.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "nodes/error.h"

namespace crease {
namespace {

/// H&Z §4.4.4 normalisation of a view's pixels, with the image's frame as the point set.
Eigen::Matrix3d pixel_normalisation(const Camera& camera) {
  const double s = 2.0 * std::sqrt(2.0) / std::hypot(double(camera.width), double(camera.height));
  Eigen::Matrix3d T;
  T << s, 0, -s * camera.width / 2.0, 0, s, -s * camera.height / 2.0, 0, 0, 1;
  return T;
}

double squared_error(std::span<const PointView> views, const Eigen::Vector3d& X) {
  double sum = 0;
  for (const PointView& v : views) sum += (v.camera->project(X) - v.pixel).squaredNorm();
  return sum;
}

/// True when X is on the same side (sign of depth) of every camera as `reference`.
bool same_sides(std::span<const PointView> views, const Eigen::Vector3d& X,
                const Eigen::Vector3d& reference) {
  for (const PointView& v : views)
    if ((v.camera->to_camera(X).z() > 0) != (v.camera->to_camera(reference).z() > 0)) return false;
  return true;
}

}  // namespace

Eigen::Matrix<double, 2, 3> projection_jacobian(const Camera& camera,
                                                const Eigen::Vector3d& world) {
  const Eigen::Matrix3d M = camera.K * camera.R;
  const Eigen::Vector3d p = camera.K * camera.to_camera(world);
  Eigen::Matrix<double, 2, 3> J;
  J.row(0) = (M.row(0) - (p.x() / p.z()) * M.row(2)) / p.z();
  J.row(1) = (M.row(1) - (p.y() / p.z()) * M.row(2)) / p.z();
  return J;
}

double reprojection_error(const PointView& view, const Eigen::Vector3d& world) {
  return (view.camera->project(world) - view.pixel).norm();
}

std::optional<Eigen::Vector3d> triangulate_dlt(std::span<const PointView> views) {
  if (views.size() < 2) throw_processing("triangulation: needs two or more views");
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const PointView& v : views) centroid += v.camera->centre();
  centroid /= double(views.size());
  double spread = 0;
  for (const PointView& v : views) spread += (v.camera->centre() - centroid).norm();
  spread /= double(views.size());
  if (!(spread > 0)) throw_processing("triangulation: the cameras share a centre");
  // World = U · conditioned: the cameras' centroid at the origin, their mean distance 1.
  Eigen::Matrix4d U = Eigen::Matrix4d::Identity();
  U.topLeftCorner<3, 3>() *= spread;
  U.topRightCorner<3, 1>() = centroid;

  Eigen::MatrixXd A(2 * Eigen::Index(views.size()), 4);
  for (std::size_t i = 0; i < views.size(); ++i) {
    const Camera& camera = *views[i].camera;
    const Eigen::Matrix3d T = pixel_normalisation(camera);
    const Eigen::Matrix<double, 3, 4> P = T * camera.projection() * U;
    const Eigen::Vector3d x = T * views[i].pixel.homogeneous();
    // H&Z (12.2): x (p³ᵀX) − (p¹ᵀX) = 0 and y (p³ᵀX) − (p²ᵀX) = 0; rows of unit length.
    const Eigen::Index r = 2 * Eigen::Index(i);
    A.row(r) = x.x() * P.row(2) - P.row(0);
    A.row(r + 1) = x.y() * P.row(2) - P.row(1);
    A.row(r).normalize();
    A.row(r + 1).normalize();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d X = svd.matrixV().col(3);  // unit length
  if (!(std::abs(X.w()) > 1e-9)) return std::nullopt;
  return (U * X).hnormalized();
}

Eigen::Vector3d refine_point(std::span<const PointView> views, const Eigen::Vector3d& start,
                             const RefineOptions& options) {
  const Eigen::Index rows = 2 * Eigen::Index(views.size());
  Eigen::VectorXd r(rows);
  Eigen::MatrixXd J(rows, 3);
  auto linearise = [&](const Eigen::Vector3d& X) {
    for (std::size_t i = 0; i < views.size(); ++i) {
      const Eigen::Index k = 2 * Eigen::Index(i);
      r.segment<2>(k) = views[i].camera->project(X) - views[i].pixel;
      J.middleRows<2>(k) = projection_jacobian(*views[i].camera, X);
    }
  };
  Eigen::Vector3d X = start;
  linearise(X);
  double cost = r.squaredNorm();
  Eigen::Matrix3d H = J.transpose() * J;
  double lambda = 1e-3;
  for (int iteration = 0; iteration < options.max_iterations && cost > 0; ++iteration) {
    const Eigen::Vector3d g = J.transpose() * r;
    // Marquardt's damping, λ·diag(JᵀJ): the step is invariant to the scale of each coordinate.
    Eigen::Matrix3d damped = H;
    damped.diagonal() *= 1.0 + lambda;
    const Eigen::Vector3d step = damped.ldlt().solve(-g);
    if (!step.allFinite()) break;
    const Eigen::Vector3d candidate = X + step;
    const double candidate_cost = squared_error(views, candidate);
    if (candidate_cost < cost && same_sides(views, candidate, X)) {
      X = candidate;
      cost = candidate_cost;
      linearise(X);
      H = J.transpose() * J;
      lambda = std::max(lambda / 10, 1e-12);
      if (step.norm() <= options.relative_step * (X - views.front().camera->centre()).norm()) break;
    } else {
      lambda *= 10;
      if (lambda > 1e16) break;  // no step lowers the error: X is a minimum to rounding
    }
  }
  return X;
}

double TriangulatedMarker::rms() const {
  return std::sqrt(0.5 * (error_left * error_left + error_right * error_right));
}

StereoTriangulation triangulate_markers(const Markers& left, const Markers& right,
                                        const Camera& left_camera, const Camera& right_camera,
                                        const std::string& what) {
  if (left.dimensions() != 2 || right.dimensions() != 2)
    throw_processing("triangulation: marker sets must be 2D (pixels)");
  const Eigen::Vector3d cl = left_camera.centre(), cr = right_camera.centre();
  // Centres 1e-9 apart relative to their distance from the origin are one centre to rounding.
  if (!((cl - cr).norm() > 1e-9 * std::max(cl.norm(), cr.norm())))
    throw_bad_input(fmt::format(
        "{}: the left and right cameras have the same centre, so no ray pair can fix a depth",
        what));
  std::unordered_map<std::string, int> right_row, left_row;
  for (int i = 0; i < right.size(); ++i) right_row.emplace(right.names[std::size_t(i)], i);
  for (int i = 0; i < left.size(); ++i) left_row.emplace(left.names[std::size_t(i)], i);

  StereoTriangulation result;
  for (int i = 0; i < left.size(); ++i) {
    const std::string& name = left.names[std::size_t(i)];
    auto it = right_row.find(name);
    if (it == right_row.end()) {
      result.left_only.push_back(name);
      continue;
    }
    const PointView views[2] = {{&left_camera, left.positions.row(i).transpose()},
                                {&right_camera, right.positions.row(it->second).transpose()}};
    const std::optional<Eigen::Vector3d> linear = triangulate_dlt(views);
    if (!linear) {
      result.rejected.push_back({name, "its rays are parallel (they meet at infinity)"});
      continue;
    }
    const Eigen::Vector3d X = refine_point(views, *linear);
    const double depth_left = left_camera.to_camera(X).z();
    const double depth_right = right_camera.to_camera(X).z();
    if (!(depth_left > 0) || !(depth_right > 0)) {
      std::string reason = !(depth_left > 0) && !(depth_right > 0)
                               ? fmt::format("behind both cameras (depths {:.6g} and {:.6g})",
                                             depth_left, depth_right)
                               : fmt::format("behind the {} camera (depth {:.6g})",
                                             depth_left > 0 ? "right" : "left",
                                             depth_left > 0 ? depth_right : depth_left);
      result.rejected.push_back({name, std::move(reason)});
      continue;
    }
    TriangulatedMarker m;
    m.name = name;
    m.position = X;
    m.error_left = reprojection_error(views[0], X);
    m.error_right = reprojection_error(views[1], X);
    m.dlt_rms = std::sqrt(0.5 * squared_error(views, *linear));
    result.markers.push_back(std::move(m));
  }
  for (int i = 0; i < right.size(); ++i)
    if (!left_row.count(right.names[std::size_t(i)]))
      result.right_only.push_back(right.names[std::size_t(i)]);

  result.points.positions.resize(Eigen::Index(result.markers.size()), 3);
  for (std::size_t k = 0; k < result.markers.size(); ++k) {
    result.points.names.push_back(result.markers[k].name);
    result.points.positions.row(Eigen::Index(k)) = result.markers[k].position.transpose();
  }
  return result;
}

}  // namespace crease
