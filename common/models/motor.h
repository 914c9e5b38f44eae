// One DC motor on the identification rig of section 3.2.1 (Fig.19): the motor
// off the vehicle, its wheel free, a cross bar with two coloured targets on
// the wheel so the camera sees the wheel's angle. Its dynamics are (43):
//
//   ω̇ = a1 U − a2 ω − a3 sgn(ω),   φ̇ = ω
//
// State x = [ω φ] (rad/s, rad); input u = [U] (V). The plant keeps the true
// discontinuous Coulomb friction with stiction, as the wheeled plant does.
// The camera sees φ where it sees a vehicle's heading, as for the angle-only
// hovercraft [r θ], whose layout this state shares.
#pragma once

#include <Eigen/Core>

#include "common/models/nominal_params.h"

namespace drhc {

class MotorModel {
 public:
  static constexpr int kNx = 2;
  static constexpr int kNu = 1;
  static constexpr int kOmega = 0, kPhi = 1;
  using State = Eigen::Matrix<double, kNx, 1>;
  using Input = Eigen::Matrix<double, kNu, 1>;
  using StateJacobian = Eigen::Matrix<double, kNx, kNx>;
  using InputJacobian = Eigen::Matrix<double, kNx, kNu>;
  using Params = MotorParams;

  explicit MotorModel(Params params = {}) : params_(params) {}

  State f(const State& x, const Input& u) const;
  // A = ∂f/∂x, B = ∂f/∂u; the Coulomb term's derivative is taken as zero.
  void Jacobians(const State& x, const Input& u, StateJacobian* A, InputJacobian* B) const;
  // Coulomb stiction (stiction.h); a wheel held at rest keeps its angle.
  void ApplyStiction(const State& before, const Input& u, State* after) const;

  Input InputLower() const { return Input::Constant(-params_.voltage_limit_v); }
  Input InputUpper() const { return Input::Constant(params_.voltage_limit_v); }
  const Params& params() const { return params_; }

 private:
  Params params_;
};

}  // namespace drhc
