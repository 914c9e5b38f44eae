#include "common/solver/solver.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/test_nlps.h"

namespace drhc {
namespace {

using testing::BoxedDistance;
using testing::Rosenbrock;

// Two free variables, two residuals and one equality constraint.
class TwoVariablesOneConstraint : public LeastSquaresNlp {
 public:
  int num_variables() const override { return 2; }
  int num_residuals() const override { return 2; }
  int num_constraints() const override { return 1; }
  void VariableBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const override {
    *lo = Eigen::Vector2d::Constant(-1e19);
    *hi = Eigen::Vector2d::Constant(1e19);
  }
};

// min p1² + p2² s.t. p1 + p2 = 1: the answer is (0.5, 0.5), cost 0.5.
class OnALine : public TwoVariablesOneConstraint {
 public:
  void ConstraintBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const override {
    *lo = Eigen::VectorXd::Constant(1, rhs);
    *hi = Eigen::VectorXd::Constant(1, rhs);
  }
  void Residuals(const Eigen::VectorXd& p, Eigen::VectorXd* r, Eigen::MatrixXd* J) const override {
    *r = p;
    if (J) *J = Eigen::Matrix2d::Identity();
  }
  void Constraints(const Eigen::VectorXd& p, Eigen::VectorXd* g,
                   Eigen::MatrixXd* G) const override {
    *g = Eigen::VectorXd::Constant(1, p.sum());
    if (G) *G = Eigen::RowVector2d(1, 1);
  }
  double rhs = 1.0;
};

// min ‖p − (2, 2)‖² on the unit circle p1² + p2² = 1: the answer is (1, 1)/√2.
// The constraint is curved, so the Lagrangian Hessian needs its λ ∇²g part.
class OnACircle : public TwoVariablesOneConstraint {
 public:
  void ConstraintBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const override {
    *lo = *hi = Eigen::VectorXd::Constant(1, 1.0);
  }
  void Residuals(const Eigen::VectorXd& p, Eigen::VectorXd* r, Eigen::MatrixXd* J) const override {
    *r = p - Eigen::Vector2d(2, 2);
    if (J) *J = Eigen::Matrix2d::Identity();
  }
  void Constraints(const Eigen::VectorXd& p, Eigen::VectorXd* g,
                   Eigen::MatrixXd* G) const override {
    *g = Eigen::VectorXd::Constant(1, p.squaredNorm());
    if (G) *G = 2.0 * p.transpose();
  }
};

// Every test runs with each of Ipopt's linear solvers: the dense LDLᵀ
// (ipopt_dense_linear_solver.h) and MUMPS.
class SolverTest : public ::testing::TestWithParam<IpoptLinearSolver> {
 protected:
  // What a solve converges to, not how fast: no wall-clock budget (the
  // budget has its own test), so a slow machine or an instrumented build
  // (scripts/sanitize) gets the same answers.
  SolverOptions Options() const {
    SolverOptions o;
    o.ipopt_linear_solver = GetParam();
    o.time_budget_s = 0.0;
    return o;
  }
};

SolveResult SolveOnACircle(HessianMode mode, IpoptLinearSolver linear) {
  SolverOptions o;
  o.ipopt_linear_solver = linear;
  o.hessian = mode;
  o.tolerance = 1e-9;
  o.acceptable_iterations = 0;
  o.gauss_newton_damping = 0.0;
  o.max_iterations = 100;
  o.time_budget_s = 0.0;
  Solver solver(o);
  return solver.Solve(OnACircle(), WarmStart{Eigen::Vector2d(0.2, -0.9), {}, {}, {}});
}

TEST_P(SolverTest, GradientDifferenceHessianHandlesCurvedConstraints) {
  const SolveResult r = SolveOnACircle(HessianMode::kGradientDifferences, GetParam());
  ASSERT_EQ(r.status, SolveStatus::kSuccess) << ToString(r.status);
  EXPECT_NEAR(r.solution.p[0], std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(r.solution.p[1], std::sqrt(0.5), 1e-6);
  EXPECT_LT(r.iterations, 20);
  // Gauss-Newton leaves out λ∇²g and stalls here: it is meant for the
  // bound-constrained spline problems, not for curved constraints.
  EXPECT_EQ(SolveOnACircle(HessianMode::kGaussNewton, GetParam()).status,
            SolveStatus::kMaxIterations);
}

TEST_P(SolverTest, ReachesTheClosedFormOptimumOfABoxedProblem) {
  Eigen::VectorXd a(4), lo(4), hi(4);
  a << 0.3, -2.0, 5.0, 0.9;
  lo << -1, -1, -1, -1;
  hi << 1, 1, 1, 1;
  const BoxedDistance nlp(a, lo, hi);
  SolverOptions o = Options();
  o.tolerance = 1e-9;
  o.acceptable_iterations = 0;  // no early stop at the acceptable level
  Solver solver(o);
  const SolveResult r = solver.Solve(nlp, WarmStart{Eigen::VectorXd::Zero(4), {}, {}, {}});
  ASSERT_TRUE(IsUsable(r.status)) << ToString(r.status);
  const Eigen::VectorXd expected = a.cwiseMax(lo).cwiseMin(hi);
  EXPECT_EQ(r.status, SolveStatus::kSuccess) << ToString(r.status);
  EXPECT_LT((r.solution.p - expected).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_NEAR(r.cost, (expected - a).squaredNorm(), 1e-6);
  EXPECT_GT(r.iterations, 0);
}

TEST_P(SolverTest, SolvesRosenbrockToItsMinimum) {
  const Rosenbrock nlp;
  SolverOptions o = Options();
  o.max_iterations = 200;
  o.tolerance = 1e-10;
  o.acceptable_iterations = 0;
  Solver solver(o);
  const SolveResult r = solver.Solve(nlp, WarmStart{Eigen::Vector2d(-1.2, 1.0), {}, {}, {}});
  ASSERT_EQ(r.status, SolveStatus::kSuccess) << ToString(r.status);
  EXPECT_NEAR(r.solution.p[0], 1.0, 1e-5);
  EXPECT_NEAR(r.solution.p[1], 1.0, 1e-5);
}

TEST_P(SolverTest, HandlesEqualityConstraints) {
  const OnALine nlp;
  SolverOptions o = Options();
  o.tolerance = 1e-9;
  o.acceptable_iterations = 0;
  Solver solver(o);
  const SolveResult r = solver.Solve(nlp, WarmStart{Eigen::Vector2d(3, -1), {}, {}, {}});
  ASSERT_TRUE(IsUsable(r.status)) << ToString(r.status);
  EXPECT_NEAR(r.solution.p[0], 0.5, 1e-6);
  EXPECT_NEAR(r.solution.p[1], 0.5, 1e-6);
  EXPECT_NEAR(r.cost, 0.5, 1e-6);
}

TEST_P(SolverTest, ReportsAnImpossibleTimeBudgetAsAStatus) {
  const Rosenbrock nlp;
  SolverOptions o = Options();
  o.time_budget_s = 1e-9;
  Solver solver(o);
  SolveResult r;
  EXPECT_NO_THROW(r = solver.Solve(nlp, WarmStart{Eigen::Vector2d(-1.2, 1.0), {}, {}, {}}));
  EXPECT_EQ(r.status, SolveStatus::kTimeBudgetExceeded) << ToString(r.status);
  EXPECT_FALSE(IsUsable(r.status));
  EXPECT_EQ(r.solution.p.size(), 2);  // the last iterate comes back
}

TEST_P(SolverTest, ReportsAnIterationLimitAsAStatus) {
  const Rosenbrock nlp;
  SolverOptions o = Options();
  o.max_iterations = 2;
  Solver solver(o);
  const SolveResult r = solver.Solve(nlp, WarmStart{Eigen::Vector2d(-1.2, 1.0), {}, {}, {}});
  EXPECT_EQ(r.status, SolveStatus::kMaxIterations) << ToString(r.status);
}

TEST_P(SolverTest, RejectsAStartOfTheWrongSize) {
  const Rosenbrock nlp;
  Solver solver(Options());
  const SolveResult r = solver.Solve(nlp, WarmStart{Eigen::Vector3d(0, 0, 0), {}, {}, {}});
  EXPECT_EQ(r.status, SolveStatus::kInvalidProblem);
}

TEST_P(SolverTest, ReusesItsStructureAcrossSolvesAndWarmStartsFaster) {
  // Same structure solved again from the previous solution and multipliers
  // (the receding-horizon pattern) converges in fewer iterations.
  OnALine nlp;
  SolverOptions o = Options();
  o.tolerance = 1e-9;
  o.acceptable_iterations = 0;
  Solver solver(o);
  const SolveResult cold = solver.Solve(nlp, WarmStart{Eigen::Vector2d(3, -1), {}, {}, {}});
  ASSERT_TRUE(IsUsable(cold.status));
  nlp.rhs = 1.01;
  const SolveResult warm = solver.Solve(nlp, cold.solution);
  ASSERT_TRUE(IsUsable(warm.status)) << ToString(warm.status);
  EXPECT_NEAR(warm.solution.p[0], 0.505, 1e-6);
  EXPECT_LE(warm.iterations, cold.iterations);
}

TEST_P(SolverTest, SurvivesResidualsThatTurnNonFinite) {
  class Bad : public Rosenbrock {
    void Residuals(const Eigen::VectorXd& p, Eigen::VectorXd* r,
                   Eigen::MatrixXd* J) const override {
      Rosenbrock::Residuals(p, r, J);
      (*r)[0] = std::numeric_limits<double>::quiet_NaN();
    }
  };
  const Bad nlp;
  Solver solver(Options());
  SolveResult r;
  EXPECT_NO_THROW(r = solver.Solve(nlp, WarmStart{Eigen::Vector2d(0.5, 0.5), {}, {}, {}}));
  EXPECT_FALSE(IsUsable(r.status)) << ToString(r.status);
}

// p1 + p2 = 1 stated twice: the constraint Jacobian has dependent rows, so
// the KKT matrix is singular until Ipopt regularizes its constraint block
// (the dense solver must report the zero pivot, not solve through it).
class OnALineTwice : public LeastSquaresNlp {
 public:
  int num_variables() const override { return 2; }
  int num_residuals() const override { return 2; }
  int num_constraints() const override { return 2; }
  void VariableBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const override {
    *lo = Eigen::Vector2d::Constant(-1e19);
    *hi = Eigen::Vector2d::Constant(1e19);
  }
  void ConstraintBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const override {
    *lo = *hi = Eigen::Vector2d::Ones();
  }
  void Residuals(const Eigen::VectorXd& p, Eigen::VectorXd* r, Eigen::MatrixXd* J) const override {
    *r = p;
    if (J) *J = Eigen::Matrix2d::Identity();
  }
  void Constraints(const Eigen::VectorXd& p, Eigen::VectorXd* g,
                   Eigen::MatrixXd* G) const override {
    *g = Eigen::Vector2d::Constant(p.sum());
    if (G) *G = Eigen::Matrix2d::Ones();
  }
};

TEST_P(SolverTest, HandlesDependentEqualityConstraints) {
  SolverOptions o = Options();
  o.tolerance = 1e-9;
  o.acceptable_iterations = 0;
  Solver solver(o);
  const SolveResult r = solver.Solve(OnALineTwice(), WarmStart{Eigen::Vector2d(3, -1), {}, {}, {}});
  ASSERT_TRUE(IsUsable(r.status)) << ToString(r.status);
  // Ipopt stops 1e-4 from the optimum along the line here, at the same
  // point with either linear solver (to 1e-15); it stays on the line.
  EXPECT_NEAR(r.solution.p.sum(), 1.0, 1e-8);
  EXPECT_NEAR(r.solution.p[0], 0.5, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(LinearSolvers, SolverTest,
                         ::testing::Values(IpoptLinearSolver::kDense, IpoptLinearSolver::kMumps),
                         [](const ::testing::TestParamInfo<IpoptLinearSolver>& info) {
                           return std::string(ToString(info.param));
                         });

}  // namespace
}  // namespace drhc
