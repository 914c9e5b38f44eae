#include <gtest/gtest.h>

#include <cmath>

#include "common/models/integrate.h"
#include "common/rhc/neighbours.h"
#include "common/rhc/state_estimate.h"

namespace drhc {
namespace {

wire::StatePlan PlanOf(int vehicle, std::int64_t start_us, Eigen::Vector2d p0, Eigen::Vector2d v) {
  wire::StatePlan p;
  p.vehicle = static_cast<std::uint16_t>(vehicle);
  p.state_time_us = start_us;
  p.plan_start_us = start_us;
  p.plan_dt_us = 20'000;
  for (int k = 0; k <= 50; ++k) {
    const Eigen::Vector2d q = p0 + v * (0.02 * k);
    p.positions.push_back({static_cast<float>(q.x()), static_cast<float>(q.y())});
  }
  return p;
}

TEST(NodeLogicTest, NeighbourPlansAreReadAtTheirAgeAndGoStaleThenLost) {
  NeighbourTable t(0.1);
  EXPECT_EQ(t.State(1, 0), NeighbourState::kUnknown);
  t.OnStatePlan(PlanOf(1, 1'000'000, {0, 0}, {1.0, 0.5}), 1'000'100);
  // The plan is in global time: 0.25 s into it the neighbour is at 0.25 (1, 0.5).
  const Eigen::Vector2d p = *t.PositionAt(1, 1'250'000);
  EXPECT_NEAR(p.x(), 0.25, 1e-6);
  EXPECT_NEAR(p.y(), 0.125, 1e-6);
  EXPECT_NEAR(t.PositionAt(1, 5'000'000)->x(), 1.0, 1e-6);  // held after the plan's end
  EXPECT_EQ(t.State(1, 1'200'000), NeighbourState::kFresh);
  EXPECT_EQ(t.State(1, 1'350'000), NeighbourState::kStale);  // > 3 periods
  EXPECT_EQ(t.State(1, 1'600'200), NeighbourState::kLost);   // > 500 ms
  EXPECT_EQ(t.lost_events(), 1);
  EXPECT_EQ(t.State(1, 1'700'000), NeighbourState::kLost);
  EXPECT_EQ(t.lost_events(), 1);  // counted once per loss
  // An older plan arriving late changes nothing; a newer one revives it.
  t.OnStatePlan(PlanOf(1, 900'000, {5, 5}, {0, 0}), 1'700'000);
  EXPECT_EQ(t.State(1, 1'700'000), NeighbourState::kLost);
  t.OnStatePlan(PlanOf(1, 1'700'000, {2, 2}, {0, 0}), 1'700'000);
  EXPECT_EQ(t.State(1, 1'700'000), NeighbourState::kFresh);
}

TEST(NodeLogicTest, ConstantVelocityAndSigmaShiftPredictions) {
  NeighbourTable t(0.1);
  // A plan that starts at 1 s, moving at (1, 0.5) m/s; it arrives 30 ms late.
  wire::StatePlan plan = PlanOf(1, 1'000'000, {0, 0}, {1.0, 0.5});
  // The plan turns after its first segment: constant velocity ignores that.
  for (std::size_t k = 2; k < plan.positions.size(); ++k) plan.positions[k] = plan.positions[1];
  t.OnStatePlan(plan, 1'030'000);
  const Eigen::Vector2d cv = *t.PositionAt(1, 1'500'000, NeighbourPrediction::kConstantVelocity);
  EXPECT_NEAR(cv.x(), 0.5, 1e-5);
  EXPECT_NEAR(cv.y(), 0.25, 1e-5);
  // σ shift: the plan is taken to start σ = 10 ms before it arrived (at
  // 1.02 s), whatever its stamp: at 1.02 s + one sample it is at sample 1.
  const std::int64_t dt = plan.plan_dt_us;
  const Eigen::Vector2d sig =
      *t.PositionAt(1, 1'020'000 + dt, NeighbourPrediction::kSigmaShift, 10'000);
  EXPECT_NEAR(sig.x(), plan.positions[1][0], 1e-6);
  EXPECT_NEAR(sig.y(), plan.positions[1][1], 1e-6);
}

TEST(NodeLogicTest, StateEstimatePredictsFromCaptureToStepStartWithTheSentInputs) {
  const WheeledModel model;
  // The vehicle runs at constant wheel speeds under constant inputs.
  const WheeledModel::Input u(3.0, 4.0);
  const WheeledParams& p = model.params();
  const double wl = (p.a1_left * u[0] - p.a3_left) / p.a2_left;
  const double wr = (p.a1_right * u[1] - p.a3_right) / p.a2_right;
  WheeledModel::State x0;
  x0 << 1.0, 2.0, 0.3, wl, wr;
  const double v = 0.5 * p.wheel_radius_m * (wl + wr);
  const double w = p.wheel_radius_m * (wr - wl) / (2 * p.half_axle_m);
  wire::Measurement m;
  m.capture_time_us = 10'000'000;
  m.pose = {x0[0], x0[1], x0[2]};
  m.velocity = {v * std::cos(x0[2]), v * std::sin(x0[2]), w};
  Plan sent;
  sent.start_time_s = 9.9;
  sent.dt_s = 0.02;
  sent.inputs = u.transpose().replicate(50, 1);
  sent.states = Eigen::MatrixXd::Zero(51, 5);
  WheeledStateEstimator with(model, true), without(model, false);
  for (auto* e : {&with, &without}) {
    e->OnMeasurement(m);
    e->OnCommanded(sent, 9.9);
  }
  // 80 ms after the capture.
  WheeledModel::State truth = x0;
  for (int i = 0; i < 80; ++i) truth = Rk4Step(model, truth, u, 1e-3);
  const WheeledModel::State est = *with.At(10'080'000);
  EXPECT_LT((est - truth).head<3>().cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_NEAR(est[3], wl, 0.05);  // wheel speeds rebuilt from v and θ̇
  EXPECT_NEAR(est[4], wr, 0.05);
  // Uncompensated: the measurement as it is, 80 ms behind.
  EXPECT_NEAR((*without.At(10'080'000) - x0).head<3>().norm(), 0.0, 1e-9);
  EXPECT_GT((truth - x0).head<2>().norm(), 0.03);  // 80 ms at 0.45 m/s
  EXPECT_EQ(*with.measurement_age_us(10'080'000), 80'000);
}

}  // namespace
}  // namespace drhc

namespace drhc {
namespace {

// A command sent after the capture reaches the motors through the link: its
// delay, then ramping at the rate limit. The estimate follows the same path.
TEST(NodeLogicTest, StateEstimateRunsTheSentInputsThroughTheActuatorLink) {
  const WheeledModel model;
  WheeledModel::State x0;
  x0 << 1.0, 2.0, 0.0, 0.0, 0.0;  // at rest
  wire::Measurement m;
  m.capture_time_us = 10'000'000;
  m.pose = {x0[0], x0[1], x0[2]};
  auto constant = [](double start_s, double volts) {
    Plan p;
    p.start_time_s = start_s;
    p.dt_s = 0.02;
    p.inputs = Eigen::RowVector2d(volts, volts).replicate(50, 1);
    p.states = Eigen::MatrixXd::Zero(51, 5);
    return p;
  };
  const ActuatorLink link{0.015, 200.0};  // 15 ms, 200 V/s
  StateEstimator<WheeledModel> linked(model, true, link), direct(model, true);
  for (auto* e : {&linked, &direct}) {
    e->OnMeasurement(m);
    e->OnCommanded(constant(9.5, 0.0), 9.5);
    e->OnCommanded(constant(10.0, 8.0), 10.0);  // 8 V from t = 10 s
  }
  // Truth: 0 V until 10.015 s, then +0.2 V per 1 ms step up to 8 V, then 8 V.
  WheeledModel::State truth = x0, no_link = x0;
  for (int i = 0; i < 100; ++i) {
    const double v = std::clamp((i - 14) * 0.2, 0.0, 8.0);
    truth = Rk4Step(model, truth, WheeledModel::Input(v, v), 1e-3);
    no_link = Rk4Step(model, no_link, WheeledModel::Input(8.0, 8.0), 1e-3);
  }
  const WheeledModel::State est = *linked.At(10'100'000);
  EXPECT_LT((est - truth).cwiseAbs().maxCoeff(), 1e-6);
  // The direct link applies 8 V at once: a different, faster motion.
  EXPECT_LT((*direct.At(10'100'000) - no_link).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_GT(std::abs(no_link[3] - truth[3]), 1.0);  // rad/s
}

}  // namespace
}  // namespace drhc
