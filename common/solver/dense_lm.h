// A dense backend for the box-constrained least-squares programs of
// LeastSquaresNlp (no general constraints): projected Levenberg-Marquardt.
//
// For f(p) = ‖r(p)‖² with l ≤ p ≤ u, each iteration at a feasible p
//   1. g = Jᵀr; the active set is every variable at a bound whose gradient
//      points out of the box (it stays there this iteration);
//   2. solves (JᵀJ + ½·damping·I + μ·diag(JᵀJ)) d = −g over the free
//      variables with a dense Cholesky factorization (LLT);
//   3. projects p + d onto the box and accepts the step when it lowers f by
//      at least 1e-4 of the reduction the Gauss-Newton model predicts, with
//      μ adapted from that ratio (Nielsen's rule).
// It stops with success when the projected gradient's largest entry is at
// most gradient_tolerance or an accepted step lowers f by less than
// relative_decrease·f; it stops at lm_max_iterations or the wall-clock budget
// with the facade's statuses. μ carries over from one solve to the next (warm);
// a cold start (WarmStart::cold) starts it afresh and stops at
// lm_cold_relative_decrease.
// Every buffer is sized at the first solve and reused while the sizes stay
// the same: a steady-state solve allocates only the solution it returns.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "common/solver/nlp.h"
#include "common/solver/solver.h"

namespace drhc {

// The start of a solve by a box-constrained least-squares backend (this one,
// or solver_bench's Ceres): resets *out (no multipliers, zero iterations,
// cost and time) and says whether the problem is one (variables, residuals,
// no general constraints, a start of its size); if not, the status is
// kInvalidProblem and the solution is the start.
bool StartBoxSolve(const LeastSquaresNlp& nlp, const WarmStart& start, SolveResult* out);

class DenseLmSolver final : public BoxBackend {
 public:
  explicit DenseLmSolver(const SolverOptions& options) : options_(options) {}

  // Writes every field of *out; its solution vectors are reused.
  void Solve(const LeastSquaresNlp& nlp, const WarmStart& start, SolveResult* out) override;
  void set_time_budget_s(double s) override { options_.time_budget_s = s; }

 private:
  void Resize(int n, int m);

  SolverOptions options_;
  static constexpr double kInitialMu = 1e-3;
  double mu_ = kInitialMu;  // LM parameter, kept between warm solves
  int n_ = -1, m_ = -1;
  Eigen::VectorXd lo_, hi_, p_, trial_, r_, r_trial_, g_, d_, rhs_;
  Eigen::MatrixXd J_, J_trial_, H_, A_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace drhc
