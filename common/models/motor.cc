#include "common/models/motor.h"

#include "common/models/stiction.h"

namespace drhc {

MotorModel::State MotorModel::f(const State& x, const Input& u) const {
  const double w = x[kOmega];
  // The plant's exact sgn, as the wheeled plant's: zero at rest, where
  // ApplyStiction holds the wheel unless the drive beats a3.
  const double sgn = w > 0.0 ? 1.0 : w < 0.0 ? -1.0 : 0.0;
  return State(params_.a1 * u[0] - params_.a2 * w - params_.a3 * sgn, w);
}

void MotorModel::Jacobians(const State&, const Input&, StateJacobian* A, InputJacobian* B) const {
  *A << -params_.a2, 0.0, 1.0, 0.0;
  *B << params_.a1, 0.0;
}

void MotorModel::ApplyStiction(const State& before, const Input& u, State* after) const {
  if (!HeldByStiction(before[kOmega], (*after)[kOmega], params_.a1 * u[0], params_.a3)) return;
  (*after)[kOmega] = 0.0;
  // A wheel held at rest has not turned either (the step's stages had).
  if (before[kOmega] == 0.0) (*after)[kPhi] = before[kPhi];
}

}  // namespace drhc
