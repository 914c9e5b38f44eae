// The solver facade: options, a warm start and the result of one solve.
// Expected failures (no convergence, time budget exceeded, bad numbers) are a
// SolveStatus, never an exception.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <memory>
#include <string_view>

#include "common/solver/nlp.h"

namespace drhc {

enum class HessianMode {
  kGaussNewton,  // 2 JᵀJ: exact for zero residuals, cheap, positive semidefinite.
  // Central differences of the exact gradient 2 Jᵀr (2n extra evaluations):
  // the full Hessian, for problems whose residuals stay large (far from the
  // reference), where Gauss-Newton converges slowly.
  kGradientDifferences,
  kLimitedMemory  // Ipopt's L-BFGS; only for the naive baseline.
};

// Which solver runs behind the facade: Ipopt (interior point, any
// constraints; the reference), or the dense projected Levenberg-Marquardt of
// dense_lm.h (box constraints only, Gauss-Newton Hessian).
enum class SolverBackend { kIpopt, kDenseLm };
std::string_view ToString(SolverBackend b);

// The linear solver inside Ipopt for its augmented (KKT) systems: dense LDLᵀ
// (ipopt_dense_linear_solver.h), or MUMPS, Ipopt's sparse default, kept as
// the reference it replaces.
enum class IpoptLinearSolver { kDense, kMumps };
std::string_view ToString(IpoptLinearSolver s);

// How Ipopt's adaptive barrier update picks μ each iteration: Mehrotra's
// probing (one extra back-substitution with the factor it already has),
// globalized on the KKT error, or Ipopt's default, the quality-function
// search (a golden-section search over μ, each trial a pass over Ipopt's
// vectors: half of a one-iteration step here) with its filter
// globalization. Probing gives the same closed-loop tracking in solver_bench
// (docs/rhc.md).
enum class IpoptMuOracle { kProbing, kQualityFunction };
std::string_view ToString(IpoptMuOracle o);

struct SolveResult;
struct WarmStart;
struct SolverOptions;

// A box-constrained least-squares backend behind the facade, in place of
// Ipopt: the dense Levenberg-Marquardt (dense_lm.h), or one built outside
// this library through SolverOptions::external. solver_bench and the
// frozen-problem test plug Ceres in that way (tests/bench/ceres_lm.h), so the
// fleet's binaries never link Ceres (its Debian package brings ATLAS, whose
// BLAS would change the rounding of every Ipopt run).
class BoxBackend {
 public:
  virtual ~BoxBackend() = default;
  // Writes every field of *out, as Solver::Solve.
  virtual void Solve(const LeastSquaresNlp& nlp, const WarmStart& start, SolveResult* out) = 0;
  virtual void set_time_budget_s(double s) = 0;
};
using BoxBackendFactory = std::function<std::unique_ptr<BoxBackend>(const SolverOptions&)>;

struct SolverOptions {
  SolverBackend backend = SolverBackend::kIpopt;
  // When set, the solver is the backend this makes, and `backend` is unused.
  BoxBackendFactory external;
  IpoptLinearSolver ipopt_linear_solver = IpoptLinearSolver::kDense;
  IpoptMuOracle ipopt_mu_oracle = IpoptMuOracle::kProbing;
  HessianMode hessian = HessianMode::kGaussNewton;  // Ipopt's; the dense backend is Gauss-Newton
  // Levenberg-Marquardt damping added to the Gauss-Newton Hessian's diagonal
  // (cost per variable²). It keeps 2 JᵀJ nonsingular where the cost has flat
  // directions (a follower's bearing around one neighbour); without it Ipopt
  // spends 13 iterations a step on such followers instead of 5.
  double gauss_newton_damping = 1e-4;
  int max_iterations = 50;
  // Ipopt's tol (scaled NLP error). For warm-started RHC steps, 1e-3 with any
  // iterate below acceptable_tolerance accepted ends most steps after one
  // iteration, with the same closed-loop tracking as 1e-6 (which needs 2-5
  // iterations a step); see docs/design.md. Tests of exact optima tighten both.
  double tolerance = 1e-3;
  double acceptable_tolerance = 1e-2;  // accepted after acceptable_iterations
  int acceptable_iterations = 1;       // 0 disables the acceptable stop
  // Wall-clock budget per solve, checked after every iteration (Ipopt 3.11
  // has no max_wall_time, and its max_cpu_time counts from the first of
  // repeated ReOptimizeTNLP solves, so it is not used). ≤ 0 means none.
  double time_budget_s = 0.05;
  bool defaults_only = false;  // the naive baseline: Ipopt's own defaults
  // The dense backend's stops: an accepted step that lowers the cost by less
  // than this share of it, or a projected gradient (of Σ r²/2, cost per unit
  // of variable) whose largest entry is at most lm_gradient_tolerance.
  double lm_relative_decrease = 1e-3;
  // The same for a cold start (WarmStart::cold). From a guess the cost can
  // fall slowly for many iterations before it falls fast: at 1e-3 the
  // wheeled leader's first problem from rest at (77) stops at 0.626 from
  // one guess whose minimum is 0.126 (56 iterations at 1e-6).
  double lm_cold_relative_decrease = 1e-6;
  // The dense backend's iteration limit. An iteration is one residual and
  // Jacobian evaluation and a Cholesky of n ≤ 40 (about 0.05 ms here), so the
  // wall-clock budget, not this, bounds a solve; a follower at rest behind a
  // leader that sets off needs 50-60 iterations in its first step.
  int lm_max_iterations = 500;
  double lm_gradient_tolerance = 1e-10;
  int print_level = 0;
};

enum class SolveStatus {
  kSuccess,             // converged to tolerance
  kAcceptable,          // converged to the acceptable tolerance
  kMaxIterations,       // iteration limit: the last iterate is returned
  kTimeBudgetExceeded,  // wall or CPU budget hit: the last iterate is returned
  kInfeasible,          // the constraints cannot be met
  kNumericalError,      // NaN/Inf, restoration failure, too few degrees of freedom
  kInvalidProblem,      // sizes or bounds inconsistent
  kNotSolved,           // no solve was run (the node held neutral without a state)
};

std::string_view ToString(SolveStatus status);
// Success or acceptable: the solution can be applied.
inline bool IsUsable(SolveStatus s) {
  return s == SolveStatus::kSuccess || s == SolveStatus::kAcceptable;
}
// Cut short by the iteration limit or the time budget: not applied, but its
// last iterate is where the next solve can go on from.
inline bool IsCutShort(SolveStatus s) {
  return s == SolveStatus::kMaxIterations || s == SolveStatus::kTimeBudgetExceeded;
}

// Primal point plus the multipliers Ipopt needs to warm start well.
struct WarmStart {
  Eigen::VectorXd p;
  Eigen::VectorXd z_lower, z_upper;  // bound multipliers (empty: none)
  Eigen::VectorXd lambda;            // constraint multipliers (empty: none)
  // p is a guess, not a previous solution shifted (the first step, or after
  // neutral): the dense backend starts its damping afresh and stops at
  // lm_cold_relative_decrease. Ipopt starts the same either way.
  bool cold = false;
};

struct SolveResult {
  SolveStatus status = SolveStatus::kInvalidProblem;
  int iterations = 0;
  double solve_time_s = 0.0;  // wall clock
  double cost = 0.0;          // Σ r² at the returned point
  WarmStart solution;         // the returned point and its multipliers
};

// A solve of nlp cut short (IsCutShort) whose last iterate is finite and
// costs less than the point it started from (Σ r² there, computed into
// *residuals): a plan better than its start, which a controller may apply
// (a real-time iteration). Every iterate keeps the variable bounds.
inline bool DescendedFromStart(const LeastSquaresNlp& nlp, const Eigen::VectorXd& start,
                               const SolveResult& r, Eigen::VectorXd* residuals) {
  if (!IsCutShort(r.status) || r.solution.p.size() != start.size() ||
      !r.solution.p.allFinite() || !std::isfinite(r.cost)) {
    return false;
  }
  nlp.Residuals(start, residuals, nullptr);
  return r.cost < residuals->squaredNorm();
}

// The backend chosen in the options, reused for every solve of a run. Ipopt:
// one application (its setup and MUMPS's symbolic analysis are paid once
// while the structure stays fixed); not thread-safe (MUMPS in Ipopt 3.11 is
// not), so one solve at a time per process. The dense backend: buffers sized
// once (dense_lm.h).
class Solver {
 public:
  explicit Solver(SolverOptions options = {});
  ~Solver();
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  SolveResult Solve(const LeastSquaresNlp& nlp, const WarmStart& start);
  // The same, into *out, reusing its solution vectors: with the dense
  // backend a steady-state solve then allocates nothing.
  void Solve(const LeastSquaresNlp& nlp, const WarmStart& start, SolveResult* out);
  const SolverOptions& options() const { return options_; }
  void set_time_budget_s(double s);

 private:
  struct Impl;
  SolverOptions options_;
  std::unique_ptr<Impl> impl_;       // Ipopt, when it is the backend
  std::unique_ptr<BoxBackend> box_;  // otherwise: dense_lm or the external one
};

}  // namespace drhc
