// The centralized problem: its Jacobian is exact, its cost is the sum of the
// vehicles' own costs (the decentralized terms and weights, each follower's
// formation term against its neighbour's trajectory), and its controller
// holds a formation.
#include <gtest/gtest.h>

#include <random>

#include "common/rhc/centralized.h"
#include "common/rhc/presets.h"
#include "common/rhc/reference.h"
#include "tests/test_util.h"

namespace drhc {
namespace {

using testing::NumericJacobian;
using testing::RelativeError;

constexpr PositionIndex kPos = ModelLayout<WheeledModel>::kPos;

// A leader on (76) and two followers (2 keeps r to 1; 3 to 1 and 2).
std::vector<CentralizedMember<WheeledModel>> Triangle() {
  std::vector<CentralizedMember<WheeledModel>> m(3);
  m[0].controller = WheeledCircleController();
  m[0].reference = PositionStateReference(ThesisCircle76(), WheeledModel::kNx, kPos.x, kPos.y);
  m[1].controller = WheeledFollowerController({0.1});
  m[1].neighbours = {0};
  m[2].controller = WheeledFollowerController({0.1, 0.1});
  m[2].neighbours = {0, 1};
  // No wall-clock budget: a slow (or instrumented) build must reach the same answers.
  for (auto& v : m) v.controller.solver.time_budget_s = 0.0;
  return m;
}

std::vector<WheeledModel::State> TriangleStates() {
  std::vector<WheeledModel::State> x(3);
  x[0] << 2.37, 0.88, 1.5, 0.0, 0.0;
  x[1] << 2.30, 0.80, 1.4, 1.0, 1.0;
  x[2] << 2.40, 0.78, 1.6, 0.0, 2.0;
  return x;
}

TEST(CentralizedTest, JointJacobianMatchesFiniteDifferences) {
  std::vector<std::unique_ptr<ShootingParameterization<WheeledModel>>> params;
  std::vector<std::unique_ptr<CostTermSet>> costs;
  std::vector<std::unique_ptr<RhcProblem>> problems;
  std::vector<const RhcProblem*> members;
  const auto m = Triangle();
  const auto x = TriangleStates();
  for (int v = 0; v < 3; ++v) {
    params.push_back(std::make_unique<ShootingParameterization<WheeledModel>>(
        WheeledModel(), m[v].controller.horizon));
    params.back()->set_initial_state(x[v], 1.0);
    costs.push_back(std::make_unique<CostTermSet>(m[v].controller.cost, WheeledModel::kNx,
                                                  WheeledModel::kNu, kPos, WheeledModel::kTheta));
    problems.push_back(std::make_unique<RhcProblem>(params.back().get(), costs.back()->terms()));
    members.push_back(problems.back().get());
  }
  // The edges of Triangle(), with both terminal forms, a displacement edge,
  // and an angle difference edge (33) (on x: a wheeled vehicle has no lone
  // angle).
  const std::vector<JointEdge> edges = {
      {1, 0, 0.1, 10, 10, 1, false},
      {2, 0, 0.1, 10, 10, 3, true},
      {2, 1, 0.12, 5, 0, 1, true},
      {2, 1, 0.1, 4, 6, 2, false, false, Eigen::Vector2d(0.05, -0.0866)},
      {1, 2, 0.05, 3, 2, 1, true, true}};
  for (int v = 0; v < 3; ++v) {
    StepContext ctx;
    ctx.reference = m[0].reference;
    for (std::size_t e = 0; e < m[v].neighbours.size(); ++e) {
      ctx.neighbours.push_back([](double) { return Eigen::Vector2d(2.0, 1.0); });
    }
    costs[v]->Update(1.0, 0.02, 50, ctx);
    costs[v]->SwitchOffFormation();
  }
  JointRhcProblem joint(members, edges, kPos);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-4.0, 4.0);
  Eigen::VectorXd p(joint.num_variables());
  for (int i = 0; i < p.size(); ++i) p[i] = U(rng);
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  joint.Residuals(p, &r, &J);
  ASSERT_EQ(r.size(), joint.num_residuals());
  const auto numeric = [&] {  // central differences of the residuals at p
    return NumericJacobian(
        [&](const Eigen::VectorXd& q) {
          Eigen::VectorXd out;
          joint.Residuals(q, &out, nullptr);
          return out;
        },
        p);
  };
  EXPECT_LT(RelativeError(J, numeric()), 1e-5);
  // The block normal matrix is the dense JᵀJ.
  Eigen::MatrixXd blocks;
  joint.NormalMatrix(J, &blocks);
  const Eigen::MatrixXd dense = J.transpose() * J;
  EXPECT_LT(RelativeError(blocks, dense), 1e-12);
  Eigen::VectorXd jtr;
  joint.TransposeTimes(J, r, &jtr);
  EXPECT_LT(RelativeError(jtr, J.transpose() * r), 1e-12);
  // The difference edge's stage rows are p_1 − p_2 + r_12, scaled (the
  // members' samples are p's again after this evaluation).
  joint.Residuals(p, &r, nullptr);
  const int last = joint.num_residuals() - 51;  // its 50 stage rows and 1 terminal
  EXPECT_NEAR(r[last + 49], std::sqrt(3 * 0.02) * (members[1]->samples().x[50][kPos.x] -
                                                   members[2]->samples().x[50][kPos.x] + 0.05),
              1e-12);
  // Edge 0 switched off: its rows and its Jacobian blocks are zero, in the J
  // that held its values, and the rest is unchanged.
  joint.set_edge_active(0, false);
  Eigen::VectorXd r_off;
  joint.Residuals(p, &r_off, &J);
  int start = 0;
  for (int v = 0; v < 3; ++v) start += members[v]->num_residuals();
  const int rows0 = 51;  // edge 0: 50 stage rows and its terminal row
  EXPECT_EQ(r_off.segment(start, rows0).norm(), 0.0);
  EXPECT_EQ(J.middleRows(start, rows0).norm(), 0.0);
  EXPECT_EQ((r_off - r).head(start).norm(), 0.0);
  EXPECT_EQ((r_off - r).tail(r.size() - start - rows0).norm(), 0.0);
  EXPECT_LT(RelativeError(J, numeric()), 1e-5);
}

TEST(CentralizedTest, JointCostIsTheSumOfTheVehiclesCosts) {
  // At any joint decision vector, the joint cost equals the sum of every
  // vehicle's decentralized cost with each neighbour predicted exactly as
  // the joint trajectory has it: the same terms and weights, coupled. The
  // heading alignment is off here: it reads a neighbour's motion as data
  // (from the previous joint plan), not from p.
  auto m = Triangle();
  for (auto& v : m) v.controller.cost.heading_weight = 0.0;
  // Vehicle 3's edge to 2 in the displacement form (FormationTerm's offset).
  m[2].controller.cost.formation[1].offset_m = Eigen::Vector2d(0.05, -0.0866);
  const auto x = TriangleStates();
  CentralizedController<WheeledModel> central(m);
  std::vector<StepResult> out;
  central.Step(1.0, x, &out);  // sets the states and terms of this step
  ASSERT_TRUE(IsUsable(out[0].solve.status)) << ToString(out[0].solve.status);
  const JointRhcProblem& joint = central.problem();
  Eigen::VectorXd p(joint.num_variables());
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-3.0, 3.0);
  for (int i = 0; i < p.size(); ++i) p[i] = U(rng);

  // Each vehicle's predicted trajectory at p.
  std::vector<Plan> plans(3);
  for (int v = 0; v < 3; ++v) {
    ShootingParameterization<WheeledModel> param(WheeledModel(), m[v].controller.horizon);
    param.set_initial_state(x[v], 1.0);
    TrajectorySamples s;
    param.Evaluate(p.segment(joint.offset(v), joint.size(v)), false, &s);
    plans[v].start_time_s = s.start_time_s;
    plans[v].dt_s = s.dt_s;
    plans[v].states.resize(s.num_stages() + 1, WheeledModel::kNx);
    for (int k = 0; k <= s.num_stages(); ++k) plans[v].states.row(k) = s.x[k].transpose();
  }
  double sum = 0.0;
  for (int v = 0; v < 3; ++v) {
    ShootingParameterization<WheeledModel> param(WheeledModel(), m[v].controller.horizon);
    param.set_initial_state(x[v], 1.0);
    CostTermSet costs(m[v].controller.cost, WheeledModel::kNx, WheeledModel::kNu, kPos,
                      WheeledModel::kTheta);
    StepContext ctx;
    ctx.reference = m[v].reference;
    for (const int j : m[v].neighbours) {
      ctx.neighbours.push_back([&plans, j](double t) {
        const Eigen::VectorXd s = plans[j].StateAt(t);
        return Eigen::Vector2d(s[kPos.x], s[kPos.y]);
      });
    }
    const HorizonConfig& h = m[v].controller.horizon;
    costs.Update(1.0, h.horizon_s / h.interpolation_points, h.interpolation_points, ctx);
    const RhcProblem own(&param, costs.terms());
    sum += own.Cost(p.segment(joint.offset(v), joint.size(v)));
  }
  EXPECT_NEAR(joint.Cost(p), sum, 1e-9 * std::max(1.0, sum));
}

TEST(CentralizedTest, HoldsATriangleOnTheCircle) {
  // The joint controller against its own model, 10 s from a spread start:
  // every edge within 1 cm of its r_ij at the end.
  CentralizedController<WheeledModel> central(Triangle());
  auto x = TriangleStates();
  const WheeledModel plant;
  std::vector<StepResult> out;
  for (int k = 0; k < 100; ++k) {
    const double t = k * 0.1;
    central.Step(t, x, &out);
    for (int v = 0; v < 3; ++v) {
      ASSERT_FALSE(out[v].neutral) << "step " << k;
      for (int i = 0; i < 100; ++i) {  // 0.1 s of 1 ms RK4 steps on the plan's inputs
        const double ti = t + i * 1e-3;
        x[v] = Rk4Step(plant, x[v], out[v].plan.InputAt(ti), 1e-3);
      }
    }
  }
  const auto d = [&](int a, int b) { return (x[a].head<2>() - x[b].head<2>()).norm(); };
  EXPECT_NEAR(d(1, 0), 0.1, 0.01);
  EXPECT_NEAR(d(2, 0), 0.1, 0.01);
  EXPECT_NEAR(d(2, 1), 0.1, 0.01);
}

TEST(CentralizedTest, AStepSolvedAheadStartsWarmAndPlansNoWorseThanAColdStep) {
  // Prime solves step 0's joint problem ahead: step 0 then re-solves from
  // that optimum, in a few iterations, to a cost no higher than a cold step
  // 0's (the cold solve stops at the solver's tolerance, the primed one goes
  // on from there), and reports a step of its own. The heading alignment is
  // off: it reads the neighbours' last joint plan, which the prime makes, so
  // with it the two steps would solve different problems.
  auto m = Triangle();
  for (auto& v : m) v.controller.cost.heading_weight = 0.0;
  const auto x = TriangleStates();
  CentralizedController<WheeledModel> cold(m), primed(m);
  std::vector<StepResult> a, b;
  cold.Step(0.0, x, &a);
  ASSERT_TRUE(primed.Prime(0.0, x));
  primed.Step(0.0, x, &b);
  ASSERT_TRUE(IsUsable(a[0].solve.status) && IsUsable(b[0].solve.status));
  std::printf("cold step: %d iterations, cost %.9g; primed: %d, cost %.9g\n",
              a[0].solve.iterations, a[0].solve.cost, b[0].solve.iterations, b[0].solve.cost);
  EXPECT_GT(a[0].solve.iterations, 5);
  EXPECT_LE(b[0].solve.iterations, 2);
  EXPECT_LE(b[0].solve.cost, a[0].solve.cost * (1 + 1e-6));
  for (int v = 0; v < 3; ++v) {
    EXPECT_FALSE(b[v].fallback || b[v].neutral);
    // Where the first period's inputs take it: the same to 1 mm.
    const Eigen::VectorXd at_a = a[v].plan.StateAt(0.1), at_b = b[v].plan.StateAt(0.1);
    EXPECT_LT((at_a - at_b).head<2>().norm(), 1e-3) << "vehicle " << v;
  }
}

}  // namespace
}  // namespace drhc
