#include "common/solver/dense_lm.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace drhc {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

void DenseLmSolver::Resize(int n, int m) {
  if (n == n_ && m == m_) return;
  n_ = n;
  m_ = m;
  lo_.resize(n);
  hi_.resize(n);
  p_.resize(n);
  trial_.resize(n);
  g_.resize(n);
  d_.resize(n);
  rhs_.resize(n);
  r_.resize(m);
  r_trial_.resize(m);
  // Zeroed once: a block-sparse problem (the centralized one) writes only its
  // blocks and relies on the rest staying zero.
  J_.setZero(m, n);
  J_trial_.setZero(m, n);
  H_.resize(n, n);
  A_.resize(n, n);
  // Sizes the factor's storage once (later computes reuse it). Factoring the
  // identity, not assigning LLT(n): Eigen's sized constructor leaves the
  // factor's status uninitialised, which UBSan reports when it is copied.
  A_.setIdentity();
  llt_.compute(A_);
}

bool StartBoxSolve(const LeastSquaresNlp& nlp, const WarmStart& start, SolveResult* out) {
  SolveResult& result = *out;
  // No bound or constraint multipliers: they stay empty.
  result.solution.z_lower.resize(0);
  result.solution.z_upper.resize(0);
  result.solution.lambda.resize(0);
  result.iterations = 0;
  result.cost = 0.0;
  result.solve_time_s = 0.0;
  const int n = nlp.num_variables();
  if (n <= 0 || nlp.num_residuals() <= 0 || start.p.size() != n || nlp.num_constraints() > 0) {
    result.status = SolveStatus::kInvalidProblem;  // general constraints: Ipopt only
    result.solution.p = start.p;
    return false;
  }
  return true;
}

void DenseLmSolver::Solve(const LeastSquaresNlp& nlp, const WarmStart& start,
                          SolveResult* out) {
  SolveResult& result = *out;
  const auto t0 = Clock::now();
  const int n = nlp.num_variables(), m = nlp.num_residuals();
  if (!StartBoxSolve(nlp, start, out)) return;
  Resize(n, m);
  const auto deadline = options_.time_budget_s > 0.0
                            ? t0 + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(options_.time_budget_s))
                            : Clock::time_point::max();
  nlp.VariableBounds(&lo_, &hi_);
  p_ = start.p.cwiseMax(lo_).cwiseMin(hi_);
  if (start.cold) mu_ = kInitialMu;
  const double relative_decrease =
      start.cold ? options_.lm_cold_relative_decrease : options_.lm_relative_decrease;
  nlp.Residuals(p_, &r_, &J_);
  double f = r_.squaredNorm();
  const auto finish = [&](SolveStatus s, int iterations) {
    result.status = s;
    result.iterations = iterations;
    result.cost = f;
    result.solution.p = p_;
    result.solve_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  };
  if (!std::isfinite(f) || !J_.allFinite()) return finish(SolveStatus::kNumericalError, 0);
  const double base = 0.5 * options_.gauss_newton_damping;  // on f, as Ipopt's on its Hessian
  double nu = 2.0;
  bool fresh = true;  // H_ and g_ belong to p_
  for (int it = 1; it <= options_.lm_max_iterations; ++it) {
    if (fresh) {
      nlp.TransposeTimes(J_, r_, &g_);
      nlp.NormalMatrix(J_, &H_);
      fresh = false;
    }
    // Projected gradient: how far a unit gradient step moves inside the box.
    double pg = 0.0;
    for (int i = 0; i < n; ++i) {
      pg = std::max(pg, std::abs(p_[i] - std::clamp(p_[i] - g_[i], lo_[i], hi_[i])));
    }
    if (pg <= options_.lm_gradient_tolerance) return finish(SolveStatus::kSuccess, it - 1);
    // The damped normal equations over the free variables: an active
    // variable's row and column are the identity, its step zero.
    A_ = H_;
    for (int i = 0; i < n; ++i) A_(i, i) += base + mu_ * std::max(H_(i, i), 1e-12);
    rhs_ = -g_;
    for (int i = 0; i < n; ++i) {
      const bool active = (p_[i] <= lo_[i] && g_[i] > 0.0) || (p_[i] >= hi_[i] && g_[i] < 0.0);
      if (!active) continue;
      A_.row(i).setZero();
      A_.col(i).setZero();
      A_(i, i) = 1.0;
      rhs_[i] = 0.0;
    }
    llt_.compute(A_);
    if (llt_.info() != Eigen::Success) return finish(SolveStatus::kNumericalError, it);
    d_ = llt_.solve(rhs_);
    trial_ = (p_ + d_).cwiseMax(lo_).cwiseMin(hi_);
    d_ = trial_ - p_;  // the step actually taken
    // The Gauss-Newton model's reduction of f for that step.
    rhs_.noalias() = H_ * d_;  // scratch: no temporary
    const double predicted = -(2.0 * g_.dot(d_) + d_.dot(rhs_));
    nlp.Residuals(trial_, &r_trial_, &J_trial_);
    const double f_trial = r_trial_.squaredNorm();
    if (!std::isfinite(f_trial) || !J_trial_.allFinite()) {
      mu_ *= nu;  // a step into bad numbers: a shorter one
      nu *= 2.0;
    } else if (predicted > 0.0 && f - f_trial >= 1e-4 * predicted) {
      const double rho = (f - f_trial) / predicted;
      const double decrease = f - f_trial;
      p_.swap(trial_);
      r_.swap(r_trial_);
      J_.swap(J_trial_);
      f = f_trial;
      fresh = true;
      mu_ *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      mu_ = std::max(mu_, 1e-12);
      nu = 2.0;
      if (decrease <= relative_decrease * f) return finish(SolveStatus::kSuccess, it);
    } else if (d_.lpNorm<Eigen::Infinity>() <= 1e-14 * (1.0 + p_.lpNorm<Eigen::Infinity>())) {
      return finish(SolveStatus::kSuccess, it);  // no step left to take
    } else {
      mu_ *= nu;
      nu *= 2.0;
    }
    if (Clock::now() >= deadline) return finish(SolveStatus::kTimeBudgetExceeded, it);
  }
  return finish(SolveStatus::kMaxIterations, options_.lm_max_iterations);
}

}  // namespace drhc
