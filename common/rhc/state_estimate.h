// A node's own state at time t (the step start t_s, or t_s + δ for retarded
// actuation), from the latest (delayed) camera measurement, predicted from
// its capture time to t with the nominal model and the inputs this node
// actually commanded, as the actuator link delivers them (delay
// compensation). With compensation off it is the
// measurement as it is (the thesis's uncompensated runs).
//
// The camera gives the pose and finite-difference world velocities
// (ẋ, ẏ, θ̇); each model rebuilds its state from them (StateFromCamera). A
// simulated vehicle (mixed reality) gets its exact state from the plant
// instead (OnExactState), and is predicted the same way.
#pragma once

#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>
#include <utility>

#include "common/models/angle.h"
#include "common/models/hovercraft.h"
#include "common/models/integrate.h"
#include "common/models/wheeled.h"
#include "common/rhc/plan.h"
#include "common/wire/messages.h"

namespace drhc {

// Wheeled: v = ẋ cos θ + ẏ sin θ, ω_R,L = (v ± l_w θ̇)/R.
inline WheeledModel::State StateFromCamera(const WheeledModel& model, const wire::Measurement& m) {
  const WheeledParams& p = model.params();
  const double th = m.pose[2];
  const double v = m.velocity[0] * std::cos(th) + m.velocity[1] * std::sin(th);
  WheeledModel::State x;
  x << m.pose[0], m.pose[1], th, (v - p.half_axle_m * m.velocity[2]) / p.wheel_radius_m,
      (v + p.half_axle_m * m.velocity[2]) / p.wheel_radius_m;
  return x;
}

// Hovercraft [u v r x y θ]: the world velocity rotated into the body frame.
inline HovercraftModel::State StateFromCamera(const HovercraftModel&, const wire::Measurement& m) {
  const double th = m.pose[2], c = std::cos(th), s = std::sin(th);
  HovercraftModel::State x;
  x << c * m.velocity[0] + s * m.velocity[1], -s * m.velocity[0] + c * m.velocity[1], m.velocity[2],
      m.pose[0], m.pose[1], th;
  return x;
}

// Angle-only [r θ]: the camera's θ and its finite-difference rate.
inline AngleModel::State StateFromCamera(const AngleModel&, const wire::Measurement& m) {
  return AngleModel::State(m.velocity[2], m.pose[2]);
}

// What lies between a sent command and the vehicle's motors, as the
// estimator models it: the link's delay (radio latency plus half a playout
// frame, since each frame holds its sample) and the per-channel rate limit.
// The default is a direct link (a simulated vehicle).
struct ActuatorLink {
  double delay_s = 0.0;
  double rate_limit_v_per_s = std::numeric_limits<double>::infinity();
};

template <class Model>
class StateEstimator {
 public:
  using State = typename Model::State;
  using Input = typename Model::Input;

  StateEstimator(Model nominal, bool compensate_delay, ActuatorLink link = {})
      : model_(nominal),
        compensate_(compensate_delay),
        link_(link),
        delay_us_(static_cast<std::int64_t>(std::llround(link.delay_s * 1e6))) {}

  void OnMeasurement(const wire::Measurement& m) {
    if (latest_ && m.capture_time_us <= latest_->first) return;
    latest_.emplace(m.capture_time_us, StateFromCamera(model_, m));
  }
  // An exact state at time_us (a simulated vehicle's plant truth).
  void OnExactState(const State& x, std::int64_t time_us) {
    if (latest_ && time_us <= latest_->first) return;
    latest_.emplace(time_us, x);
  }
  // A plan whose inputs apply from effective_s (global s) on: on the fly,
  // when it was sent (the previous plan until then); retarded, at its start.
  void OnCommanded(const Plan& plan, double effective_s) {
    commanded_.push_back({effective_s, plan});
    while (commanded_.size() > 64) commanded_.pop_front();
  }
  // State at t_us (global µs); nullopt before the first measurement.
  std::optional<State> At(std::int64_t t_us) const {
    if (!latest_) return std::nullopt;
    State x = latest_->second;
    if (!compensate_) return x;
    // Predict over [capture, t] in 1 ms steps with the actuator output then:
    // the commands sent, delayed by the link and rate-limited. The output at
    // the capture comes from running the link over the settling time before it.
    constexpr std::int64_t kSettleUs = 200'000;
    const std::int64_t capture = latest_->first;
    std::int64_t t = capture - kSettleUs;
    Input u = Commanded(t - delay_us_);
    for (; t < capture; t += kStepUs) u = LinkStep(u, t);
    for (; t < t_us; t += kStepUs) {
      u = LinkStep(u, t);  // the output over [t, t + step)
      x = Rk4Step(model_, x, u, kStepUs * 1e-6);
    }
    return x;
  }
  std::optional<std::int64_t> measurement_age_us(std::int64_t now_us) const {
    if (!latest_) return std::nullopt;
    return now_us - latest_->first;
  }

 private:
  // The newest plan in force at t_us (global µs), at t_us.
  Input Commanded(std::int64_t t_us) const {
    const double t_s = t_us * 1e-6;
    for (auto it = commanded_.rbegin(); it != commanded_.rend(); ++it) {
      if (it->first <= t_s) return Input(it->second.InputAt(t_s));
    }
    return Input::Zero();
  }
  // The actuator output at t_us, one step after it was u: towards the
  // delayed command by at most the rate limit.
  Input LinkStep(const Input& u, std::int64_t t_us) const {
    const double max_step = link_.rate_limit_v_per_s * kStepUs * 1e-6;
    const Input target = Commanded(t_us - delay_us_);
    return u + (target - u).cwiseMax(-max_step).cwiseMin(max_step);
  }

  static constexpr std::int64_t kStepUs = 1000;  // prediction step

  Model model_;
  bool compensate_;
  ActuatorLink link_;
  std::int64_t delay_us_;
  std::optional<std::pair<std::int64_t, State>> latest_;  // (capture µs, state)
  std::deque<std::pair<double, Plan>> commanded_;         // (in force from, plan)
};

using WheeledStateEstimator = StateEstimator<WheeledModel>;

}  // namespace drhc
