// Hovercraft (51) in the reduced parameters of (54):
//
//   u̇ = p4 U_hM − p5 u + v r        (surge, body frame X_B)
//   v̇ = −p6 v − u r                 (sway, body frame Y_B)
//   ṙ = p1 U_hT − p2 r − p3 U_hM    (yaw rate; the main fans also yaw it)
//   ẋ = u cos θ − v sin θ,  ẏ = u sin θ + v cos θ,  θ̇ = r   (global frame)
//
// State x = [u v r x y θ] (m/s, m/s, rad/s, m, m, rad) in the order of (83);
// input u = [U_hM U_hT] (V), main fans positive forward (section 4.2.1).
// Friction is viscous only: the vehicle floats on an air cushion.
#pragma once

#include <Eigen/Core>

#include "common/models/nominal_params.h"

namespace drhc {

class HovercraftModel {
 public:
  static constexpr int kNx = 6;
  static constexpr int kNu = 2;
  static constexpr int kU = 0, kV = 1, kR = 2, kX = 3, kY = 4, kTheta = 5;
  using State = Eigen::Matrix<double, kNx, 1>;
  using Input = Eigen::Matrix<double, kNu, 1>;
  using StateJacobian = Eigen::Matrix<double, kNx, kNx>;
  using InputJacobian = Eigen::Matrix<double, kNx, kNu>;
  using Params = HovercraftParams;

  explicit HovercraftModel(Params params = {}) : params_(params) {}

  State f(const State& x, const Input& u) const;
  void Jacobians(const State& x, const Input& u, StateJacobian* A, InputJacobian* B) const;
  void ApplyStiction(const State&, const Input&, State*) const {}

  Input InputLower() const { return Input(params_.main_min_v, -params_.tail_limit_v); }
  Input InputUpper() const { return Input(params_.main_max_v, params_.tail_limit_v); }
  const Params& params() const { return params_; }

 private:
  Params params_;
};

}  // namespace drhc
