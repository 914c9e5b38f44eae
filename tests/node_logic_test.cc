#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "common/models/integrate.h"
#include "common/node/neighbourhood.h"
#include "common/node/neighbours.h"
#include "common/rhc/presets.h"
#include "common/node/state_estimate.h"
#include "common/sim/radio.h"
#include "common/sim/vision.h"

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

// A vehicle's plan as its node shares it (fleet.mode neighbourhood: with
// its inputs).
wire::StatePlan SharedPlanOf(int vehicle, const Eigen::VectorXd& x, const Plan& plan) {
  wire::StatePlan p;
  p.vehicle = static_cast<std::uint16_t>(vehicle);
  p.state_time_us = p.plan_start_us = std::llround(plan.start_time_s * 1e6);
  p.state.assign(x.data(), x.data() + x.size());
  p.plan_dt_us = static_cast<std::uint32_t>(std::llround(plan.dt_s * 1e6));
  for (Eigen::Index k = 0; k < plan.states.rows(); ++k) {
    p.positions.push_back({static_cast<float>(plan.states(k, WheeledModel::kX)),
                           static_cast<float>(plan.states(k, WheeledModel::kY))});
  }
  p.num_inputs = WheeledModel::kNu;
  for (Eigen::Index k = 0; k < plan.inputs.rows(); ++k) {
    for (int i = 0; i < WheeledModel::kNu; ++i) p.inputs.push_back(static_cast<float>(plan.inputs(k, i)));
  }
  return p;
}

// The first approach's node (24)-(27): it predicts its neighbour's state
// from the neighbour's shared state and inputs, estimates its plan, and
// measures ε (25) against the plan the neighbour then shares: zero for the
// estimate itself, positive for the leader's own (which ignores the follower).
TEST(NodeLogicTest, NeighbourhoodSolverEstimatesItsNeighbourAndMeasuresTheMismatch) {
  FleetVehicle leader, follower;
  leader.id = 1;
  leader.reference = ReferenceSpec{};  // circle76
  leader.controller = WheeledCircleController();
  follower.id = 2;
  follower.role = Role::kFollower;
  follower.neighbours = {{1, 0.1, 1.0}};
  follower.controller = WheeledFollowerController({0.1});
  for (FleetVehicle* v : {&leader, &follower}) v->controller.solver.time_budget_s = 0.0;
  RhcController<WheeledModel> own(WheeledModel(), leader.controller);  // the leader's node
  NeighbourhoodSolver<WheeledModel> joint(follower, {leader});
  ASSERT_EQ(joint.size(), 2);
  NeighbourTable table(0.1);
  WheeledModel::State xl, xf;
  xl << 2.37, 0.88, 1.5, 0.0, 0.0;
  xf << 2.30, 0.85, 1.5, 0.0, 0.0;
  StepContext lctx;
  lctx.reference = PositionStateReference(MakeReference(*leader.reference), WheeledModel::kNx,
                                          WheeledModel::kX, WheeledModel::kY);
  StepResult mine;
  std::vector<MismatchSample> eps;
  // t = 0: the leader plans and shares; the follower steps at 0.1 s.
  const StepResult l0 = own.Step(0.0, xl, lctx);
  table.OnStatePlan(SharedPlanOf(1, xl, l0.plan), 1000);
  joint.Step(0.1, xf, table, {true}, &mine, &eps);
  EXPECT_TRUE(eps.empty());  // no estimate yet to compare
  ASSERT_TRUE(IsUsable(mine.solve.status));
  // Its estimate starts where the leader's own plan says it is at 0.1 s:
  // the leader's state moved on with the inputs it planned.
  const Plan& est = joint.estimate(1);
  EXPECT_NEAR(est.start_time_s, 0.1, 1e-12);
  const Eigen::VectorXd at = l0.plan.StateAt(0.1);
  EXPECT_LT((est.states.row(0).transpose() - at).norm(), 1e-4);
  // The leader's own plan from 0.1 s (it tracks its reference alone): ε > 0
  // against the follower's estimate of it, and (27)'s bound is finite.
  const WheeledModel::State xl1 = at;
  const StepResult l1 = own.Step(0.1, xl1, lctx);
  table.OnStatePlan(SharedPlanOf(1, xl1, l1.plan), 101'000);
  joint.Step(0.2, xf, table, {true}, &mine, &eps);
  ASSERT_EQ(eps.size(), 1u);
  EXPECT_EQ(eps[0].neighbour, 1);
  EXPECT_GT(eps[0].epsilon, 1e-8);
  EXPECT_TRUE(std::isfinite(eps[0].bound));
  EXPECT_GT(eps[0].bound, 0.0);
  // A leader that shares exactly the follower's estimate of it: ε ≈ 0 (the
  // plan's floats).
  const Plan est2 = joint.estimate(1);
  table.OnStatePlan(SharedPlanOf(1, est2.states.row(0).transpose(), est2), 201'000);
  eps.clear();
  joint.Step(0.3, xf, table, {true}, &mine, &eps);
  ASSERT_EQ(eps.size(), 1u);
  EXPECT_LT(eps[0].epsilon, 1e-9);
  EXPECT_TRUE(eps[0].held());
  // A neighbour not heard (LOST) is not measured, and its edge is off: the
  // follower's plan then is its own terms' alone, so it differs.
  eps.clear();
  StepResult alone;
  joint.Step(0.4, xf, table, {false}, &alone, &eps);
  EXPECT_TRUE(eps.empty());
  joint.Step(0.4, xf, table, {true}, &mine, &eps);
  EXPECT_GT((alone.plan.states - mine.plan.states).norm(), 1e-3);
}

TEST(NodeLogicTest, NeighbourPlansAreReadAtTheirAgeAndGoStaleThenLost) {
  NeighbourTable t(0.1);
  EXPECT_EQ(t.State(1, 0), NeighbourState::kUnknown);
  t.OnStatePlan(PlanOf(1, 1'000'000, {0, 0}, {1.0, 0.5}), 1'000'100);
  // The plan is in global time: 0.25 s into it the neighbour is at 0.25 (1, 0.5).
  const Eigen::Vector2d p = *t.PositionAt(1, 1'250'000);
  EXPECT_NEAR(p.x(), 0.25, 1e-6);
  EXPECT_NEAR(p.y(), 0.125, 1e-6);
  // Past the plan's end (2 s) it goes on at the plan's last velocity.
  EXPECT_NEAR(t.PositionAt(1, 5'000'000)->x(), 4.0, 1e-5);
  EXPECT_NEAR(t.PositionAt(1, 5'000'000)->y(), 2.0, 1e-5);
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
  // σ shift (88) reads the plan by its own stamp, as a shared plan: one
  // sample after its start it is at sample 1, however late it arrived.
  const std::int64_t dt = plan.plan_dt_us;
  for (const auto mode : {NeighbourPrediction::kSigmaShift, NeighbourPrediction::kSharedPlan}) {
    const Eigen::Vector2d sig = *t.PositionAt(1, 1'000'000 + dt, mode);
    EXPECT_NEAR(sig.x(), plan.positions[1][0], 1e-6);
    EXPECT_NEAR(sig.y(), plan.positions[1][1], 1e-6);
  }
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

// A plan that holds (a, b) V for 50 samples of 20 ms from t_us, as the
// node's estimator takes it, and the Command that carries it to the radio.
std::pair<Plan, wire::Command> HeldPlan(std::int64_t t_us, double a, double b) {
  Plan p;
  p.start_time_s = t_us * 1e-6;
  p.dt_s = 0.02;
  p.inputs = Eigen::RowVector2d(a, b).replicate(50, 1);
  p.states = Eigen::MatrixXd::Zero(51, 5);
  wire::Command c;
  c.vehicle = 1;
  c.start_us = t_us;
  c.dt_us = 20'000;
  c.num_inputs = 2;
  for (int k = 0; k < 50; ++k) {
    c.inputs.insert(c.inputs.end(), {static_cast<float>(a), static_cast<float>(b)});
  }
  return {p, c};
}

// A radio plays nothing until its K-th Command (K = 3) and goes to neutral
// T_cmd (0.25 s) after the last: a node that sends six Commands, falls
// silent for 0.5 s and sends four more drives its vehicle from 0.2 s to
// 0.76 s and from 1.2 s on. The estimate that models the radio's arming
// and timeout follows a real RadioChannel (50 Hz frames, 5 ms latency, the
// D/A's steps and rate limit); one that takes every Command as played does
// not.
TEST(NodeLogicTest, StateEstimateKnowsTheRadioArmsAtItsKthCommandAndTimesOut) {
  const WheeledModel model;
  RadioConfig rc;
  rc.neutral_v = Eigen::VectorXd::Zero(2);
  RadioChannel radio(rc);
  constexpr double kLatencyS = 0.005;
  const ActuatorLink naive{kLatencyS + 0.5 / rc.frame_hz, rc.rate_limit_v_per_s};
  ActuatorLink armed = naive;
  armed.commands_to_arm = rc.valid_commands_to_arm;
  armed.command_timeout_s = rc.command_timeout_s;
  StateEstimator<WheeledModel> knows(model, true, armed), takes_all(model, true, naive);
  WheeledModel::State x = WheeledModel::State::Zero();  // at rest at the origin
  wire::Measurement m;
  m.capture_time_us = 0;
  m.pose = {0.0, 0.0, 0.0};
  for (auto* e : {&knows, &takes_all}) e->OnMeasurement(m);

  std::vector<std::int64_t> sends_us;
  for (int n = 0; n < 6; ++n) sends_us.push_back(n * 100'000);
  for (int n = 0; n < 4; ++n) sends_us.push_back(1'000'000 + n * 100'000);
  std::size_t next = 0;
  std::vector<std::pair<std::int64_t, wire::Command>> pending;  // arrival (µs), Command
  Eigen::VectorXd out = rc.neutral_v;
  double worst_knows = 0, worst_takes_all = 0;  // m, position error at each 10 ms
  for (std::int64_t t = 0; t <= 1'500'000; t += 1000) {
    if (next < sends_us.size() && sends_us[next] == t) {
      const double volts = 3.0 + static_cast<double>(next % 4);  // 3-6 V on both wheels
      const auto [p, c] = HeldPlan(t, volts, volts);
      for (auto* e : {&knows, &takes_all}) e->OnCommanded(p, t * 1e-6, t * 1e-6);
      pending.push_back({t + std::llround(kLatencyS * 1e6), c});
      ++next;
    }
    while (!pending.empty() && pending.front().first <= t) {
      ASSERT_TRUE(radio.OnCommand(pending.front().second, t));
      pending.erase(pending.begin());
    }
    if (t % 20'000 == 0) out = radio.Frame(t);
    if (t % 10'000 == 0) {
      worst_knows = std::max(worst_knows, (knows.At(t)->head<2>() - x.head<2>()).norm());
      worst_takes_all = std::max(worst_takes_all, (takes_all.At(t)->head<2>() - x.head<2>()).norm());
    }
    x = Rk4Step(model, x, WheeledModel::Input(out[0], out[1]), 1e-3);
  }
  std::printf("worst position error over 1.5 s: %.2f mm modelling the radio, %.1f mm taking "
              "every Command as played (the truth drove %.2f m)\n",
              worst_knows * 1e3, worst_takes_all * 1e3, x[0]);
  EXPECT_GT(x[0], 0.3);
  // What is left is the radio's rate limit, taken in 4 V steps at its
  // frames, against the estimate's even ramp (2.5 mm at 0.25 s).
  EXPECT_LT(worst_knows, 0.004);
  EXPECT_GT(worst_takes_all, 0.05);
}

// With fleet.rhc.model_radio_frames the estimator plays Commands through the
// radio's frames where they fall (here 7 ms after each send): each frame
// holds its sample and takes a frame's rate-limit step, and reaches the
// vehicle a latency (5 ms) later. Against a real RadioChannel it is closer
// than the even ramp a latency and half a frame late.
TEST(NodeLogicTest, StateEstimateThroughTheRadiosFramesWhereTheyFall) {
  const WheeledModel model;
  RadioConfig rc;
  rc.neutral_v = Eigen::VectorXd::Zero(2);
  rc.valid_commands_to_arm = 1;
  RadioChannel radio(rc);
  constexpr std::int64_t kLatencyUs = 5'000, kPhaseUs = 7'000, kFrameUs = 20'000;
  ActuatorLink averaged{kLatencyUs * 1e-6 + 0.5 * kFrameUs * 1e-6, rc.rate_limit_v_per_s};
  averaged.command_timeout_s = rc.command_timeout_s;
  ActuatorLink framed = averaged;
  framed.delay_s = kLatencyUs * 1e-6;
  framed.frame_period_s = kFrameUs * 1e-6;
  framed.frame_phase_s = kPhaseUs * 1e-6;
  StateEstimator<WheeledModel> even(model, true, averaged), frames(model, true, framed);
  WheeledModel::State x = WheeledModel::State::Zero();
  wire::Measurement m;
  m.capture_time_us = 0;
  m.pose = {0.0, 0.0, 0.0};
  for (auto* e : {&even, &frames}) e->OnMeasurement(m);
  std::vector<std::pair<std::int64_t, Eigen::VectorXd>> on_air;  // (reaches the vehicle, volts)
  Eigen::VectorXd at_vehicle = rc.neutral_v;
  double worst_even = 0, worst_frames = 0;
  for (std::int64_t t = 0; t <= 1'000'000; t += 1000) {
    if (t % 100'000 == 0) {  // a step: 2-8 V, the wheels apart, so the rate limit acts
      const double a = 2.0 + 2.0 * static_cast<double>((t / 100'000) % 4), b = 8.0 - a;
      const auto [p, c] = HeldPlan(t, a, b);
      for (auto* e : {&even, &frames}) e->OnCommanded(p, t * 1e-6, t * 1e-6);
      ASSERT_TRUE(radio.OnCommand(c, t));
    }
    if ((t - kPhaseUs) % kFrameUs == 0) on_air.push_back({t + kLatencyUs, radio.Frame(t)});
    while (!on_air.empty() && on_air.front().first <= t) {
      at_vehicle = on_air.front().second;
      on_air.erase(on_air.begin());
    }
    if (t % 10'000 == 0) {
      worst_even = std::max(worst_even, (even.At(t)->head<2>() - x.head<2>()).norm());
      worst_frames = std::max(worst_frames, (frames.At(t)->head<2>() - x.head<2>()).norm());
    }
    x = Rk4Step(model, x, WheeledModel::Input(at_vehicle[0], at_vehicle[1]), 1e-3);
  }
  std::printf("worst position error over 1 s: %.3f mm through the frames, %.3f mm on the even "
              "ramp\n", worst_frames * 1e3, worst_even * 1e3);
  EXPECT_LT(worst_frames, 0.5 * worst_even);
}

}  // namespace
}  // namespace drhc

namespace drhc {
namespace {

// A hovercraft turning under constant fans, seen by the emulated camera (25
// Hz, 2 mm and 0.01 rad of noise, 20-60 ms delay): the filtered state at each
// capture against the truth, and the camera's own state (finite
// differences) against it.
struct CameraRun {
  double velocity_rms_filtered = 0, velocity_rms_raw = 0;  // m/s, world frame
  double yaw_rate_rms_filtered = 0, yaw_rate_rms_raw = 0;  // rad/s
  double position_rms_filtered = 0, position_rms_raw = 0;  // m
  double heading_max_error_filtered = 0;                   // rad
  double turned_rad = 0;                                   // the truth's total turn
  int frames = 0;
};

CameraRun RunHovercraftPastTheCamera(const HovercraftModel::Input& u, double duration_s) {
  const HovercraftModel model;
  VisionConfig cam;
  cam.seed = 7;
  VisionEmulator camera(cam);
  StateEstimator<HovercraftModel> filtered(model, true, {},
                                           {true, cam.sigma_position_m, cam.sigma_angle_rad});
  Plan sent;  // the constant inputs, commanded from before the start
  sent.start_time_s = -1.0;
  sent.dt_s = 0.5;
  sent.inputs = u.transpose().replicate(2 * static_cast<int>(duration_s) + 4, 1);
  sent.states = Eigen::MatrixXd::Zero(sent.inputs.rows() + 1, HovercraftModel::kNx);
  filtered.OnCommanded(sent, -1.0);
  HovercraftModel::State x = HovercraftModel::State::Zero();
  x[HovercraftModel::kX] = 1.0;
  x[HovercraftModel::kY] = 1.0;
  std::map<std::int64_t, HovercraftModel::State> truth;
  CameraRun out;
  for (std::int64_t t = 0; t <= static_cast<std::int64_t>(duration_s * 1e6); t += 1000) {
    truth[t] = x;
    camera.AddTruth(t, {x[3], x[4], x[5]});
    for (const VisionFrame& f : camera.Poll(t)) {
      wire::Measurement m;
      m.capture_time_us = f.capture_us;
      m.pose = {f.pose.x, f.pose.y, f.pose.theta};
      m.velocity = {f.velocity.x, f.velocity.y, f.velocity.theta};
      filtered.OnMeasurement(m);
      if (f.capture_us < 1'000'000) continue;  // let the filter settle for 1 s
      const HovercraftModel::State& xt = truth.at(f.capture_us);
      const HovercraftModel::State est = *filtered.At(f.capture_us);
      const HovercraftModel::State raw = StateFromCamera(model, m);
      const auto world = [](const HovercraftModel::State& s) {
        const double c = std::cos(s[5]), sn = std::sin(s[5]);
        return Eigen::Vector2d(c * s[0] - sn * s[1], sn * s[0] + c * s[1]);
      };
      out.velocity_rms_filtered += (world(est) - world(xt)).squaredNorm();
      out.velocity_rms_raw += (world(raw) - world(xt)).squaredNorm();
      out.yaw_rate_rms_filtered += std::pow(est[2] - xt[2], 2);
      out.yaw_rate_rms_raw += std::pow(raw[2] - xt[2], 2);
      out.position_rms_filtered += (est.segment<2>(3) - xt.segment<2>(3)).squaredNorm();
      out.position_rms_raw += (raw.segment<2>(3) - xt.segment<2>(3)).squaredNorm();
      out.heading_max_error_filtered =
          std::max(out.heading_max_error_filtered,
                   std::abs(std::remainder(est[5] - xt[5], 2.0 * std::numbers::pi)));
      EXPECT_LE(std::abs(est[5]), std::numbers::pi + 1e-9);  // on the camera's branch
      ++out.frames;
    }
    x = Rk4Step(model, x, u, 1e-3);
  }
  for (double* v : {&out.velocity_rms_filtered, &out.velocity_rms_raw, &out.yaw_rate_rms_filtered,
                    &out.yaw_rate_rms_raw, &out.position_rms_filtered, &out.position_rms_raw}) {
    *v = std::sqrt(*v / out.frames);
  }
  out.turned_rad = std::abs(x[5]);
  return out;
}

TEST(NodeLogicTest, CameraFilterCutsTheVelocityNoiseOfFiniteDifferences) {
  // Main fans forward, the tail fan turning it: it circles, its heading
  // crossing ±π at least twice in 20 s.
  const CameraRun r = RunHovercraftPastTheCamera(HovercraftModel::Input(1.5, 1.5), 20.0);
  std::printf(
      "velocity RMS %.4f vs %.4f m/s, yaw rate %.3f vs %.3f rad/s, position %.4f vs "
      "%.4f m (filtered vs camera), heading max error %.4f rad, %d frames\n",
      r.velocity_rms_filtered, r.velocity_rms_raw, r.yaw_rate_rms_filtered, r.yaw_rate_rms_raw,
      r.position_rms_filtered, r.position_rms_raw, r.heading_max_error_filtered, r.frames);
  EXPECT_GT(r.frames, 400);
  EXPECT_GT(r.turned_rad, 4 * std::numbers::pi);
  EXPECT_LT(r.velocity_rms_filtered, 0.4 * r.velocity_rms_raw);
  EXPECT_LT(r.yaw_rate_rms_filtered, 0.4 * r.yaw_rate_rms_raw);
  EXPECT_LT(r.position_rms_filtered, r.position_rms_raw);
  EXPECT_LT(r.heading_max_error_filtered, 0.03);  // no 2π jumps
}

}  // namespace
}  // namespace drhc

namespace drhc {
namespace {

// A wheeled vehicle whose motors are not the nominal ones (left gain +10 %,
// right −5 %) under constant inputs: the offset-free filter learns the
// input disturbance d that makes the nominal model match, a1·(U + d) =
// a1_true·U, from the camera's poses or from exact states; the plain filter
// has no such state and its heading drifts off.
struct MismatchRun {
  WheeledModel::Input d = WheeledModel::Input::Zero();
  double heading_rms_rad = 0;  // estimate against the truth, after 5 s
};

MismatchRun RunMismatchedWheels(bool offset_free, bool exact) {
  const WheeledModel nominal;
  WheeledParams true_params;
  true_params.a1_left *= 1.10;
  true_params.a1_right *= 0.95;
  const WheeledModel plant(true_params);
  const WheeledModel::Input u(3.0, 3.5);
  VisionConfig cam;
  cam.seed = 3;
  VisionEmulator camera(cam);
  StateEstimator<WheeledModel> est(nominal, true, {},
                                   {true, cam.sigma_position_m, cam.sigma_angle_rad, offset_free});
  Plan sent;
  sent.start_time_s = -1.0;
  sent.dt_s = 0.5;
  sent.inputs = u.transpose().replicate(30, 1);
  sent.states = Eigen::MatrixXd::Zero(31, WheeledModel::kNx);
  est.OnCommanded(sent, -1.0);
  WheeledModel::State x;
  x << 2.5, 2.5, 0.0, 0.0, 0.0;
  std::map<std::int64_t, WheeledModel::State> truth;
  MismatchRun out;
  int n = 0;
  for (std::int64_t t = 0; t <= 12'000'000; t += 1000) {
    truth[t] = x;
    if (exact && t % 10'000 == 0) est.OnExactState(x, t);
    camera.AddTruth(t, {x[0], x[1], x[2]});
    for (const VisionFrame& f : camera.Poll(t)) {
      if (exact) continue;
      wire::Measurement m;
      m.capture_time_us = f.capture_us;
      m.pose = {f.pose.x, f.pose.y, f.pose.theta};
      m.velocity = {f.velocity.x, f.velocity.y, f.velocity.theta};
      est.OnMeasurement(m);
      if (f.capture_us < 5'000'000) continue;
      const double e = std::remainder((*est.At(f.capture_us))[2] - truth.at(f.capture_us)[2],
                                      2.0 * std::numbers::pi);
      out.heading_rms_rad += e * e;
      ++n;
    }
    x = Rk4Step(plant, x, u, 1e-3);
  }
  if (n > 0) out.heading_rms_rad = std::sqrt(out.heading_rms_rad / n);
  out.d = est.input_offset();
  return out;
}

TEST(NodeLogicTest, OffsetFreeFilterLearnsTheMotorsMismatchAsAnInputOffset) {
  // a1·(U + d) = a1_true·U: d = (a1_true/a1 − 1)·U.
  const WheeledModel::Input expected(0.10 * 3.0, -0.05 * 3.5);
  const MismatchRun camera = RunMismatchedWheels(true, false);
  const MismatchRun plain = RunMismatchedWheels(false, false);
  const MismatchRun exact = RunMismatchedWheels(true, true);
  std::printf("d camera (%.3f %.3f) V, exact (%.3f %.3f) V, expected (%.3f %.3f) V; heading "
              "RMS %.4f rad offset-free, %.4f rad plain\n",
              camera.d[0], camera.d[1], exact.d[0], exact.d[1], expected[0], expected[1],
              camera.heading_rms_rad, plain.heading_rms_rad);
  EXPECT_LT((camera.d - expected).cwiseAbs().maxCoeff(), 0.05);
  EXPECT_LT((exact.d - expected).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_EQ(plain.d, WheeledModel::Input::Zero());
  EXPECT_LT(camera.heading_rms_rad, 0.5 * plain.heading_rms_rad);
}

// A plan of constant inputs u from start_s, 2 s long.
Plan ConstantPlan(double start_s, const WheeledModel::Input& u) {
  Plan p;
  p.start_time_s = start_s;
  p.dt_s = 0.02;
  p.inputs = u.transpose().replicate(100, 1);
  p.states = Eigen::MatrixXd::Zero(101, WheeledModel::kNx);
  return p;
}

// A simulated vehicle whose plant is the nominal model (d = 0) plays plan A
// from 0 s; plan B, sent at 1 s, is lost, and plan C, sent at 1.5 s, comes
// 30 ms late. Exact states every 10 ms, each with what the plant played.
// Told what was played, the estimator predicts with A through B's time and
// learns no offset; not told, it takes B for played and learns a false d.
struct LostPlanRun {
  double d_max_v = 0;           // the largest |d| learned over the run
  double error_at_1_3_s_m = 0;  // At(1.3 s) against the truth, position
};

LostPlanRun RunWithALostPlan(bool told) {
  const WheeledModel model;
  StateEstimator<WheeledModel> est(model, true, {}, {true, 0.002, 0.01, true});
  const WheeledModel::Input a(3.0, 3.5), b(6.0, 2.0), c(4.0, 4.0);
  est.OnCommanded(ConstantPlan(0.0, a), 0.0);
  WheeledModel::State x;
  x << 2.5, 2.5, 0.0, 0.0, 0.0;
  LostPlanRun out;
  for (std::int64_t t = 0; t <= 2'000'000; t += 1000) {
    if (t == 1'000'000) est.OnCommanded(ConstantPlan(1.0, b), 1.0);
    if (t == 1'500'000) est.OnCommanded(ConstantPlan(1.5, c), 1.5);
    const bool c_played = t > 1'530'000;
    if (t % 10'000 == 0) {
      est.OnExactState(x, t, told ? wire::Played::kCommand : wire::Played::kUnknown,
                       c_played ? 1'500'000 : 0);
      out.d_max_v = std::max(out.d_max_v, est.input_offset().cwiseAbs().maxCoeff());
    }
    if (t == 1'290'000) {
      WheeledModel::State ahead = x;
      for (int k = 0; k < 10; ++k) ahead = Rk4Step(model, ahead, a, 1e-3);
      out.error_at_1_3_s_m = (est.At(1'300'000)->head<2>() - ahead.head<2>()).norm();
    }
    x = Rk4Step(model, x, c_played ? c : a, 1e-3);
  }
  return out;
}

TEST(NodeLogicTest, ExactStatesSayWhichPlanThePlantPlayed) {
  const LostPlanRun told = RunWithALostPlan(true);
  const LostPlanRun blind = RunWithALostPlan(false);
  std::printf("told: |d| %.2e V, error at 1.3 s %.2e m; not told: |d| %.3f V, %.2e m\n",
              told.d_max_v, told.error_at_1_3_s_m, blind.d_max_v, blind.error_at_1_3_s_m);
  // Told, d only blips where C's late start is placed within its 10 ms
  // between truths (by half of it).
  EXPECT_LT(told.d_max_v, 0.05);
  EXPECT_LT(told.error_at_1_3_s_m, 1e-6);
  EXPECT_GT(blind.d_max_v, 1.0);  // the run shows what the flag is for
}

// A simulated vehicle plays plan A from 0 s; plan B, sent at 1 s, is lost,
// and at 1.195 s the plant's direct channel times out and goes neutral
// (zero inputs), halfway between two truths. Exact states every 10 ms, each
// with what the plant played. The neutral spell ends A: A did play (B never
// did), so the prediction across the change holds A until it and the
// offset-free filter learns nothing from it.
TEST(NodeLogicTest, ANeutralTruthEndsThePlanThatPlayedAndLeavesItPlayed) {
  const WheeledModel model;
  StateEstimator<WheeledModel> est(model, true, {}, {true, 0.002, 0.01, true});
  const WheeledModel::Input a(3.0, 3.5), b(6.0, 2.0);
  est.OnCommanded(ConstantPlan(0.0, a), 0.0);
  WheeledModel::State x;
  x << 2.5, 2.5, 0.0, 0.0, 0.0;
  double d_max_v = 0.0, error_m = 0.0;
  for (std::int64_t t = 0; t <= 1'500'000; t += 1000) {
    if (t == 1'000'000) est.OnCommanded(ConstantPlan(1.0, b), 1.0);
    const bool neutral = t >= 1'195'000;
    if (t % 10'000 == 0) {
      // A's start is 0 µs (a neutral truth carries none).
      est.OnExactState(x, t, neutral ? wire::Played::kNeutral : wire::Played::kCommand, 0);
      d_max_v = std::max(d_max_v, est.input_offset().cwiseAbs().maxCoeff());
    }
    if (t == 1'300'000) {
      WheeledModel::State ahead = x;
      for (int k = 0; k < 100; ++k) ahead = Rk4Step(model, ahead, WheeledModel::Input::Zero(), 1e-3);
      error_m = (est.At(1'400'000)->head<2>() - ahead.head<2>()).norm();
    }
    x = Rk4Step(model, x, neutral ? WheeledModel::Input::Zero() : a, 1e-3);
  }
  std::printf("neutral spell: |d| %.2e V, error 0.1 s ahead %.2e m, plans not played %d\n",
              d_max_v, error_m, est.plans_not_played());
  EXPECT_EQ(est.plans_not_played(), 1);  // B; A played
  EXPECT_LT(d_max_v, 1e-3);
  EXPECT_LT(error_m, 1e-6);
}

}  // namespace
}  // namespace drhc
