// Frozen problems: local RHC problems recorded from closed-loop runs (the
// problem a controller had just solved, frozen at that step, with the warm
// start its solve began from), solved again by every backend. The wheeled
// leader, followers with 1, 2 and 4 neighbours, a follower far from its
// place, and the hovercraft leader where it passes closest to the obstacle.
//
// Each backend, with tight stops, must reach a cost within 1e-6 relative of
// Ipopt's tight-tolerance optimum (MUMPS, Ipopt's default options) or lower.
// With the stops the nodes use, each must be usable and no worse than its
// start, and the relative gap to that optimum is printed (docs/rhc.md).
// Ceres Solver, the dense backend's comparison, is solved too and held to the
// as-run checks only; its tight gap is printed with each optimum's number of
// variables on a bound, where it stalls.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "tests/bench/ceres_lm.h"
#include "tests/harness/cases.h"

namespace drhc {
namespace {

struct Backend {
  std::string name;
  SolverOptions options;
  // Held to the tight optimum. Ceres is not: where an input sits on its
  // bound its projected steps stall above the optimum, and this test prints
  // by how much (docs/rhc.md); it is held to the as-run checks.
  bool reaches_optimum = true;
};

SolverOptions WithBackend(SolverBackend b, IpoptLinearSolver linear, IpoptMuOracle oracle) {
  SolverOptions o;
  o.backend = b;
  o.ipopt_linear_solver = linear;
  o.ipopt_mu_oracle = oracle;
  return o;
}

// Ceres's Levenberg-Marquardt with dense_lm's stops (tests/bench/ceres_lm.h).
SolverOptions Ceres() {
  SolverOptions o;
  o.external = CeresBackend();
  return o;
}

// The backends as the nodes run them, and Ceres as solver_bench runs it.
std::vector<Backend> AsRun() {
  return {{"ipopt", WithBackend(SolverBackend::kIpopt, IpoptLinearSolver::kDense,
                                IpoptMuOracle::kProbing), true},
          {"ipopt_mumps", WithBackend(SolverBackend::kIpopt, IpoptLinearSolver::kMumps,
                                      IpoptMuOracle::kQualityFunction), true},
          {"dense_lm", WithBackend(SolverBackend::kDenseLm, IpoptLinearSolver::kDense,
                                   IpoptMuOracle::kProbing), true},
          {"ceres", Ceres(), false}};
}

// Stops tight enough that each backend goes to its optimum.
SolverOptions Tight(SolverOptions o) {
  o.time_budget_s = 0.0;
  o.max_iterations = 3000;
  // Ipopt's scaled NLP error: 1e-8 is as far as it gets on every problem here.
  o.tolerance = 1e-8;
  o.acceptable_tolerance = 1e-8;
  o.acceptable_iterations = 0;
  o.lm_max_iterations = 100000;
  o.lm_relative_decrease = 1e-15;
  o.lm_cold_relative_decrease = 1e-15;
  o.lm_gradient_tolerance = 1e-13;
  return o;
}

// Solves one frozen problem with every backend and checks the costs.
void Check(const std::string& name, const LeastSquaresNlp& nlp, const WarmStart& start) {
  // The reference: Ipopt with MUMPS and its default μ oracle, from the same
  // start without multipliers, with each Hessian: the lower of the optima
  // that converge. Gauss-Newton converges only linearly where residuals
  // stay large (the obstacle's potential) and runs out of iterations at
  // this tolerance; the full Hessian (gradient differences) converges there,
  // but from a cold start it can end in a higher local minimum.
  SolveResult best;
  best.cost = std::numeric_limits<double>::infinity();
  for (const HessianMode h : {HessianMode::kGaussNewton, HessianMode::kGradientDifferences}) {
    SolverOptions ref = Tight(WithBackend(SolverBackend::kIpopt, IpoptLinearSolver::kMumps,
                                          IpoptMuOracle::kQualityFunction));
    ref.hessian = h;
    Solver reference(ref);
    const SolveResult r = reference.Solve(nlp, WarmStart{start.p, {}, {}, {}});
    if (r.status == SolveStatus::kSuccess && r.cost < best.cost) best = r;
  }
  ASSERT_EQ(best.status, SolveStatus::kSuccess) << name << ": no reference optimum";
  const double start_cost = nlp.Cost(start.p);
  // How many of the optimum's variables sit on a bound (within 1e-6).
  Eigen::VectorXd lo, hi;
  nlp.VariableBounds(&lo, &hi);
  const Eigen::VectorXd& p = best.solution.p;
  const int on_bounds = static_cast<int>(
      ((p - lo).array() < 1e-6 || (hi - p).array() < 1e-6).count());
  std::printf("%-30s optimum %.6e (%d of %d on bounds), as run:", name.c_str(), best.cost,
              on_bounds, static_cast<int>(p.size()));
  for (const Backend& b : AsRun()) {
    // Tight stops: the cost is what counts, so a Gauss-Newton solve that
    // ends at the iteration limit this close to the optimum passes too.
    Solver tight(Tight(b.options));
    const SolveResult r = tight.Solve(nlp, start);
    ASSERT_TRUE(IsUsable(r.status) || r.status == SolveStatus::kMaxIterations)
        << name << ' ' << b.name << ": " << ToString(r.status);
    if (b.reaches_optimum) {
      EXPECT_LE(r.cost, best.cost * (1.0 + 1e-6) + 1e-12)
          << name << ' ' << b.name << ": " << r.cost << " against the optimum " << best.cost;
    }
    // As run, with the nodes' stops (most warm steps end after one or two
    // iterations): usable, and no worse than where it started. The gap to
    // the optimum is printed: what a step gives away for its speed.
    Solver as_run(b.options);
    const SolveResult q = as_run.Solve(nlp, start);
    ASSERT_TRUE(IsUsable(q.status)) << name << ' ' << b.name << " as run: " << ToString(q.status);
    EXPECT_LE(q.cost, start_cost * (1.0 + 1e-12))
        << name << ' ' << b.name << " as run: " << q.cost << " from " << start_cost;
    std::printf(" %s %+.1e", b.name.c_str(), (q.cost - best.cost) / best.cost);
    if (!b.reaches_optimum) std::printf(" (tight %+.1e)", (r.cost - best.cost) / best.cost);
  }
  std::printf("\n");
}

// The steps to freeze, by time, and a name for each.
struct Freeze {
  std::string name;
  std::set<long> steps;  // k of t = k δ
};

decltype(CaseOptions::on_step) Recorder(const Freeze& f, int* frozen) {
  return [f, frozen](int vehicle, double t_s, const LeastSquaresNlp& nlp, const WarmStart& start) {
    const long k = std::lround(t_s / 0.1);
    if (vehicle != 0 || f.steps.count(k) == 0) return;
    ++*frozen;
    Check(f.name + " t=" + std::to_string(t_s).substr(0, 4), nlp, start);
  };
}

CaseOptions Repeatable(double duration_s) {
  CaseOptions opt;
  opt.duration_s = duration_s;
  opt.measured_compute_delay = false;  // the same run every time
  return opt;
}

TEST(FrozenProblemsTest, WheeledLeaderOnTheCircle) {
  int frozen = 0;
  CaseOptions opt = Repeatable(15.1);
  opt.on_step = Recorder({"wheeled leader", {0, 1, 10, 50, 150}}, &frozen);
  RunWheeledCircle(opt);
  EXPECT_EQ(frozen, 5);
}

TEST(FrozenProblemsTest, FollowersWithOneTwoAndFourNeighbours) {
  for (const int n : {1, 2, 4}) {
    int frozen = 0;
    CaseOptions opt = Repeatable(5.1);
    opt.on_step = Recorder({"follower/" + std::to_string(n), {1, 5, 50}}, &frozen);
    RunFollowerOnCircle(opt, n, 0.0);
    EXPECT_EQ(frozen, 3);
  }
}

TEST(FrozenProblemsTest, FollowerFarFromItsPlace) {
  int frozen = 0;
  CaseOptions opt = Repeatable(2.1);
  opt.on_step = Recorder({"far follower/2", {0, 1, 5, 20}}, &frozen);
  RunFollowerOnCircle(opt, 2, 0.5);
  EXPECT_EQ(frozen, 4);
}

TEST(FrozenProblemsTest, HovercraftLeaderClosestToTheObstacle) {
  // A first run finds the step of least clearance; the second, identical,
  // freezes it and its neighbours in time.
  const CaseResult first = RunHovercraftObstacle(Repeatable(0.0));
  ASSERT_FALSE(first.obstacles.empty());
  const ObstacleConfig& o = first.obstacles.front();
  long closest = 0;
  double clearance = std::numeric_limits<double>::infinity();
  for (const StepRecord& s : first.log.steps) {
    const double d = (Eigen::Vector2d(s.x[HovercraftModel::kX], s.x[HovercraftModel::kY]) -
                      o.center_m).norm() - o.radius_m;
    if (d < clearance) {
      clearance = d;
      closest = std::lround(s.t_s / 0.1);
    }
  }
  std::printf("hovercraft: least clearance %.3f m at t = %.1f s\n", clearance, closest * 0.1);
  int frozen = 0;
  CaseOptions opt = Repeatable(0.0);
  opt.on_step = Recorder({"hovercraft by the obstacle", {closest - 5, closest, closest + 5}},
                         &frozen);
  RunHovercraftObstacle(opt);
  EXPECT_EQ(frozen, 3);
}

}  // namespace
}  // namespace drhc
