#include "common/models/angle.h"

namespace drhc {

AngleModel::State AngleModel::f(const State& x, const Input& u) const {
  return State(params_.a * u[0] - params_.b * x[kR], x[kR]);
}

void AngleModel::Jacobians(const State&, const Input&, StateJacobian* A, InputJacobian* B) const {
  *A << -params_.b, 0.0, 1.0, 0.0;
  *B << params_.a, 0.0;
}

void AngleModel::FlatToStateInput(double z, double z_dot, double z_ddot, State* x, Input* u) const {
  *x = State(z_dot, z);
  (*u)[0] = (z_ddot + params_.b * z_dot) / params_.a;
}

void AngleModel::StateInputToFlat(const State& x, const Input& u, double* z, double* z_dot,
                                  double* z_ddot) const {
  *z = x[kTheta];
  *z_dot = x[kR];
  *z_ddot = params_.a * u[0] - params_.b * x[kR];
}

}  // namespace drhc
