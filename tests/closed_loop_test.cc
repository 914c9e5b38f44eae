#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "common/rhc/reference.h"
#include "tests/harness/cases.h"
#include "tests/harness/metrics.h"

namespace drhc {
namespace {

// The closed-loop assertions use a fixed t_c of 10 ms (about five times the
// measured median step) so that a loaded test machine cannot change them.
// A fixed modeled compute delay, and, as in lockstep, no wall-clock budget:
// the run then does not depend on the machine's speed (or on an
// instrumented build's, scripts/sanitize).
CaseOptions Fixed() {
  CaseOptions opt;
  opt.measured_compute_delay = false;
  opt.fixed_compute_delay_s = 0.01;
  opt.time_budget_s = 0.0;
  return opt;
}

TEST(ClosedLoopTest, AngleRegulationSettlesBothHovercraftByFiveSeconds) {
  // (a): section 2.5, θ_r = π/2 (38) from (37).
  CaseOptions opt = Fixed();
  opt.duration_s = 8.0;
  const CaseResult r = RunAngleRegulation(opt);
  for (int v = 0; v < 2; ++v) {
    for (const StepRecord* s : r.log.Vehicle(v)) {
      if (s->t_s < 5.0) continue;
      EXPECT_NEAR(s->x[AngleModel::kTheta], std::numbers::pi / 2, 0.01)
          << "vehicle " << v << " at t = " << s->t_s;
    }
  }
}

TEST(ClosedLoopTest, WheeledCircleTracksWithinThreeCentimetres) {
  // (b): circle (76) with (66), weights (75), start (73), 30 s.
  CaseOptions opt = Fixed();
  const CaseResult r = RunWheeledCircle(opt);
  const RunMetrics m = ComputeMetrics(r.log, {WheeledModel::kX, WheeledModel::kY}, 20.0, {});
  EXPECT_LT(m.tracking_rms_window_m, 0.03);
  EXPECT_EQ(m.unusable_solves, 0);
}

TEST(ClosedLoopTest, HovercraftLeaderPassesTheObstacleAndEndsOnTheReference) {
  // (c): cost (87) along (91) past the obstacle (90).
  CaseOptions opt = Fixed();
  const CaseResult r = RunHovercraftObstacle(opt);
  const PositionIndex pos{HovercraftModel::kX, HovercraftModel::kY};
  const RunMetrics m = ComputeMetrics(r.log, pos, 0.0, r.obstacles);
  EXPECT_GT(m.min_obstacle_clearance_m, 0.0);
  EXPECT_LT(m.final_tracking_error_m, 0.05);
  // The straight line to the reference crosses the obstacle, so the leader
  // really had to go around it.
  const auto steps = r.log.Vehicle(0);
  const Eigen::Vector2d start(steps.front()->x[pos.x], steps.front()->x[pos.y]);
  const Eigen::Vector2d goal(2.5, 2.75), c(1.5, 1.25);
  const Eigen::Vector2d d = (goal - start).normalized();
  const double miss = std::abs(d.x() * (c - start).y() - d.y() * (c - start).x());
  EXPECT_LT(miss, 0.4);
}

TEST(ClosedLoopTest, SameSeedAndFixedComputeDelayRepeatExactly) {
  CaseOptions opt = Fixed();
  opt.duration_s = 3.0;
  const CaseResult a = RunWheeledCircle(opt), b = RunWheeledCircle(opt);
  ASSERT_EQ(a.log.steps.size(), b.log.steps.size());
  for (size_t i = 0; i < a.log.steps.size(); ++i) {
    EXPECT_EQ(a.log.steps[i].x, b.log.steps[i].x) << "step " << i;
  }
  opt.seed = 2;  // another seed: other true parameters, another run
  const CaseResult c = RunWheeledCircle(opt);
  EXPECT_NE(a.log.steps.back().x, c.log.steps.back().x);
}

TEST(ClosedLoopTest, FlatParameterizationTracksTheCircleWithTheNominalPlant) {
  // The flat form (N_c = 6) from a rolling start on the circle, plant equal
  // to the nominal model. (With the perturbed plant it does not yet track:
  // see docs/limits.md.)
  ControllerConfig c = WheeledFlatController({});
  // Tracking is asserted here, not speed: no wall-clock budget, so a loaded
  // machine cannot turn a slow solve into an unusable one.
  c.solver.time_budget_s = 0.0;
  auto context = [](int, double, const std::vector<Plan>&) {
    StepContext ctx;
    ctx.reference = PositionStateReference(ThesisCircle76(), WheeledModel::kNx);
    return ctx;
  };
  ClosedLoopConfig lc;
  lc.duration_s = 20.0;
  lc.measured_compute_delay = false;
  lc.fixed_compute_delay_s = 0.01;
  ClosedLoop<WheeledModel, FlatWheeledPolicy> loop(lc, context);
  loop.AddVehicle(WheeledModel(WheeledParams{}, Friction::kDiscontinuous), WheeledModel(), c,
                  Circle76RollingStart());
  const ClosedLoopLog log = loop.Run();
  const RunMetrics m = ComputeMetrics(log, {WheeledModel::kX, WheeledModel::kY}, 10.0, {});
  EXPECT_LT(m.tracking_rms_window_m, 0.01);
  EXPECT_EQ(m.unusable_solves, 0);
}

TEST(ClosedLoopTest, ControllerFallsBackThenGoesNeutralWhenSolvesFail) {
  CaseOptions opt;
  ControllerConfig c = WheeledCircleController(opt);
  c.solver.time_budget_s = 0.0;  // the good solves must not depend on the machine's speed
  RhcController<WheeledModel> ok(WheeledModel(), c);
  StepContext ctx;
  ctx.reference = PositionStateReference(ThesisCircle76(), WheeledModel::kNx);
  WheeledModel::State x0;
  x0 << 2.051, 0.815, 0, 0, 0;
  // With no plan yet, a failed solve gives neutral at once.
  c.solver.time_budget_s = 1e-9;
  RhcController<WheeledModel> starved(WheeledModel(), c);
  const StepResult first = starved.Step(0.0, x0, ctx);
  EXPECT_FALSE(IsUsable(first.solve.status));
  EXPECT_TRUE(first.neutral);
  EXPECT_EQ(first.plan.InputAt(0.0).norm(), 0.0);
  // After a good plan, failures keep that plan twice, then go neutral.
  const StepResult good = ok.Step(0.0, x0, ctx);
  ASSERT_TRUE(IsUsable(good.solve.status));
  ASSERT_FALSE(good.fallback);
  EXPECT_GT(good.plan.InputAt(0.05).norm(), 0.0);
  ok.set_time_budget_s(1e-9);
  for (int k = 1; k <= 2; ++k) {
    const StepResult r = ok.Step(0.1 * k, x0, ctx);
    EXPECT_TRUE(r.fallback) << "step " << k;
    EXPECT_FALSE(r.neutral) << "step " << k;
    EXPECT_EQ(r.plan.InputAt(0.1 * k), good.plan.InputAt(0.1 * k));  // previous plan, shifted
  }
  const StepResult third = ok.Step(0.3, x0, ctx);
  EXPECT_TRUE(third.neutral);
  EXPECT_EQ(third.plan.InputAt(0.3).norm(), 0.0);
  // It recovers as soon as solves succeed again.
  ok.set_time_budget_s(0.05);
  const StepResult back = ok.Step(0.4, x0, ctx);
  EXPECT_TRUE(IsUsable(back.solve.status));
  EXPECT_FALSE(back.neutral);
  EXPECT_EQ(ok.consecutive_failures(), 0);
}

// A solve cut short by the iteration limit whose last iterate costs less
// than its start is applied (a real-time iteration), where it used to give
// neutral with no plan yet, or the previous plan (one whose budget left it at
// its start, no descent, still does: ControllerFallsBackThenGoesNeutral...).
TEST(ClosedLoopTest, ASolveCutShortThatDescendedIsApplied) {
  CaseOptions opt;
  ControllerConfig c = WheeledCircleController(opt);
  c.solver.time_budget_s = 0.0;
  c.solver.max_iterations = 2;  // far too few to converge from rest
  RhcController<WheeledModel> short_of_iterations(WheeledModel(), c);
  StepContext ctx;
  ctx.reference = PositionStateReference(ThesisCircle76(), WheeledModel::kNx);
  WheeledModel::State x0;
  x0 << 2.051, 0.815, 0, 0, 0;
  const StepResult first = short_of_iterations.Step(0.0, x0, ctx);
  ASSERT_EQ(first.solve.status, SolveStatus::kMaxIterations);
  EXPECT_FALSE(first.neutral);
  EXPECT_FALSE(first.fallback);
  EXPECT_GT(first.plan.InputAt(0.05).norm(), 0.0);
  EXPECT_EQ(short_of_iterations.consecutive_failures(), 0);
  // The next step goes on from it.
  const StepResult second = short_of_iterations.Step(0.1, x0, ctx);
  EXPECT_FALSE(second.neutral);
  c.solver.max_iterations = 1000;
  RhcController<WheeledModel> converged(WheeledModel(), c);
  const StepResult full = converged.Step(0.0, x0, ctx);
  ASSERT_TRUE(IsUsable(full.solve.status));
  EXPECT_LT(full.solve.cost, first.solve.cost);  // two iterations are not the optimum
  std::printf("cut short after 2 iterations: cost %.4f; converged in %d: %.4f\n",
              first.solve.cost, full.solve.iterations, full.solve.cost);
}

TEST(ClosedLoopTest, CsvHasAHeaderAndOneRowPerStep) {
  CaseOptions opt;
  opt.duration_s = 1.0;
  const CaseResult r = RunAngleRegulation(opt);
  std::ostringstream out;
  WriteCsv(r.log, out);
  std::istringstream in(out.str());
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("t_s,vehicle,r,theta,ref_r,ref_theta,F,solve_ms", 0), 0u) << line;
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 20);  // 10 steps × 2 vehicles
}

}  // namespace
}  // namespace drhc
