// One ducted fan's motor on the bench of section 4.2.1: the FM controller's
// voltage U_h in, the average voltage on the motor out, as the thesis
// measured it for the fan tests IC#7-IC#9 (Fig.51-54). The amplifier's map
// is (47)-(49), U_hMotor = U_level · K_ratio(U_h) (FanMap); the meter reads
// its PWM through a first-order average:
//
//   dV̄/dt = (U_hMotor(U_h) − V̄) / τ
//
// State x = [V̄] (V); input u = [U_h] (V). The camera does not see a bench;
// the plant log records V̄ (its s0 column), the meter's reading.
#pragma once

#include <Eigen/Core>

#include "common/models/fan_map.h"
#include "common/models/nominal_params.h"

namespace drhc {

class FanBenchModel {
 public:
  static constexpr int kNx = 1;
  static constexpr int kNu = 1;
  using State = Eigen::Matrix<double, kNx, 1>;
  using Input = Eigen::Matrix<double, kNu, 1>;
  using StateJacobian = Eigen::Matrix<double, kNx, kNx>;
  using InputJacobian = Eigen::Matrix<double, kNx, kNu>;
  using Params = FanBenchParams;

  explicit FanBenchModel(Params params = {}) : params_(params) {}

  State f(const State& x, const Input& u) const {
    return State((Map().MotorVoltage(u[0]) - x[0]) / params_.meter_tau_s);
  }
  void Jacobians(const State&, const Input& u, StateJacobian* A, InputJacobian* B) const {
    (*A)(0, 0) = -1.0 / params_.meter_tau_s;
    (*B)(0, 0) = Map().MotorVoltageDerivative(u[0]) / params_.meter_tau_s;
  }
  void ApplyStiction(const State&, const Input&, State*) const {}

  Input InputLower() const { return Input::Constant(-params_.input_limit_v); }
  Input InputUpper() const { return Input::Constant(params_.input_limit_v); }
  const Params& params() const { return params_; }
  FanMap Map() const { return FanMap::Of(params_); }

 private:
  Params params_;
};

}  // namespace drhc
