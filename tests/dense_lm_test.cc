// The dense backend (common/solver/dense_lm.h) against closed forms and
// against Ipopt at a tight tolerance on the project's own RHC problems: the
// wheeled leader, followers with 1, 2 and 4 neighbours, a follower far from
// its place, the hovercraft leader by the obstacle, each cold and warm.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/models/perturb.h"
#include "common/rhc/controller.h"
#include "common/rhc/presets.h"
#include "common/rhc/reference.h"
#include "common/solver/dense_lm.h"
#include "tests/harness/cases.h"
#include "tests/test_nlps.h"

namespace drhc {
namespace {

using testing::BoxedDistance;
using testing::Rosenbrock;

// Rosenbrock boxed to p1 ≤ 0.5: the bounded minimum is (0.5, 0.25), cost 0.25.
const Rosenbrock kBoxedRosenbrock(0.5);

class OneConstraint : public BoxedDistance {
 public:
  OneConstraint() : BoxedDistance(Eigen::Vector2d(0, 0), Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1)) {}
  int num_constraints() const override { return 1; }
};

SolverOptions Dense() {
  SolverOptions o;
  o.backend = SolverBackend::kDenseLm;
  o.time_budget_s = 0.0;
  return o;
}

TEST(DenseLmTest, ReachesTheClosedFormOptimumOfABoxedProblem) {
  const BoxedDistance nlp(Eigen::Vector3d(2.0, -3.0, 0.5), Eigen::Vector3d::Constant(-1),
                          Eigen::Vector3d::Constant(1));
  SolverOptions o = Dense();
  o.lm_relative_decrease = 1e-15;
  Solver s(o);
  const SolveResult r = s.Solve(nlp, {Eigen::Vector3d::Zero(), {}, {}, {}});
  ASSERT_EQ(r.status, SolveStatus::kSuccess);
  EXPECT_LT((r.solution.p - Eigen::Vector3d(1.0, -1.0, 0.5)).norm(), 1e-9);
  EXPECT_NEAR(r.cost, 1.0 + 4.0, 1e-9);
}

TEST(DenseLmTest, FindsTheBoundedMinimumOfRosenbrock) {
  SolverOptions o = Dense();
  o.lm_relative_decrease = 1e-14;
  Solver s(o);
  const SolveResult r = s.Solve(kBoxedRosenbrock, {Eigen::Vector2d(-1.2, 1.0), {}, {}, {}});
  ASSERT_TRUE(IsUsable(r.status)) << ToString(r.status);
  EXPECT_NEAR(r.solution.p[0], 0.5, 1e-6);
  EXPECT_NEAR(r.solution.p[1], 0.25, 1e-6);
  EXPECT_NEAR(r.cost, 0.25, 1e-8);
}

TEST(DenseLmTest, RefusesGeneralConstraintsAndWrongSizesAsStatuses) {
  Solver s(Dense());
  EXPECT_EQ(s.Solve(OneConstraint(), {Eigen::Vector2d::Zero(), {}, {}, {}}).status,
            SolveStatus::kInvalidProblem);
  EXPECT_EQ(s.Solve(kBoxedRosenbrock, {Eigen::Vector3d::Zero(), {}, {}, {}}).status,
            SolveStatus::kInvalidProblem);
}

TEST(DenseLmTest, ReportsAnIterationLimitAsAStatus) {
  SolverOptions o = Dense();
  o.lm_max_iterations = 1;
  o.lm_relative_decrease = 0.0;
  Solver s(o);
  const SolveResult r = s.Solve(kBoxedRosenbrock, {Eigen::Vector2d(-1.2, 1.0), {}, {}, {}});
  EXPECT_EQ(r.status, SolveStatus::kMaxIterations);
  EXPECT_EQ(r.iterations, 1);
}

// Tight stops for both backends: each solve goes to its optimum.
SolverOptions Tight(SolverBackend b) {
  SolverOptions o;
  o.backend = b;
  o.time_budget_s = 0.0;
  o.max_iterations = 3000;
  // Ipopt's scaled NLP error: 1e-8 is as far as it gets on every case here
  // (at 1e-10 the far follower runs into the iteration limit).
  o.tolerance = 1e-8;
  o.acceptable_tolerance = 1e-8;
  o.acceptable_iterations = 0;
  o.lm_relative_decrease = 1e-15;
  o.lm_cold_relative_decrease = 1e-15;
  o.lm_gradient_tolerance = 1e-13;
  return o;
}

// The costs of two steps (cold at t = 0, warm at t = δ from the first plan's
// state there) with each backend; the dense one must be as low as Ipopt's.
template <class Model>
void ExpectSameOptima(const std::string& name, const Model& model, ControllerConfig c,
                      const typename Model::State& x0, const StepContext& ctx) {
  std::vector<double> cost[2];
  for (const SolverBackend b : {SolverBackend::kIpopt, SolverBackend::kDenseLm}) {
    c.solver = Tight(b);
    RhcController<Model> controller(model, c);
    typename Model::State x = x0;
    for (int k = 0; k < 2; ++k) {
      const StepResult r = controller.Step(k * c.period_s, x, ctx);
      ASSERT_TRUE(IsUsable(r.solve.status)) << name << ' ' << ToString(b) << " step " << k << ": "
                                            << ToString(r.solve.status);
      cost[static_cast<int>(b)].push_back(r.solve.cost);
      const int row = static_cast<int>(std::lround(c.period_s / r.plan.dt_s));
      x = r.plan.states.row(row).transpose();
    }
  }
  for (int k = 0; k < 2; ++k) {
    const double ipopt = cost[0][static_cast<std::size_t>(k)];
    const double dense = cost[1][static_cast<std::size_t>(k)];
    EXPECT_LE(dense, ipopt * (1.0 + 1e-6) + 1e-12)
        << name << " step " << k << ": dense " << dense << " against Ipopt " << ipopt;
  }
}

TEST(DenseLmTest, MatchesIpoptOnTheWheeledLeader) {
  StepContext ctx;
  ctx.reference = PositionStateReference(ThesisCircle76(), WheeledModel::kNx);
  const WheeledModel::State start73 = (WheeledModel::State() << 2.051, 0.815, 0, 0, 0).finished();
  ExpectSameOptima("wheeled leader at (73)", WheeledModel(), WheeledCircleController(), start73,
                   ctx);
  const WheeledModel::State on_circle =
      (WheeledModel::State() << 2.35, 1.2, std::numbers::pi / 2, 13.0, 17.0).finished();
  ExpectSameOptima("wheeled leader on the circle", WheeledModel(), WheeledCircleController(),
                   on_circle, ctx);
}

// From rest at (77), 0.32 m off the circle, the leader's first problem has
// several minima (0.126, 0.159, 0.306, 0.373 and 0.410 from random starts).
// From the cold guess (zero inputs) Ipopt reaches the lowest and projected
// Levenberg-Marquardt the third; the controller's cold starts
// (ControllerConfig::cold_starts, 5 on dense_lm by default) take it to the
// lowest as well.
TEST(DenseLmTest, ColdStartsTakeTheLeaderAtRestTo77sLowestMinimum) {
  StepContext ctx;
  ctx.reference = PositionStateReference(ThesisCircle76(), WheeledModel::kNx);
  const WheeledModel::State at77 = (WheeledModel::State() << 2.37, 0.88, 0, 0, 0).finished();
  ExpectSameOptima("wheeled leader at rest at (77)", WheeledModel(), WheeledCircleController(),
                   at77, ctx);
  ControllerConfig c = WheeledCircleController();
  c.solver = Tight(SolverBackend::kDenseLm);
  c.cold_starts = 1;
  RhcController<WheeledModel> one(WheeledModel(), c);
  c.cold_starts = 0;
  RhcController<WheeledModel> five(WheeledModel(), c);
  const StepResult r1 = one.Step(0.0, at77, ctx), r5 = five.Step(0.0, at77, ctx);
  ASSERT_TRUE(IsUsable(r1.solve.status) && IsUsable(r5.solve.status));
  EXPECT_GT(r1.solve.cost, 2.0 * r5.solve.cost);  // 0.306 against 0.126
  EXPECT_GT(r5.solve.iterations, r1.solve.iterations);  // the guesses' iterations add up
}

TEST(DenseLmTest, MatchesIpoptOnFollowersWithOneTwoAndFourNeighbours) {
  for (const int n : {1, 2, 4}) {
    const FollowerGeometry g = FollowerOnCircle(n);
    StepContext ctx;
    ctx.neighbours = g.neighbours;
    const Eigen::Vector2d slot = g.slot(0.0);
    WheeledModel::State x;
    x << slot.x(), slot.y(), std::numbers::pi / 2 - 0.2, 13.0, 17.0;
    ExpectSameOptima("follower/" + std::to_string(n), WheeledModel(),
                     WheeledFollowerController(g.r_ij), x, ctx);
    // Far from its place: 0.6 m off, at rest, facing away.
    WheeledModel::State far;
    far << slot.x() + 0.6, slot.y() - 0.3, -std::numbers::pi / 2, 0.0, 0.0;
    ExpectSameOptima("far follower/" + std::to_string(n), WheeledModel(),
                     WheeledFollowerController(g.r_ij), far, ctx);
  }
}

TEST(DenseLmTest, MatchesIpoptOnTheHovercraftLeaderByTheObstacle) {
  StepContext ctx;
  ctx.reference = PositionStateReference(ThesisLine91(), HovercraftModel::kNx, HovercraftModel::kX,
                                         HovercraftModel::kY);
  // Moving towards the reference with the obstacle (1.5, 1.25), R 0.4, ahead.
  HovercraftModel::State x;
  x << 0.2, 0.0, 0.0, 0.9, 0.8, 0.65;
  ExpectSameOptima("hovercraft by the obstacle", HovercraftModel(), HovercraftObstacleController(),
                   x, ctx);
}

}  // namespace
}  // namespace drhc
