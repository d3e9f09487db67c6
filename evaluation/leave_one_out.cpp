// SPDX-License-Identifier: Apache-2.0
#include "evaluation/leave_one_out.h"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "nodes/error.h"
#include "nodes/image/image.h"
#include "nodes/image/parallel.h"

namespace crease {

namespace {

// dst.rgb = Σ_j w_j maps_j.rgb over `region`, skipping zero weights. A stand-in for the image
// side's blend operation, kept this small so that it can be replaced by it.
void weighted_sum(const ImageView& dst, const std::vector<ConstImageView>& maps,
                  const Eigen::VectorXd& w, const Rect& region) {
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        double sum[3] = {0, 0, 0};
        for (std::size_t j = 0; j < maps.size(); ++j) {
          if (w[Eigen::Index(j)] == 0) continue;
          const float* p = maps[j].pixel(x, y);
          for (int c = 0; c < 3; ++c) sum[c] += w[Eigen::Index(j)] * p[c];
        }
        float* d = dst.pixel(x, y);
        for (int c = 0; c < 3; ++c) d[c] = float(sum[c]);
      }
  });
}

// Mean over the pixels flagged in `valid` (row-major over `region`) of |a.rgb − b.rgb|.
double mean_difference(const ConstImageView& a, const ConstImageView& b,
                       const std::vector<char>& valid, std::int64_t count, const Rect& region) {
  std::vector<double> rows(std::size_t(region.height()), 0.0);
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      double sum = 0;
      const char* v = &valid[std::size_t(y - region.y0) * std::size_t(region.width())];
      for (int x = region.x0; x < region.x1; ++x) {
        if (!v[x - region.x0]) continue;
        const float* p = a.pixel(x, y);
        const float* q = b.pixel(x, y);
        double s = 0;
        for (int c = 0; c < 3; ++c) s += (double(p[c]) - q[c]) * (double(p[c]) - q[c]);
        sum += std::sqrt(s);
      }
      rows[std::size_t(y - region.y0)] = sum;
    }
  });
  double total = 0;
  for (double r : rows) total += r;
  return count > 0 ? total / double(count) : 0.0;
}

}  // namespace

LeaveOneOutReport leave_one_out(const ExpressionMarkerSpace& space,
                                const std::vector<ConstImageView>& details, const Rect& region) {
  const std::size_t m = space.examples.size();
  if (m < 2) throw_bad_input("leave-one-out: needs at least two examples");
  if (details.size() != m)
    throw_bad_input(
        fmt::format("leave-one-out: {} examples but {} difference maps", m, details.size()));
  if (!space.regions.empty())
    throw_bad_input("leave-one-out: evaluates one region of all markers; regions need masks");
  for (const ConstImageView& d : details) {
    require_covers(d, region, "leave_one_out", "difference map");
    if (d.channels() < 3) throw_bad_input("leave-one-out: difference maps need RGB channels");
  }

  // The pixels every map holds as valid.
  std::vector<char> valid(std::size_t(region.area()), 1);
  parallel_rows(region, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y)
      for (int x = region.x0; x < region.x1; ++x) {
        char& v = valid[std::size_t(y - region.y0) * std::size_t(region.width()) +
                        std::size_t(x - region.x0)];
        for (const ConstImageView& d : details)
          if (d.channels() >= 4 && !(d.pixel(x, y)[3] > 0.5f)) v = 0;
      }
  });
  LeaveOneOutReport report;
  for (char v : valid) report.pixels += v;

  // Every example's stabilized coordinates, once.
  const ExpressionSolver all(space);
  Eigen::MatrixXd coordinates;
  for (std::size_t i = 0; i < m; ++i) {
    const Eigen::VectorXd g =
        all.targets(space.examples[i], fmt::format("example {}", i + 1)).regions[0];
    if (i == 0) coordinates.resize(g.size(), Eigen::Index(m));
    coordinates.col(Eigen::Index(i)) = g;
  }

  Image synthesized(region, 3), zero(region, 3, 0.0f);
  for (std::size_t i = 0; i < m; ++i) {
    const Eigen::Index left_out = Eigen::Index(i);
    Eigen::MatrixXd others(coordinates.rows(), Eigen::Index(m - 1));
    std::vector<ConstImageView> other_maps;
    for (Eigen::Index j = 0, k = 0; j < Eigen::Index(m); ++j)
      if (j != left_out) {
        others.col(k++) = coordinates.col(j);
        other_maps.push_back(details[std::size_t(j)]);
      }
    const SimplexLeastSquaresResult fit =
        SimplexLeastSquares(std::move(others)).solve(coordinates.col(left_out));

    LeaveOneOutRow row;
    row.weights = Eigen::VectorXd::Zero(Eigen::Index(m));
    for (Eigen::Index j = 0, k = 0; j < Eigen::Index(m); ++j)
      if (j != left_out) row.weights[j] = fit.weights[k++];
    row.marker_residual = fit.residual;
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < Eigen::Index(m); ++j) {
      const double d = (coordinates.col(j) - coordinates.col(left_out)).squaredNorm();
      if (j != left_out && d < best) best = d, row.nearest = int(j);
    }

    weighted_sum(synthesized, other_maps, fit.weights, region);
    const ConstImageView truth = details[i];
    row.expression_space = mean_difference(synthesized, truth, valid, report.pixels, region);
    row.nearest_example =
        mean_difference(details[std::size_t(row.nearest)], truth, valid, report.pixels, region);
    row.zero_detail = mean_difference(zero, truth, valid, report.pixels, region);
    report.mean_expression_space += row.expression_space / double(m);
    report.mean_nearest_example += row.nearest_example / double(m);
    report.mean_zero_detail += row.zero_detail / double(m);
    report.rows.push_back(std::move(row));
  }
  return report;
}

}  // namespace crease
