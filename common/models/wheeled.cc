#include "common/models/wheeled.h"

#include <cmath>

#include "common/models/stiction.h"

namespace drhc {

WheeledModel::WheeledModel(Params params, Friction friction, double sgn_smoothing_rad_s)
    : params_(params), friction_(friction), eps_(sgn_smoothing_rad_s) {}

double WheeledModel::Sgn(double w) const {
  if (friction_ == Friction::kSmooth) return std::tanh(w / eps_);
  return (w > 0.0) - (w < 0.0);
}

double WheeledModel::SgnDerivative(double w) const {
  if (friction_ != Friction::kSmooth) return 0.0;
  const double t = std::tanh(w / eps_);
  return (1.0 - t * t) / eps_;
}

WheeledModel::State WheeledModel::f(const State& x, const Input& u) const {
  const Params& p = params_;
  const double R = p.wheel_radius_m;
  const double v = 0.5 * R * (x[kOmegaR] + x[kOmegaL]);
  State dx;
  dx[kX] = v * std::cos(x[kTheta]);
  dx[kY] = v * std::sin(x[kTheta]);
  dx[kTheta] = R / (2.0 * p.half_axle_m) * (x[kOmegaR] - x[kOmegaL]);
  const Input ue = u + input_offset_;
  dx[kOmegaL] = p.a1_left * ue[0] - p.a2_left * x[kOmegaL] - p.a3_left * Sgn(x[kOmegaL]);
  dx[kOmegaR] = p.a1_right * ue[1] - p.a2_right * x[kOmegaR] - p.a3_right * Sgn(x[kOmegaR]);
  return dx;
}

void WheeledModel::Jacobians(const State& x, const Input& /*u*/, StateJacobian* A,
                             InputJacobian* B) const {
  const Params& p = params_;
  const double R = p.wheel_radius_m;
  const double v = 0.5 * R * (x[kOmegaR] + x[kOmegaL]);
  const double c = std::cos(x[kTheta]), s = std::sin(x[kTheta]);
  A->setZero();
  (*A)(kX, kTheta) = -v * s;
  (*A)(kX, kOmegaL) = (*A)(kX, kOmegaR) = 0.5 * R * c;
  (*A)(kY, kTheta) = v * c;
  (*A)(kY, kOmegaL) = (*A)(kY, kOmegaR) = 0.5 * R * s;
  (*A)(kTheta, kOmegaR) = R / (2.0 * p.half_axle_m);
  (*A)(kTheta, kOmegaL) = -R / (2.0 * p.half_axle_m);
  (*A)(kOmegaL, kOmegaL) = -p.a2_left - p.a3_left * SgnDerivative(x[kOmegaL]);
  (*A)(kOmegaR, kOmegaR) = -p.a2_right - p.a3_right * SgnDerivative(x[kOmegaR]);
  B->setZero();
  (*B)(kOmegaL, 0) = p.a1_left;
  (*B)(kOmegaR, 1) = p.a1_right;
}

void WheeledModel::ApplyStiction(const State& before, const Input& u, State* after) const {
  if (friction_ != Friction::kDiscontinuous) return;
  const Params& p = params_;
  const Input ue = u + input_offset_;
  const double drive[2] = {p.a1_left * ue[0], p.a1_right * ue[1]};
  const double coulomb[2] = {p.a3_left, p.a3_right};
  const int index[2] = {kOmegaL, kOmegaR};
  for (int i = 0; i < 2; ++i) {
    if (HeldByStiction(before[index[i]], (*after)[index[i]], drive[i], coulomb[i])) {
      (*after)[index[i]] = 0.0;
    }
  }
}

}  // namespace drhc
