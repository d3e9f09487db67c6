// SPDX-License-Identifier: Apache-2.0
// One expression-space QP solve: 30 examples of 60 3D markers (180 coordinates), the solver built
// once per example set and reused across frames. Goal: median ≤ 10 µs.
// Targets: a new frame near a mix of a few examples (the usual case), a mix of all 30 (the
// densest support), and an expression outside the examples' hull (projection).
#include <random>
#include <vector>

#include <Eigen/Core>
#include <benchmark/benchmark.h>

#include "nodes/expression/simplex_qp.h"

namespace {

constexpr int kExamples = 30, kMarkers = 60, kTargets = 64;

struct Problem {
  Eigen::MatrixXd examples;
  std::vector<Eigen::VectorXd> targets;
};

// Examples: a neutral face (positions ~10 units across) plus each example's own displacement of
// ~0.5 units per coordinate. Targets by `kind`: 0 near a mix of 3 examples, 1 a mix of all, 2 a
// fresh displacement (outside the hull).
Problem make_problem(int kind) {
  std::mt19937 rng(2024);
  std::normal_distribution<double> n(0, 1);
  std::exponential_distribution<double> e(1);
  std::uniform_int_distribution<int> pick(0, kExamples - 1);
  auto random = [&](Eigen::Index rows, double s) {
    Eigen::VectorXd v(rows);
    for (auto& x : v) x = s * n(rng);
    return v;
  };
  const Eigen::VectorXd neutral = random(3 * kMarkers, 10);
  Problem p;
  p.examples.resize(3 * kMarkers, kExamples);
  for (int i = 0; i < kExamples; ++i) p.examples.col(i) = neutral + random(3 * kMarkers, 0.5);
  for (int t = 0; t < kTargets; ++t) {
    Eigen::VectorXd c = Eigen::VectorXd::Zero(kExamples);
    if (kind == 0)
      for (int k = 0; k < 3; ++k) c[pick(rng)] += e(rng);
    else
      for (auto& x : c) x = e(rng);
    c /= c.sum();
    Eigen::VectorXd g = p.examples * c;
    if (kind == 0) g += random(3 * kMarkers, 0.02);
    if (kind == 2) g = neutral + random(3 * kMarkers, 0.5);
    p.targets.push_back(g);
  }
  return p;
}

void BM_SimplexQpSolve(benchmark::State& state) {
  const Problem p = make_problem(int(state.range(0)));
  const crease::SimplexLeastSquares solver(p.examples);
  std::size_t t = 0;
  double iterations = 0, support = 0, solves = 0;
  for (auto _ : state) {
    const crease::SimplexLeastSquaresResult r = solver.solve(p.targets[t]);
    benchmark::DoNotOptimize(r.weights.data());
    iterations += r.iterations;
    support += double((r.weights.array() > 0).count());
    solves += 1;
    t = (t + 1) % p.targets.size();
  }
  state.counters["iterations"] = iterations / solves;
  state.counters["support"] = support / solves;
}
BENCHMARK(BM_SimplexQpSolve)
    ->ArgName("target")  // 0 near a few examples, 1 mix of all 30, 2 outside the hull
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true);

void BM_SimplexQpSetup(benchmark::State& state) {
  const Problem p = make_problem(0);
  for (auto _ : state) {
    crease::SimplexLeastSquares solver(p.examples);
    benchmark::DoNotOptimize(&solver);
  }
}
BENCHMARK(BM_SimplexQpSetup)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
