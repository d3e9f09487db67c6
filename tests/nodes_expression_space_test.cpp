// SPDX-License-Identifier: Apache-2.0
// The expression space's maths: stabilization, the simplex-constrained least squares (checked by
// its KKT conditions and against enumeration of supports), temporal filtering, regions and the
// leave-one-out evaluation.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "evaluation/leave_one_out.h"
#include "nodes/capture/rigid_alignment.h"
#include "nodes/error.h"
#include "nodes/expression/expression_weights.h"
#include "nodes/expression/simplex_qp.h"
#include "nodes/expression/weight_sequence.h"
#include "tests/expect_error.h"
#include "tests/synthetic_expressions.h"

namespace crease {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

using test::error_kind_of;

template <class F>
std::string error_message(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

double objective(const MatrixXd& a, const VectorXd& g, const VectorXd& c, double lambda = 0,
                 const VectorXd& previous = {}) {
  double f = (g - a * c).squaredNorm();
  if (lambda > 0) f += lambda * (c - previous).squaredNorm();
  return f;
}

// The independent method: every support S, the least squares on its affine hull by the
// parametrisation c_S = e_k + Σ y_i (e_i − e_k) solved with a complete orthogonal decomposition
// (minimum-norm, so affinely dependent supports are fine), the best feasible one kept. The
// optimum has an affinely independent support (Carathéodory), whose solution is unique, so the
// best value over all supports is the minimum.
VectorXd enumerate_supports(const MatrixXd& a, const VectorXd& g) {
  const int m = int(a.cols());
  double best = std::numeric_limits<double>::infinity();
  VectorXd best_c;
  for (unsigned mask = 1; mask < (1u << m); ++mask) {
    std::vector<int> s;
    for (int i = 0; i < m; ++i)
      if (mask & (1u << i)) s.push_back(i);
    const int k = s[0];
    VectorXd c = VectorXd::Zero(m);
    c[k] = 1;
    if (s.size() > 1) {
      MatrixXd b(a.rows(), Eigen::Index(s.size() - 1));
      for (std::size_t i = 1; i < s.size(); ++i)
        b.col(Eigen::Index(i - 1)) = a.col(s[i]) - a.col(k);
      const VectorXd y = b.completeOrthogonalDecomposition().solve(g - a.col(k));
      for (std::size_t i = 1; i < s.size(); ++i) {
        c[s[i]] = y[Eigen::Index(i - 1)];
        c[k] -= y[Eigen::Index(i - 1)];
      }
    }
    if (c.minCoeff() < -1e-12) continue;
    const double f = objective(a, g, c);
    if (f < best) best = f, best_c = c;
  }
  return best_c;
}

// The temporal problem as a plain one: |G − Ac|² + λ|c − p|² = |[G; √λ p] − [A; √λ I] c|².
void augment(MatrixXd& a, VectorXd& g, double lambda, const VectorXd& previous) {
  const Eigen::Index rows = a.rows(), m = a.cols();
  a.conservativeResize(rows + m, Eigen::NoChange);
  a.bottomRows(m) = std::sqrt(lambda) * MatrixXd::Identity(m, m);
  g.conservativeResize(rows + m);
  g.tail(m) = std::sqrt(lambda) * previous;
}

// Feasibility, and the KKT conditions recomputed here from A, G, c and the reported μ:
// ν = Aᵀ(Ac − G) + λ(c − p) + μ1 must be ≥ 0, vanish on the support, and match the report.
void expect_kkt(const MatrixXd& a, const VectorXd& g, const SimplexLeastSquaresResult& r,
                double lambda = 0, const VectorXd& previous = {}) {
  const VectorXd& c = r.weights;
  ASSERT_EQ(c.size(), a.cols());
  EXPECT_TRUE(r.converged);
  EXPECT_GE(c.minCoeff(), 0.0);
  EXPECT_NEAR(c.sum(), 1.0, 1e-12);
  VectorXd nu = a.transpose() * (a * c - g) + VectorXd::Constant(c.size(), r.sum_multiplier);
  if (lambda > 0) nu += lambda * (c - previous);
  const double column = a.colwise().norm().maxCoeff();
  const double scale = column * (column + g.norm()) + lambda + 1e-300;
  const double tol = 1e-8 * scale;
  EXPECT_GE(nu.minCoeff(), -tol);
  for (Eigen::Index i = 0; i < c.size(); ++i) EXPECT_LE(std::abs(nu[i] * c[i]), tol) << i;
  EXPECT_LE((nu - r.bound_multipliers).lpNorm<Eigen::Infinity>(), tol);
  EXPECT_NEAR(r.residual, (g - a * c).norm(), 1e-9 * (1 + g.norm()));
  EXPECT_NEAR(r.cost, objective(a, g, c, lambda, previous), 1e-9 * (1 + g.squaredNorm()));
}

VectorXd random_simplex(std::mt19937& rng, int m, int support) {
  std::exponential_distribution<double> e(1.0);
  std::vector<int> order(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) order[std::size_t(i)] = i;
  std::shuffle(order.begin(), order.end(), rng);
  VectorXd c = VectorXd::Zero(m);
  for (int i = 0; i < support; ++i) c[order[std::size_t(i)]] = e(rng) + 0.05;
  return c / c.sum();
}

MatrixXd random_matrix(std::mt19937& rng, Eigen::Index rows, Eigen::Index cols) {
  std::normal_distribution<double> n(0, 1);
  MatrixXd a(rows, cols);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = n(rng);
  return a;
}

TEST(SimplexQp, SatisfiesKktOnRandomProblems) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> examples(1, 40), coordinates(2, 60), pick(0, 3);
  std::normal_distribution<double> n(0, 1);
  for (int trial = 0; trial < 300; ++trial) {
    const int m = examples(rng), d = coordinates(rng);
    MatrixXd a = random_matrix(rng, d, m);
    a.array() += 50.0;  // absolute positions far from the origin, as markers are
    VectorXd g;
    switch (pick(rng)) {
      case 0:
        g = a * random_simplex(rng, m, m);
        break;  // inside
      case 1:
        g = a * random_simplex(rng, m, 1 + m / 3) + 3 * random_matrix(rng, d, 1);
        break;
      case 2:
        g = VectorXd::Constant(d, 50.0) + 10 * random_matrix(rng, d, 1);
        break;  // outside
      default:
        g = a.col(0) + 0.1 * random_matrix(rng, d, 1);
        break;  // near one
    }
    const SimplexLeastSquares solver(a);
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_kkt(a, g, solver.solve(g));
    TemporalOptions temporal{std::exp(n(rng)), random_simplex(rng, m, 1 + m / 2)};
    expect_kkt(a, g, solver.solve(g, &temporal), temporal.lambda, temporal.previous);
  }
}

TEST(SimplexQp, AgreesWithEnumerationOfSupports) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> examples(1, 7), coordinates(1, 8);
  for (int trial = 0; trial < 400; ++trial) {
    const int m = examples(rng), d = coordinates(rng);
    const MatrixXd a = random_matrix(rng, d, m);
    const VectorXd g = a * random_simplex(rng, m, m) + 0.7 * random_matrix(rng, d, 1);
    const SimplexLeastSquaresResult r = SimplexLeastSquares(a).solve(g);
    const VectorXd best = enumerate_supports(a, g);
    SCOPED_TRACE("trial " + std::to_string(trial));
    EXPECT_NEAR(r.cost, objective(a, g, best), 1e-10 * (1 + objective(a, g, best)));
    // In general position (no more examples than coordinates + 1) the minimiser is unique.
    if (m <= d + 1) {
      EXPECT_LE((r.weights - best).lpNorm<Eigen::Infinity>(), 1e-8);
    }
  }
}

TEST(SimplexQp, TemporalTermAgreesWithAugmentedEnumeration) {
  std::mt19937 rng(13);
  std::uniform_int_distribution<int> examples(2, 7), coordinates(1, 6);
  std::uniform_real_distribution<double> log_lambda(-3, 3);
  for (int trial = 0; trial < 200; ++trial) {
    const int m = examples(rng), d = coordinates(rng);
    MatrixXd a = random_matrix(rng, d, m);
    VectorXd g = a * random_simplex(rng, m, m) + 0.5 * random_matrix(rng, d, 1);
    const TemporalOptions temporal{std::pow(10.0, log_lambda(rng)), random_simplex(rng, m, 2)};
    const SimplexLeastSquaresResult r = SimplexLeastSquares(a).solve(g, &temporal);
    augment(a, g, temporal.lambda, temporal.previous);
    const VectorXd best = enumerate_supports(a, g);  // λ > 0: strictly convex, unique
    SCOPED_TRACE("trial " + std::to_string(trial));
    EXPECT_LE((r.weights - best).lpNorm<Eigen::Infinity>(), 1e-8);
  }
}

TEST(SimplexQp, LargeLambdaKeepsThePreviousWeights) {
  std::mt19937 rng(17);
  const MatrixXd a = random_matrix(rng, 12, 6);
  const VectorXd g = 3 * random_matrix(rng, 12, 1);
  const TemporalOptions temporal{1e9, random_simplex(rng, 6, 3)};
  const SimplexLeastSquaresResult r = SimplexLeastSquares(a).solve(g, &temporal);
  EXPECT_LE((r.weights - temporal.previous).lpNorm<Eigen::Infinity>(), 1e-6);
}

TEST(SimplexQp, RecoversTargetsInsideTheHullExactly) {
  std::mt19937 rng(19);
  const MatrixXd a = random_matrix(rng, 180, 30).array() + 200.0;  // 60 markers, 30 examples
  const SimplexLeastSquares solver(a);
  for (int support : {1, 2, 5, 12, 30}) {
    const VectorXd c = random_simplex(rng, 30, support);
    const SimplexLeastSquaresResult r = solver.solve(a * c);
    SCOPED_TRACE("support " + std::to_string(support));
    EXPECT_LE((r.weights - c).lpNorm<Eigen::Infinity>(), 1e-10);
    EXPECT_LE(r.residual, 1e-9);
    expect_kkt(a, a * c, r);
  }
}

TEST(SimplexQp, ProjectsOntoTheNearestEdgeOrVertexOfATriangle) {
  MatrixXd a(2, 3);
  a << 0, 4, 0,  // vertices (0, 0), (4, 0), (0, 3)
      0, 0, 3;
  const SimplexLeastSquares solver(a);
  struct Case {
    Eigen::Vector2d target;
    Eigen::Vector3d weights;
    double distance;
  };
  const Case cases[] = {
      {{2, -1}, {0.5, 0.5, 0}, 1.0},         // below the bottom edge: its foot (2, 0)
      {{5, -1}, {0, 1, 0}, std::sqrt(2.0)},  // beyond the vertex (4, 0)
      {{3, 3}, {0, 0.48, 0.52}, 1.8},        // off the edge 3x + 4y = 12: foot (1.92, 1.56)
      {{-1, 1.5}, {0.5, 0, 0.5}, 1.0},       // left of the left edge
      {{1, 1}, {1 - 0.25 - 1 / 3.0, 0.25, 1 / 3.0}, 0},  // inside
  };
  for (const Case& k : cases) {
    const SimplexLeastSquaresResult r = solver.solve(k.target);
    EXPECT_LE((r.weights - VectorXd(k.weights)).lpNorm<Eigen::Infinity>(), 1e-12)
        << k.target.transpose();
    EXPECT_NEAR(r.residual, k.distance, 1e-12);
  }
  // The same triangle in 3D, the target lifted 2 off its plane: the distance grows accordingly.
  MatrixXd a3(3, 3);
  a3 << a, Eigen::RowVector3d::Constant(5.0);
  const SimplexLeastSquaresResult r = SimplexLeastSquares(a3).solve(Eigen::Vector3d(3, 3, 7));
  EXPECT_LE((r.weights - Eigen::Vector3d(0, 0.48, 0.52)).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_NEAR(r.residual, std::sqrt(1.8 * 1.8 + 4), 1e-12);
}

TEST(SimplexQp, HandlesDuplicateAndAffinelyDependentExamples) {
  std::mt19937 rng(23);
  for (int trial = 0; trial < 100; ++trial) {
    // 3 independent examples in 5 coordinates, then duplicates, midpoints and points on lines
    // through them: a rank-deficient Gram matrix and non-unique weights.
    const MatrixXd base = random_matrix(rng, 5, 3);
    MatrixXd a(5, 7);
    a.leftCols(3) = base;
    a.col(3) = base.col(1);                                    // duplicate
    a.col(4) = 0.5 * (base.col(0) + base.col(2));              // midpoint
    a.col(5) = 2.0 * base.col(1) - base.col(0);                // on a line, outside the segment
    a.col(6) = (base.col(0) + base.col(1) + base.col(2)) / 3;  // centroid
    const VectorXd g = a * random_simplex(rng, 7, 3) + 0.8 * random_matrix(rng, 5, 1);
    const SimplexLeastSquaresResult r = SimplexLeastSquares(a).solve(g);
    const VectorXd best = enumerate_supports(a, g);
    SCOPED_TRACE("trial " + std::to_string(trial));
    EXPECT_NEAR(r.cost, objective(a, g, best), 1e-10 * (1 + objective(a, g, best)));
    expect_kkt(a, g, r);
  }
  // More examples than coordinates + 1: 50 points in the plane.
  const MatrixXd plane = random_matrix(rng, 2, 50);
  const VectorXd g = Eigen::Vector2d(4, -3);
  const SimplexLeastSquaresResult r = SimplexLeastSquares(plane).solve(g);
  expect_kkt(plane, g, r);
  // All examples identical: any weights fit equally; the residual is the distance to the point.
  const MatrixXd same = Eigen::Vector3d(1, 2, 3).replicate(1, 4);
  const SimplexLeastSquaresResult s = SimplexLeastSquares(same).solve(Eigen::Vector3d(1, 2, 5));
  EXPECT_NEAR(s.residual, 2.0, 1e-12);
  expect_kkt(same, Eigen::Vector3d(1, 2, 5), s);
}

TEST(SimplexQp, OneExampleTakesTheWholeWeight) {
  const MatrixXd a = Eigen::Vector3d(1, -2, 0.5);
  const Eigen::Vector3d g(4, 2, 0.5);
  const SimplexLeastSquaresResult r = SimplexLeastSquares(a).solve(g);
  ASSERT_EQ(r.weights.size(), 1);
  EXPECT_EQ(r.weights[0], 1.0);
  EXPECT_NEAR(r.residual, 5.0, 1e-12);
  expect_kkt(a, g, r);
}

TEST(SimplexQp, RejectsNonFiniteAndMismatchedInput) {
  MatrixXd a = MatrixXd::Ones(6, 3);
  a(4, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_kind_of([&] { SimplexLeastSquares{a}; }), ErrorKind::BadInput);
  a(4, 1) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(error_kind_of([&] { SimplexLeastSquares{a}; }), ErrorKind::BadInput);
  EXPECT_EQ(error_kind_of([&] { SimplexLeastSquares{MatrixXd(6, 0)}; }), ErrorKind::BadInput);

  const SimplexLeastSquares solver(MatrixXd::Identity(6, 3));
  VectorXd g = VectorXd::Zero(6);
  g[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_kind_of([&] { solver.solve(g); }), ErrorKind::BadInput);
  EXPECT_EQ(error_kind_of([&] { solver.solve(VectorXd::Zero(5)); }), ErrorKind::BadInput);
  TemporalOptions temporal{-1, Eigen::Vector3d(1, 0, 0)};
  EXPECT_EQ(error_kind_of([&] { solver.solve(VectorXd::Zero(6), &temporal); }),
            ErrorKind::BadInput);
  temporal = {1, Eigen::Vector2d(1, 0)};
  EXPECT_EQ(error_kind_of([&] { solver.solve(VectorXd::Zero(6), &temporal); }),
            ErrorKind::BadInput);
}

// --- stabilization -------------------------------------------------------------------------

Markers random_markers(std::mt19937& rng, int n, int d) {
  Markers m;
  for (int i = 0; i < n; ++i) m.names.push_back(fmt::format("m{}", i));
  m.positions = 5 * random_matrix(rng, n, d);
  return m;
}

TEST(RigidAlignment, RecoversAKnownRotationTranslationAndScale) {
  std::mt19937 rng(29);
  for (bool similarity : {false, true}) {
    const MatrixXd from = 5 * random_matrix(rng, 8, 3);
    const Eigen::Matrix3d rotation =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
    const Eigen::Vector3d translation(3, -1, 20);
    const double scale = similarity ? 1.3 : 1.0;
    const MatrixXd to =
        ((scale * from * rotation.transpose()).rowwise() + translation.transpose()).eval();
    const SimilarityTransform t = fit_similarity(from, to, similarity, "test");
    EXPECT_LE((t.rotation - rotation).norm(), 1e-12);
    EXPECT_LE((t.translation - translation).norm(), 1e-12);
    EXPECT_NEAR(t.scale, scale, 1e-12);
    EXPECT_LE((t.apply(from) - to).norm(), 1e-11);
  }
  // 2D (image markers): a rotation by 30° and a shift.
  const MatrixXd from = 10 * random_matrix(rng, 5, 2);
  const Eigen::Matrix2d rotation = Eigen::Rotation2Dd(0.5236).toRotationMatrix();
  const MatrixXd to = ((from * rotation.transpose()).rowwise() + Eigen::RowVector2d(4, 7)).eval();
  const SimilarityTransform t = fit_similarity(from, to, false, "test");
  EXPECT_LE((t.rotation - rotation).norm(), 1e-12);
  EXPECT_LE((t.translation - Eigen::Vector2d(4, 7)).norm(), 1e-12);
}

TEST(RigidAlignment, AgreesWithEigensUmeyamaAndNeverReflects) {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 50; ++trial) {
    const MatrixXd from = random_matrix(rng, 7, 3);
    MatrixXd to = from + 0.3 * random_matrix(rng, 7, 3);
    if (trial % 2) to.col(0) *= -1;  // a mirror image: the best orthogonal map is a reflection
    for (bool similarity : {false, true}) {
      const SimilarityTransform t = fit_similarity(from, to, similarity, "test");
      const Eigen::MatrixXd reference =
          Eigen::umeyama(from.transpose(), to.transpose(), similarity);
      EXPECT_NEAR(t.rotation.determinant(), 1.0, 1e-12);
      EXPECT_LE((t.scale * t.rotation - reference.topLeftCorner(3, 3)).norm(), 1e-10);
      EXPECT_LE((t.translation - reference.topRightCorner(3, 1)).norm(), 1e-10);
    }
  }
}

TEST(RigidAlignment, RejectsRigidMarkersThatCannotFixARotation) {
  std::mt19937 rng(37);
  const MatrixXd two = random_matrix(rng, 2, 3);
  EXPECT_EQ(error_kind_of([&] { fit_similarity(two, two, false, "t"); }), ErrorKind::BadInput);
  MatrixXd line(4, 3);
  line << 0, 0, 0, 1, 2, 3, 2, 4, 6, -1, -2, -3;
  EXPECT_EQ(error_kind_of([&] { fit_similarity(line, line, false, "t"); }), ErrorKind::BadInput);
  MatrixXd bad = random_matrix(rng, 4, 3);
  bad(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_kind_of([&] { fit_similarity(bad, bad, false, "t"); }), ErrorKind::BadInput);

  const Markers neutral = random_markers(rng, 6, 3);
  Markers frame = neutral;
  frame.names[1] = "renamed";
  const std::string message = error_message([&] {
    stabilize(frame, neutral, {"m0", "m1", "m2", "zz"}, false, "f.csv");
  });
  EXPECT_NE(message.find("f.csv"), std::string::npos) << message;
  EXPECT_NE(message.find("m1, zz"), std::string::npos) << message;
}

TEST(RigidAlignment, StabilizeMovesTheWholeSetAndReportsTheRigidResidual) {
  const Markers neutral = test::synthetic_markers(
      Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  const Eigen::Vector3d z(0.4, 0.7, 0.2);
  const Markers still =
      test::synthetic_markers(z, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  test::random_head_pose(5, 2.0, rotation, translation);
  const Markers moved = test::synthetic_markers(z, rotation, translation);
  const std::vector<std::string> rigid = {"forehead_l",  "forehead_c", "forehead_r",
                                          "nose_bridge", "ear_l",      "ear_r"};
  const Stabilized s = stabilize(moved, neutral, rigid, false, "frame");
  EXPECT_EQ(s.markers.names, moved.names);
  EXPECT_LE((s.markers.positions - still.positions).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE(s.rms_residual, 1e-12);
  Markers nudged = moved;
  nudged.positions(3, 0) += 0.6;  // the nose bridge slides: not rigid any more
  EXPECT_GT(stabilize(nudged, neutral, rigid, false, "frame").rms_residual, 0.05);
}

// --- the expression space ------------------------------------------------------------------

TEST(ExpressionSolver, StabilizationRemovesHeadMotionBeforeTheSolve) {
  // The neutral and three pure expressions, each captured with its own head pose: affinely
  // independent, so a frame mixing them has unique weights.
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  ExpressionMarkerSpace space;
  space.neutral =
      test::synthetic_markers(Eigen::Vector3d::Zero(), identity, Eigen::Vector3d::Zero());
  space.rigid = {"forehead_l", "forehead_c", "forehead_r", "nose_bridge", "ear_l", "ear_r"};
  const Eigen::Vector3d latent[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int i = 0; i < 4; ++i) {
    Eigen::Matrix3d r;
    Eigen::Vector3d t;
    test::random_head_pose(std::uint32_t(100 + i), 1.5, r, t);
    space.examples.push_back(test::synthetic_markers(latent[i], r, t));
  }
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  test::random_head_pose(200, 1.5, r, t);
  const Markers frame = test::synthetic_markers({0.3, 0.2, 0.1}, r, t);
  const Eigen::Vector4d truth(0.4, 0.3, 0.2, 0.1);

  const ExpressionWeights with = ExpressionSolver(space).solve(frame, "frame");
  EXPECT_LE((with.regions[0].weights - truth).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_LE(with.regions[0].residual, 1e-9);
  EXPECT_LE(with.rigid_rms, 1e-12);

  space.rigid.clear();
  const ExpressionWeights without = ExpressionSolver(space).solve(frame, "frame");
  EXPECT_GT((without.regions[0].weights - truth).lpNorm<Eigen::Infinity>(), 0.1);
  EXPECT_GT(without.regions[0].residual, 0.5);
}

TEST(ExpressionSolver, EachRegionIsSolvedOnItsOwnMarkers) {
  std::mt19937 rng(41);
  ExpressionMarkerSpace space;
  space.neutral = random_markers(rng, 8, 3);
  for (int i = 0; i < 3; ++i) {
    Markers m = random_markers(rng, 8, 3);
    m.names = space.neutral.names;
    space.examples.push_back(m);
  }
  space.regions = {{"m0", "m1", "m2", "m3"}, {"m4", "m5", "m6", "m7"}};
  // Upper half follows 0.7 e0 + 0.3 e1, lower half 0.2 e1 + 0.8 e2; markers listed in reverse
  // order, which must not matter.
  Markers frame;
  const auto& e = space.examples;
  frame.positions.resize(8, 3);
  for (int k = 0; k < 8; ++k) {
    const int row = 7 - k;
    frame.names.push_back(space.neutral.names[std::size_t(row)]);
    frame.positions.row(k) =
        row < 4 ? (0.7 * e[0].positions.row(row) + 0.3 * e[1].positions.row(row)).eval()
                : (0.2 * e[1].positions.row(row) + 0.8 * e[2].positions.row(row)).eval();
  }
  const ExpressionSolver solver(space);
  ASSERT_EQ(solver.regions(), 2);
  const ExpressionWeights w = solver.solve(frame, "frame");
  EXPECT_LE((w.regions[0].weights - Eigen::Vector3d(0.7, 0.3, 0)).lpNorm<Eigen::Infinity>(), 1e-10);
  EXPECT_LE((w.regions[1].weights - Eigen::Vector3d(0, 0.2, 0.8)).lpNorm<Eigen::Infinity>(), 1e-10);
  space.regions.clear();  // one region cannot fit both halves
  EXPECT_GT(ExpressionSolver(space).solve(frame, "frame").regions[0].residual, 0.1);

  space.regions = {{"m0", "nope"}};
  const std::string message = error_message([&] { ExpressionSolver{space}; });
  EXPECT_NE(message.find("nope"), std::string::npos) << message;
}

TEST(ExpressionSolver, FlickerFallsAsLambdaGrows) {
  // A slow expression (smooth path in the latent space) seen through noisy markers and moving
  // head, solved against the synthetic set's examples.
  test::SyntheticExpressionOptions options;
  options.examples = 12;
  const test::SyntheticExpressionSet set = test::make_synthetic_expressions(options);
  const ExpressionSolver solver(set.space);
  const std::vector<Markers> frames = test::synthetic_sequence(60, 0.05, 43);
  double last_flicker = std::numeric_limits<double>::infinity();
  double independent_cost = 0;
  for (double lambda : {0.0, 0.01, 0.1, 1.0, 10.0, 100.0}) {
    const ExpressionSequence seq = solver.solve_sequence(frames, lambda);
    const WeightSequence& w = seq.regions[0];
    SCOPED_TRACE("lambda " + std::to_string(lambda));
    EXPECT_LT(w.flicker, last_flicker);
    last_flicker = w.flicker;
    if (lambda == 0) independent_cost = w.data_cost;
    // λ = 0 minimises each frame's data term, so smoothing can only raise their sum.
    EXPECT_GE(w.data_cost, independent_cost * (1 - 1e-12));
    // The sequence is the frame-by-frame solve with the previous frame's weights.
    ExpressionWeights previous;
    for (std::size_t t = 0; t < frames.size(); ++t) {
      const ExpressionWeights one =
          solver.solve(frames[t], "frame", lambda, t == 0 ? nullptr : &previous);
      ASSERT_EQ(one.regions[0].weights, w.frames[t].weights);
      previous = one;
    }
  }
  EXPECT_LT(last_flicker, 0.05);
}

// --- leave-one-out ---------------------------------------------------------------------------

Image constant_map(int size, Eigen::Vector3f d) {
  Image image(Rect::from_size(size, size), 4, 1.0f);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = d[c];
  return image;
}

TEST(LeaveOneOut, MatchesHandComputedErrors) {
  // Markers on a line: G0 = 0, G1 = 2u, G2 = u (the midpoint). Constant maps D0 = 0,
  // D1 = (0.2, 0, 0), D2 = (0.1, 0.1, 0); one pixel is invalid in D1 and holds garbage.
  ExpressionMarkerSpace space;
  Markers m;
  m.names = {"a", "b"};
  m.positions = MatrixXd::Zero(2, 3);
  space.neutral = m;
  const Eigen::Vector3d u(1, 2, 2);
  for (double s : {0.0, 2.0, 1.0}) {
    m.positions.row(0) = s * u.transpose();
    m.positions.row(1) = (s * u + Eigen::Vector3d(0, 0, 1)).transpose();
    space.examples.push_back(m);
  }
  std::vector<Image> maps = {constant_map(4, {0, 0, 0}), constant_map(4, {0.2f, 0, 0}),
                             constant_map(4, {0.1f, 0.1f, 0})};
  maps[1].at(2, 1, 0) = 100.0f;
  maps[1].at(2, 1, 3) = 0.0f;
  const std::vector<ConstImageView> views(maps.begin(), maps.end());
  const LeaveOneOutReport r = leave_one_out(space, views, Rect::from_size(4, 4));
  EXPECT_EQ(r.pixels, 15);
  const double s2 = std::sqrt(0.02);
  // Left out 0: its markers project onto G2's end of the others' segment.
  EXPECT_NEAR(r.rows[0].expression_space, s2, 1e-7);
  EXPECT_EQ(r.rows[0].nearest, 2);
  EXPECT_NEAR(r.rows[0].nearest_example, s2, 1e-7);
  EXPECT_NEAR(r.rows[0].zero_detail, 0, 1e-12);
  // Left out 1: the same, from the other end.
  EXPECT_NEAR(r.rows[1].expression_space, s2, 1e-7);
  EXPECT_NEAR(r.rows[1].zero_detail, 0.2, 1e-7);
  // Left out 2: halfway between the others, so their average (0.1, 0, 0); the nearest is a tie
  // broken toward the lower index, D0.
  EXPECT_LE((r.rows[2].weights - Eigen::Vector3d(0.5, 0.5, 0)).norm(), 1e-12);
  EXPECT_NEAR(r.rows[2].expression_space, 0.1, 1e-7);
  EXPECT_EQ(r.rows[2].nearest, 0);
  EXPECT_NEAR(r.rows[2].nearest_example, s2, 1e-7);
  EXPECT_NEAR(r.mean_zero_detail, (0.2 + s2) / 3, 1e-7);
  EXPECT_NEAR(r.mean_expression_space, (2 * s2 + 0.1) / 3, 1e-7);
}

TEST(LeaveOneOut, ExpressionSpaceBeatsTheNearestExampleWhenDetailFollowsMarkers) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    test::SyntheticExpressionOptions options;
    options.seed = seed;
    options.marker_noise = 0.01;
    const test::SyntheticExpressionSet set = test::make_synthetic_expressions(options);
    const std::vector<ConstImageView> views(set.details.begin(), set.details.end());
    const LeaveOneOutReport r = leave_one_out(set.space, views, set.region);
    SCOPED_TRACE("seed " + std::to_string(seed));
    EXPECT_GT(r.pixels, 1000);
    EXPECT_LT(r.mean_nearest_example, r.mean_zero_detail);
    EXPECT_LE(r.mean_expression_space, 0.7 * r.mean_nearest_example)
        << "expression space " << r.mean_expression_space << ", nearest example "
        << r.mean_nearest_example << ", zero detail " << r.mean_zero_detail;
  }
}

}  // namespace
}  // namespace crease
