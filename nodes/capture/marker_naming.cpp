// SPDX-License-Identifier: Apache-2.0
#include "nodes/capture/marker_naming.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "nodes/error.h"

namespace crease {
namespace {

/// Which detection each layout marker is matched to (−1: none), and how well.
struct Matches {
  std::vector<int> detection;
  int count = 0;
  double squared_residual = 0;  ///< Σ |T(layout_i) − detection|² over the matches
};

double median(std::vector<double> values) {
  const std::size_t n = values.size(), mid = n / 2;
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(mid), values.end());
  const double upper = values[mid];
  if (n % 2) return upper;
  return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + std::ptrdiff_t(mid)));
}

Eigen::Vector2d median_point(const std::vector<Eigen::Vector2d>& points) {
  std::vector<double> x, y;
  for (const Eigen::Vector2d& p : points) x.push_back(p.x()), y.push_back(p.y());
  return {median(x), median(y)};
}

double median_distance(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& from) {
  std::vector<double> d;
  for (const Eigen::Vector2d& p : points) d.push_back((p - from).norm());
  return median(d);
}

class Matcher {
 public:
  Matcher(const Markers& layout, const std::vector<Eigen::Vector2d>& detections, double gate,
          const std::string& what)
      : layout_(layout.positions), detections_(detections) {
    const int n = layout.size();
    gate_.assign(std::size_t(n), std::numeric_limits<double>::infinity());
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        if (i == j) continue;
        const double d = (layout_.row(i) - layout_.row(j)).norm();
        if (!(d > 0))
          throw_bad_input(fmt::format("{}: the markers '{}' and '{}' are at the same place", what,
                                      layout.names[std::size_t(i)], layout.names[std::size_t(j)]));
        gate_[std::size_t(i)] = std::min(gate_[std::size_t(i)], gate * d);
      }
  }

  Matches match(const SimilarityTransform& t) const {
    const Eigen::MatrixXd placed = t.apply(layout_);
    Matches m;
    m.detection.assign(std::size_t(placed.rows()), -1);
    for (Eigen::Index i = 0; i < placed.rows(); ++i) {
      const Eigen::Vector2d p = placed.row(i).transpose();
      double best = gate_[std::size_t(i)] * t.scale;
      best *= best;
      for (std::size_t j = 0; j < detections_.size(); ++j) {
        const double d = (detections_[j] - p).squaredNorm();
        if (d < best) best = d, m.detection[std::size_t(i)] = int(j);
      }
      if (m.detection[std::size_t(i)] >= 0) ++m.count, m.squared_residual += best;
    }
    return m;
  }

  /// Iterative closest points from `t`: refits until the matches stop changing.
  std::pair<SimilarityTransform, Matches> refine(SimilarityTransform t, int iterations) const {
    Matches m = match(t);
    for (int round = 0; round < iterations && m.count >= 3; ++round) {
      Eigen::MatrixXd from(m.count, 2), to(m.count, 2);
      int k = 0;
      for (std::size_t i = 0; i < m.detection.size(); ++i) {
        if (m.detection[i] < 0) continue;
        from.row(k) = layout_.row(Eigen::Index(i));
        to.row(k++) = detections_[std::size_t(m.detection[i])].transpose();
      }
      SimilarityTransform next;
      try {
        next = fit_similarity(from, to, true, "marker naming");
      } catch (const Error&) {
        break;  // collinear or mirrored matches fix no transform; keep the last one
      }
      Matches again = match(next);
      const bool settled = again.detection == m.detection;
      t = std::move(next);
      m = std::move(again);
      if (settled) break;
    }
    return {std::move(t), std::move(m)};
  }

 private:
  const Eigen::MatrixXd& layout_;
  const std::vector<Eigen::Vector2d>& detections_;
  std::vector<double> gate_;  ///< per layout marker, layout units
};

void check_options(const MarkerNamingOptions& o, const std::string& what) {
  if (!(o.gate > 0 && o.gate <= 0.5))
    throw_bad_input(fmt::format("{}: the naming gate must be in (0, 0.5], got {}", what, o.gate));
  if (!(o.max_rotation_deg >= 0) || !(o.rotation_step_deg > 0) || o.iterations < 1)
    throw_bad_input(fmt::format(
        "{}: the rotation search needs max ≥ 0 and step > 0 degrees and at least 1 iteration, "
        "got {}, {} and {}",
        what, o.max_rotation_deg, o.rotation_step_deg, o.iterations));
}

SimilarityTransform identity() {
  return {Eigen::MatrixXd::Identity(2, 2), Eigen::VectorXd::Zero(2), 1.0};
}

}  // namespace

NamedMarkers name_markers(const Markers& layout, const std::vector<Eigen::Vector2d>& detections,
                          const MarkerNamingOptions& options, const std::string& what) {
  check_options(options, what);
  if (layout.dimensions() != 2)
    throw_bad_input(fmt::format("{}: a layout holds 2D markers (name,x,y), not {}D", what,
                                layout.dimensions()));
  if (layout.size() < 3)
    throw_bad_input(
        fmt::format("{}: a layout needs at least 3 markers, got {}", what, layout.size()));
  const Matcher matcher(layout, detections, options.gate, what);

  std::vector<SimilarityTransform> starts;
  if (options.track || detections.empty()) {
    starts.push_back(identity());
  } else {
    std::vector<Eigen::Vector2d> points;
    for (Eigen::Index i = 0; i < layout.positions.rows(); ++i)
      points.emplace_back(layout.positions.row(i).transpose());
    const Eigen::Vector2d from = median_point(points), to = median_point(detections);
    const double spread_from = median_distance(points, from);
    const double spread_to = median_distance(detections, to);
    const double scale = spread_to > 0 ? spread_to / spread_from : 1.0;
    const int steps = int(std::floor(options.max_rotation_deg / options.rotation_step_deg + 1e-9));
    for (int k = 0; k <= 2 * steps; ++k) {
      // 0, +step, −step, +2 step, ...: ties go to the smaller rotation.
      const double degrees = ((k + 1) / 2) * (k % 2 ? 1 : -1) * options.rotation_step_deg;
      const double a = degrees * std::numbers::pi / 180;
      Eigen::Matrix2d rotation;
      rotation << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
      const Eigen::Vector2d translation = to - scale * (rotation * from);
      starts.push_back({rotation, translation, scale});
    }
  }

  SimilarityTransform best_transform;
  Matches best;
  best.count = -1;
  for (const SimilarityTransform& start : starts) {
    auto [t, m] = matcher.refine(start, options.iterations);
    if (m.count > best.count ||
        (m.count == best.count && m.squared_residual < best.squared_residual)) {
      best_transform = std::move(t);
      best = std::move(m);
    }
  }

  NamedMarkers result;
  result.transform = best_transform;
  result.extra = int(detections.size()) - best.count;
  result.rms_residual = best.count > 0 ? std::sqrt(best.squared_residual / best.count) : 0.0;
  result.named.positions.resize(best.count, 2);
  result.tracked.names = layout.names;
  result.tracked.positions = best_transform.apply(layout.positions);
  for (std::size_t i = 0; i < best.detection.size(); ++i) {
    const int j = best.detection[i];
    if (j < 0) {
      result.unmatched.push_back(layout.names[i]);
      continue;
    }
    result.named.positions.row(result.named.size()) = detections[std::size_t(j)].transpose();
    result.named.names.push_back(layout.names[i]);
    result.tracked.positions.row(Eigen::Index(i)) = detections[std::size_t(j)].transpose();
  }
  return result;
}

}  // namespace crease
