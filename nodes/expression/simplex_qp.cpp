// SPDX-License-Identifier: Apache-2.0
#include "nodes/expression/simplex_qp.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <fmt/format.h>

#include "nodes/error.h"

namespace crease {

namespace {

// An example may enter when its bound multiplier is below −kOptimality · (largest Gram
// diagonal entry): below that, the cost it could remove is lost in rounding.
constexpr double kOptimality = 1e-11;
// An example whose squared distance from the passive set's affine hull is below kPivot times its
// Gram diagonal entry counts as on that hull (its Cholesky pivot would be rounding noise).
constexpr double kPivot = 1e-12;
// At most this many examples enter per step, those with the most negative multipliers: fewer
// steps when the support is large (30 examples all in it: 0.7× the work of one at a time), and
// little waste when it is small (on average 1.1×, measured with bench_qp's targets).
constexpr std::size_t kBatch = 4;

// The Cholesky factor H_PP = Uᵀ U of H restricted to the passive set (in passive order), stored
// as the upper triangle U = Lᵀ by columns so that both substitutions run down contiguous
// columns, with U⁻ᵀ h and U⁻ᵀ 1 kept beside it (h the linear term): the equality-constrained
// minimiser on the passive set then costs one back-substitution.
class PassiveFactor {
 public:
  explicit PassiveFactor(Eigen::Index m) : u_(m, m), yh_(m), y1_(m) {}

  int size() const { return k_; }

  // Where the caller writes the H entries of the next example with the passive ones (size() of
  // them) before append().
  double* next_column() { return &u_(0, k_); }

  // Appends the example of next_column(), whose diagonal entry is `diagonal` and whose linear
  // term is `linear`. Returns false, changing nothing, when the example lies on the passive set's
  // affine hull.
  bool append(double diagonal, double linear) {
    auto u = u_.col(k_);
    for (int r = 0; r < k_; ++r)  // u ← U⁻ᵀ u
      u[r] = (u[r] - u_.col(r).head(r).dot(u.head(r))) / u_(r, r);
    const double pivot2 = diagonal - u.head(k_).squaredNorm();
    if (!(pivot2 > kPivot * diagonal)) return false;
    const double pivot = std::sqrt(pivot2);
    u[k_] = pivot;
    yh_[k_] = (linear - u.head(k_).dot(yh_.head(k_))) / pivot;
    y1_[k_] = (1.0 - u.head(k_).dot(y1_.head(k_))) / pivot;
    ++k_;
    return true;
  }

  void pop_back() { --k_; }

  // Drops the example at passive position `q`: deleting column q of U leaves an upper
  // Hessenberg tail, which Givens rotations of neighbouring rows return to triangular form
  // (Golub and Van Loan §6.5); as UᵀU = (GU)ᵀ(GU) the product is unchanged, and the kept
  // y = U⁻ᵀ v follow as G y.
  void remove(int q) {
    for (int c = q; c < k_ - 1; ++c) u_.col(c).head(c + 2) = u_.col(c + 1).head(c + 2);
    for (int r = q; r < k_ - 1; ++r) {
      const double a = u_(r, r), b = u_(r + 1, r);
      const double h = std::hypot(a, b);
      const double cs = a / h, sn = b / h;
      for (int c = r; c < k_ - 1; ++c) {
        const double x = u_(r, c), y = u_(r + 1, c);
        u_(r, c) = cs * x + sn * y;
        u_(r + 1, c) = cs * y - sn * x;
      }
      for (Eigen::VectorXd* v : {&yh_, &y1_}) {
        const double x = (*v)[r], y = (*v)[r + 1];
        (*v)[r] = cs * x + sn * y;
        (*v)[r + 1] = cs * y - sn * x;
      }
    }
    --k_;
  }

  // The minimiser z of ½ zᵀ H z − hᵀ z on Σz = 1 over the passive set, from
  // H z = h − μ1 and 1ᵀ z = 1: μ = (1ᵀH⁻¹h − 1) / 1ᵀH⁻¹1, with 1ᵀH⁻¹v = (U⁻ᵀ1)·(U⁻ᵀv).
  // Returns μ.
  double solve(Eigen::VectorXd& z) const {
    const auto y1 = y1_.head(k_), yh = yh_.head(k_);
    const double mu = (y1.dot(yh) - 1.0) / y1.squaredNorm();
    z.head(k_) = yh - mu * y1;
    for (int r = k_ - 1; r >= 0; --r) {  // z ← U⁻¹ z
      z[r] /= u_(r, r);
      z.head(r) -= z[r] * u_.col(r).head(r);
    }
    return mu;
  }

 private:
  Eigen::MatrixXd u_;
  Eigen::VectorXd yh_, y1_;
  int k_ = 0;
};

}  // namespace

SimplexLeastSquares::SimplexLeastSquares(Eigen::MatrixXd examples) : centred_(std::move(examples)) {
  if (centred_.cols() < 1 || centred_.rows() < 1)
    throw_bad_input("expression space: no examples (or examples without markers)");
  if (!centred_.allFinite())
    throw_bad_input("expression space: an example's marker position is not a finite number");
  origin_ = centred_.rowwise().mean();
  centred_.colwise() -= origin_;
  gram_ = centred_.transpose() * centred_;
  const double mean_diagonal = gram_.diagonal().mean();
  rho_ = mean_diagonal > 0 ? mean_diagonal : 1.0;
}

SimplexLeastSquaresResult SimplexLeastSquares::solve(const Eigen::VectorXd& target,
                                                     const TemporalOptions* temporal) const {
  const int m = examples();
  if (target.size() != coordinates())
    throw_bad_input(fmt::format("expression space: the target has {} coordinates, the examples {}",
                                target.size(), coordinates()));
  if (!target.allFinite())
    throw_bad_input("expression space: a target marker position is not a finite number");
  double lambda = 0;
  if (temporal) {
    lambda = temporal->lambda;
    if (!(lambda >= 0) || !std::isfinite(lambda))
      throw_bad_input(fmt::format("temporal weight λ = {} must be finite and ≥ 0", lambda));
    if (temporal->previous.size() != m || !temporal->previous.allFinite())
      throw_bad_input(fmt::format(
          "temporal term: the previous weights must be {} finite numbers (one per example)", m));
  }

  // The model ½ cᵀHc − hᵀc with H = gram + λI + ρ11ᵀ and h = Aᵀ(G − o) + λ c_prev + ρ1 equals
  // ½|G − Ac|² + ½λ|c − c_prev|² up to a constant on Σc = 1.
  const Eigen::VectorXd shifted = target - origin_;
  Eigen::VectorXd linear = centred_.transpose() * shifted;
  if (lambda > 0) linear += lambda * temporal->previous;
  linear.array() += rho_;
  auto hessian = [&](int i, int j) { return gram_(i, j) + rho_ + (i == j ? lambda : 0.0); };

  const double scale = gram_.diagonal().maxCoeff() + rho_ + lambda;
  const double tolerance = kOptimality * scale;
  const int max_iterations = 10 * m + 50;

  // Start at the best single example: the vertex minimising the model.
  int first = 0;
  for (int i = 1; i < m; ++i)
    if (0.5 * hessian(i, i) - linear[i] < 0.5 * hessian(first, first) - linear[first]) first = i;

  PassiveFactor factor(m);
  std::vector<int> passive{first};
  passive.reserve(std::size_t(m));
  Eigen::VectorXd z(m), weight(m);  // weight: c on the passive positions
  factor.append(hessian(first, first), linear[first]);
  weight[0] = 1.0;
  double mu = linear[first] - hessian(first, first);
  std::vector<char> in_passive(std::size_t(m), 0), refused(std::size_t(m), 0),
      fresh(std::size_t(m), 0);
  in_passive[std::size_t(first)] = 1;

  // The Gram columns of the passive examples side by side, so the gradient is one product.
  Eigen::MatrixXd passive_gram(m, m);
  passive_gram.col(0) = gram_.col(first);
  Eigen::VectorXd gradient(m);  // H c − h
  auto update_gradient = [&] {
    const int k = factor.size();
    gradient.noalias() = passive_gram.leftCols(k) * weight.head(k);
    gradient -= linear;
    gradient.array() += rho_ * weight.head(k).sum();
    if (lambda > 0)
      for (int r = 0; r < k; ++r) gradient[passive[std::size_t(r)]] += lambda * weight[r];
  };
  update_gradient();

  auto drop = [&](int r) {  // passive position r leaves
    const int n = factor.size();
    in_passive[std::size_t(passive[std::size_t(r)])] = 0;
    passive.erase(passive.begin() + r);
    for (int s = r; s < n - 1; ++s) {
      weight[s] = weight[s + 1];
      passive_gram.col(s) = passive_gram.col(s + 1);
    }
    factor.remove(r);
  };

  SimplexLeastSquaresResult result;
  std::vector<std::pair<double, int>> candidates;
  bool one_at_a_time = false;
  for (;;) {
    candidates.clear();
    for (int j = 0; j < m; ++j)
      if (!in_passive[std::size_t(j)] && !refused[std::size_t(j)] && gradient[j] + mu < -tolerance)
        candidates.emplace_back(gradient[j] + mu, j);
    if (candidates.empty()) break;
    const std::size_t batch = one_at_a_time ? 1 : std::min(kBatch, candidates.size());
    std::partial_sort(candidates.begin(), candidates.begin() + std::ptrdiff_t(batch),
                      candidates.end());
    candidates.resize(batch);

    // The examples whose multipliers say they would lower the cost most enter at weight 0
    // (after a failed batch only the most negative one, as in Lawson and Hanson).
    const int before = factor.size();
    for (const auto& [nu, j] : candidates) {
      const int k = factor.size();
      double* column = factor.next_column();
      for (int r = 0; r < k; ++r) column[r] = hessian(passive[std::size_t(r)], j);
      ++result.iterations;
      if (!factor.append(hessian(j, j), linear[j])) {
        refused[std::size_t(j)] = 1;
        continue;
      }
      passive.push_back(j);
      passive_gram.col(k) = gram_.col(j);
      in_passive[std::size_t(j)] = 1;
      fresh[std::size_t(j)] = 1;
      weight[k] = 0.0;
    }
    if (result.iterations > max_iterations) {
      result.converged = false;
      break;
    }
    if (factor.size() == before) continue;
    double trial_mu = factor.solve(z);

    // Newcomers (weight 0) that z would make non-positive leave without a step; then step from
    // the current weights toward z, stopping where a weight reaches zero, and drop those
    // examples, until z is positive on the whole passive set.
    bool stepped = false;
    for (;;) {
      bool left = false;
      for (int r = factor.size() - 1; r >= 0; --r)
        if (weight[r] == 0 && z[r] <= 0) {
          drop(r);
          ++result.iterations;
          left = true;
        }
      if (left) {
        trial_mu = factor.solve(z);
        continue;
      }
      const int n = factor.size();
      int blocking = -1;
      double alpha = 1.0;
      for (int r = 0; r < n; ++r)
        if (z[r] <= 0) {
          const double a = weight[r] / (weight[r] - z[r]);
          if (blocking < 0 || a < alpha) alpha = a, blocking = r;
        }
      if (blocking < 0) break;
      stepped = true;
      for (int r = 0; r < n; ++r) weight[r] += alpha * (z[r] - weight[r]);
      weight[blocking] = 0.0;
      for (int r = n - 1; r >= 0; --r)
        if (weight[r] <= 0) {
          drop(r);
          ++result.iterations;
        }
      trial_mu = factor.solve(z);
    }

    weight.head(factor.size()) = z.head(factor.size());
    mu = trial_mu;
    update_gradient();

    // A step, or a newcomer that stayed, strictly lowered the cost. Otherwise nothing moved: in
    // exact arithmetic a lone entering example keeps a positive weight (Lawson and Hanson,
    // ch. 23), so retry one at a time, and refuse a lone example that rounding pushed out (it
    // cannot lower the cost).
    bool progressed = stepped;
    for (int r = 0; r < factor.size(); ++r)
      progressed = progressed || fresh[std::size_t(passive[std::size_t(r)])];
    std::fill(fresh.begin(), fresh.end(), 0);
    if (progressed) {
      one_at_a_time = false;
      std::fill(refused.begin(), refused.end(), 0);
    } else {
      if (one_at_a_time) refused[std::size_t(candidates.front().second)] = 1;
      one_at_a_time = true;
    }
  }

  const int k = factor.size();
  weight.head(k) /= weight.head(k).sum();
  result.weights = Eigen::VectorXd::Zero(m);
  Eigen::VectorXd residual = shifted;  // G − A c
  for (int r = 0; r < k; ++r) {
    const int i = passive[std::size_t(r)];
    result.weights[i] = weight[r];
    residual -= weight[r] * centred_.col(i);
  }
  result.residual = residual.norm();
  result.cost = residual.squaredNorm();
  if (lambda > 0) result.cost += lambda * (result.weights - temporal->previous).squaredNorm();

  // The multipliers of the problem as posed (uncentred): its gradient Aᵀ(Ac − G) + λ(c − c_prev)
  // differs from the centred one by (oᵀ(Ac − G))·1, which only shifts μ.
  update_gradient();
  double mean = 0;
  for (int r = 0; r < k; ++r) mean += gradient[passive[std::size_t(r)]];
  const double mu_centred = -mean / k;
  result.bound_multipliers = gradient.array() + mu_centred;
  result.sum_multiplier = mu_centred + origin_.dot(residual);
  return result;
}

}  // namespace crease
