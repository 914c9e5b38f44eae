#include "common/models/actuators.h"

#include <algorithm>
#include <cmath>

#include "common/models/perturb.h"

namespace drhc {

ActuatorSettings ActuatorSettings::Real(ModelKind kind) {
  ActuatorSettings s;
  if (kind == ModelKind::kHovercraft) s.fan_maps = true;
  if (kind == ModelKind::kWheeled) {
    s.dead_band_v = 0.05;
    s.battery_sag_per_min = 0.05;
  }
  return s;
}

Actuators::Actuators(ModelKind kind, const ActuatorSettings& settings, std::uint64_t seed,
                     double voltage_limit_v)
    : kind_(kind), settings_(settings), voltage_limit_v_(voltage_limit_v) {
  if (settings_.fan_maps) {
    // The vehicle's own fans: seeds apart from its (54) parameters' draw.
    fans_ = {MainFan(FanMap::Of(PerturbWithinBounds(FanBenchParams::Main(), 2 * seed + 1,
                                                    FanBenchParamBounds::Main()))),
             TailFan(FanMap::Of(PerturbWithinBounds(FanBenchParams::Tail(), 2 * seed + 2,
                                                    FanBenchParamBounds::Tail())))};
  }
}

Actuators::Fan::Fan(const FanMap& map, double step_v) : map_(map), step_v_(step_v) {
  // The first voltage each side (1 mV steps, to 3 V, the fans' limit) where
  // |K_ratio| reaches 1.
  constexpr double kStepV = 1e-3, kLimitV = 3.0;
  const auto reach = [&](double sign) {
    for (double u = kStepV; u <= kLimitV; u += kStepV) {
      if (std::abs(map_.DutyRatio(sign * u)) >= 1.0) return sign * u;
    }
    return sign * kLimitV;
  };
  lo_ = reach(-1.0);
  hi_ = reach(1.0);
}

double Actuators::Fan::Input(double u_h_v) const {
  return step_v_ * std::clamp(map_.DutyRatio(std::clamp(u_h_v, lo_, hi_)), -1.0, 1.0);
}

double Actuators::Fan::VoltageFor(double u_eff) const {
  if (u_eff == 0.0) return 0.0;
  double a = 0.0, b = u_eff > 0 ? hi_ : lo_;  // Input(a) = 0, Input(b) = ±U_step
  if (std::abs(u_eff) >= std::abs(Input(b))) return b;
  for (int k = 0; k < 60 && std::abs(b - a) > 1e-6; ++k) {
    const double m = 0.5 * (a + b);
    (std::abs(Input(m)) < std::abs(u_eff) ? a : b) = m;
  }
  return 0.5 * (a + b);
}

double Actuators::battery_gain() const {
  return std::max(0.5, 1.0 - settings_.battery_sag_per_min * drawn_limit_s_ / 60.0);
}

void Actuators::Apply(const Eigen::VectorXd& u, double dt_s, Eigen::VectorXd* eff) {
  *eff = u;
  if (settings_.ideal()) return;
  if (settings_.fan_maps && kind_ == ModelKind::kHovercraft) {
    (*eff)[0] = fans_[0].Input(u[0]);
    (*eff)[1] = fans_[1].Input(u[1]);
  }
  if (kind_ != ModelKind::kWheeled) return;
  const double db = settings_.dead_band_v;
  const double gain = battery_gain();
  double mean_abs = 0.0;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const double a = std::max(std::abs(u[i]) - db, 0.0);
    (*eff)[i] = gain * std::copysign(a, u[i]);
    mean_abs += std::abs((*eff)[i]) / static_cast<double>(u.size());
  }
  drawn_limit_s_ += dt_s * mean_abs / voltage_limit_v_;
}

}  // namespace drhc
