// Angle-only hovercraft (31) of the two-hovercraft example (section 2.5):
//
//   ṙ = a F − b r,  θ̇ = r
//
// State x = [r θ] (rad/s, rad); input u = [F] (V on the tail fan).
// It is flat in z = θ (34): r = ż, F = (z̈ + b ż)/a (35); see FlatToStateInput.
#pragma once

#include <Eigen/Core>

#include "common/models/nominal_params.h"

namespace drhc {

class AngleModel {
 public:
  static constexpr int kNx = 2;
  static constexpr int kNu = 1;
  static constexpr int kR = 0, kTheta = 1;
  using State = Eigen::Matrix<double, kNx, 1>;
  using Input = Eigen::Matrix<double, kNu, 1>;
  using StateJacobian = Eigen::Matrix<double, kNx, kNx>;
  using InputJacobian = Eigen::Matrix<double, kNx, kNu>;
  using Params = AngleParams;

  explicit AngleModel(Params params = {}) : params_(params) {}

  State f(const State& x, const Input& u) const;
  void Jacobians(const State& x, const Input& u, StateJacobian* A, InputJacobian* B) const;
  void ApplyStiction(const State&, const Input&, State*) const {}

  // Flat map (35): from z = θ and its first two time derivatives.
  void FlatToStateInput(double z, double z_dot, double z_ddot, State* x, Input* u) const;
  // Inverse of (35) given the state and input: z = θ, ż = r, z̈ = a F − b r.
  void StateInputToFlat(const State& x, const Input& u, double* z, double* z_dot,
                        double* z_ddot) const;

  Input InputLower() const { return Input::Constant(-params_.input_limit_v); }
  Input InputUpper() const { return Input::Constant(params_.input_limit_v); }
  const Params& params() const { return params_; }

 private:
  Params params_;
};

}  // namespace drhc
