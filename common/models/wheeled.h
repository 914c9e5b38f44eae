// Wheeled vehicle (42): unicycle kinematics (39) driven by two DC motors (43).
//
//   ẋ = R/2 (ω_R + ω_L) cos θ        ẏ = R/2 (ω_R + ω_L) sin θ
//   θ̇ = R/(2 l_w) (ω_R − ω_L)
//   ω̇_L = a1_L U_L − a2_L ω_L − a3_L sgn(ω_L)   (same for R)
//
// State x = [x y θ ω_L ω_R] (m, m, rad, rad/s, rad/s), global frame; input
// u = [U_L U_R] (V). The optimizer uses a smooth sgn, tanh(ω/ε); the plant
// keeps the true discontinuous Coulomb friction (see Friction).
#pragma once

#include <Eigen/Core>

#include "common/models/nominal_params.h"

namespace drhc {

enum class Friction {
  kSmooth,         // sgn(ω) ≈ tanh(ω/ε): differentiable, for the optimizer.
  kDiscontinuous,  // exact sgn with stiction at ω = 0: for the plant.
};

class WheeledModel {
 public:
  static constexpr int kNx = 5;
  static constexpr int kNu = 2;
  static constexpr int kX = 0, kY = 1, kTheta = 2, kOmegaL = 3, kOmegaR = 4;
  using State = Eigen::Matrix<double, kNx, 1>;
  using Input = Eigen::Matrix<double, kNu, 1>;
  using StateJacobian = Eigen::Matrix<double, kNx, kNx>;
  using InputJacobian = Eigen::Matrix<double, kNx, kNu>;
  using Params = WheeledParams;

  explicit WheeledModel(Params params = {}, Friction friction = Friction::kSmooth,
                        double sgn_smoothing_rad_s = 0.05);

  State f(const State& x, const Input& u) const;
  // A = ∂f/∂x, B = ∂f/∂u (smooth friction; with kDiscontinuous the Coulomb
  // term's derivative is taken as zero).
  void Jacobians(const State& x, const Input& u, StateJacobian* A, InputJacobian* B) const;

  // Coulomb stiction after an integration step: a wheel whose speed crossed
  // zero while the motor torque cannot overcome friction stops at zero.
  void ApplyStiction(const State& before, const Input& u, State* after) const;

  Input InputLower() const { return Input::Constant(-params_.voltage_limit_v); }
  Input InputUpper() const { return Input::Constant(params_.voltage_limit_v); }
  const Params& params() const { return params_; }
  Friction friction() const { return friction_; }
  // An offset the motors add to every input, f(x, u + d) (V): the input
  // disturbance an offset-free estimator learns (CameraFilter); zero for the
  // plant.
  void set_input_offset(const Input& d) { input_offset_ = d; }
  const Input& input_offset() const { return input_offset_; }

 private:
  double Sgn(double w) const;
  double SgnDerivative(double w) const;

  Params params_;
  Friction friction_;
  double eps_;
  Input input_offset_ = Input::Zero();
};

}  // namespace drhc
