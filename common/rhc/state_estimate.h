// A node's own state at the step start t_s, from the latest (delayed) camera
// measurement: the wheeled state is rebuilt from the pose and the
// finite-difference velocities (v = ẋ cos θ + ẏ sin θ, ω_R,L = (v ± l_w θ̇)/R),
// then predicted from the capture time to t_s with the nominal model and the
// inputs this node actually commanded (delay compensation). With compensation
// off it is the measurement as it is (the thesis's uncompensated runs).
#pragma once

#include <cmath>
#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

#include "common/models/integrate.h"
#include "common/models/wheeled.h"
#include "common/rhc/plan.h"
#include "common/wire/messages.h"

namespace drhc {

class WheeledStateEstimator {
 public:
  WheeledStateEstimator(WheeledModel nominal, bool compensate_delay)
      : model_(nominal), compensate_(compensate_delay) {}

  void OnMeasurement(const wire::Measurement& m) {
    if (!latest_ || m.capture_time_us > latest_->capture_time_us) latest_ = m;
  }
  // A plan sent to the radio at sent_s (global s): its inputs apply from then
  // on (on-the-fly: the previous plan until the new one arrives).
  void OnCommanded(const Plan& plan, double sent_s) {
    commanded_.push_back({sent_s, plan});
    while (commanded_.size() > 64) commanded_.pop_front();
  }
  // State at t_s (global µs); nullopt before the first measurement.
  std::optional<WheeledModel::State> At(std::int64_t t_s_us) const {
    if (!latest_) return std::nullopt;
    const wire::Measurement& m = *latest_;
    const WheeledParams& p = model_.params();
    const double th = m.pose[2];
    const double v = m.velocity[0] * std::cos(th) + m.velocity[1] * std::sin(th);
    WheeledModel::State x;
    x << m.pose[0], m.pose[1], th, (v - p.half_axle_m * m.velocity[2]) / p.wheel_radius_m,
        (v + p.half_axle_m * m.velocity[2]) / p.wheel_radius_m;
    if (!compensate_) return x;
    // Predict over [capture, t_s] in 1 ms steps with the inputs in force then.
    const double h = 1e-3;
    for (std::int64_t t = m.capture_time_us; t < t_s_us; t += 1000) {
      x = Rk4Step(model_, x, InputAt(t * 1e-6), h);
    }
    return x;
  }
  std::optional<std::int64_t> measurement_age_us(std::int64_t now_us) const {
    if (!latest_) return std::nullopt;
    return now_us - latest_->capture_time_us;
  }

 private:
  WheeledModel::Input InputAt(double t_s) const {
    // The newest plan that had started by t.
    for (auto it = commanded_.rbegin(); it != commanded_.rend(); ++it) {
      if (it->first <= t_s) return WheeledModel::Input(it->second.InputAt(t_s));
    }
    return WheeledModel::Input::Zero();
  }

  WheeledModel model_;
  bool compensate_;
  std::optional<wire::Measurement> latest_;
  std::deque<std::pair<double, Plan>> commanded_;  // (sent at, plan)
};

}  // namespace drhc
