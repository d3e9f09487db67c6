// SPDX-License-Identifier: Apache-2.0
// Leave-one-out table of the expression space on the synthetic face
// (tests/synthetic_expressions.h): each example's detail synthesized from the others through its
// markers, against the zero-detail and nearest-example baselines. Errors: mean |ΔD| (RGB length)
// over the valid pixels.
//   bench_leave_one_out [EXAMPLES [SIZE [SEED [MARKER_NOISE [DETAIL_EXPONENT]]]]]
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "evaluation/leave_one_out.h"
#include "tests/synthetic_expressions.h"

int main(int argc, char** argv) {
  crease::test::SyntheticExpressionOptions options;
  if (argc > 1) options.examples = std::atoi(argv[1]);
  if (argc > 2) options.size = std::atoi(argv[2]);
  if (argc > 3) options.seed = std::uint32_t(std::atoi(argv[3]));
  if (argc > 4) options.marker_noise = std::atof(argv[4]);
  if (argc > 5) options.detail_exponent = std::atof(argv[5]);
  const crease::test::SyntheticExpressionSet set =
      crease::test::make_synthetic_expressions(options);
  const std::vector<crease::ConstImageView> views(set.details.begin(), set.details.end());
  const crease::LeaveOneOutReport r = crease::leave_one_out(set.space, views, set.region);

  std::printf(
      "leave-one-out: %d examples + neutral, %dx%d maps, %lld pixels compared, seed %u, "
      "marker noise %g, wrinkle depth z^%g\n",
      options.examples, options.size, options.size, static_cast<long long>(r.pixels), options.seed,
      options.marker_noise, options.detail_exponent);
  std::printf("%-14s %-18s %10s %10s %10s %10s  %s\n", "example", "latent z", "zero", "nearest",
              "expr.space", "ratio", "marker residual");
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const crease::LeaveOneOutRow& row = r.rows[i];
    const Eigen::Vector3d& z = set.latent[i];
    std::printf("%-14s %5.2f %5.2f %5.2f   %10.5f %10.5f %10.5f %10.3f  %.4f\n",
                set.space.names[i].c_str(), z[0], z[1], z[2], row.zero_detail, row.nearest_example,
                row.expression_space, row.expression_space / row.nearest_example,
                row.marker_residual);
  }
  std::printf("%-14s %-18s %10.5f %10.5f %10.5f %10.3f\n", "mean", "", r.mean_zero_detail,
              r.mean_nearest_example, r.mean_expression_space,
              r.mean_expression_space / r.mean_nearest_example);
  return 0;
}
