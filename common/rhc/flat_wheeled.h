// Differential flatness of the wheeled vehicle (section 2.2): the position
// z = (x, y) and its time derivatives up to the third give the whole state
// and the input, with no integration:
//
//   v = ‖ż‖,  θ = atan2(ẏ, ẋ),  θ̇ = (ẋÿ − ẏẍ)/v²,  v̇ = (ẋẍ + ẏÿ)/v
//   θ̈ = (ẋ y⃛ − ẏ x⃛)/v² − 2 θ̇ v̇ / v
//   ω_{R,L} = (v ± l_w θ̇)/R,  ω̇_{R,L} = (v̇ ± l_w θ̈)/R
//   U = (ω̇ + a2 ω + a3 sgn ω)/a1          (43) solved for the voltage
//
// The map assumes forward motion (v > 0); at v = 0 the heading is not defined
// by z, so the flat parameterization starts every horizon at a small minimum
// speed in the measured heading.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "common/models/wheeled.h"
#include "common/rhc/shooting.h"
#include "common/rhc/trajectory.h"
#include "common/spline/cubic_spline.h"

namespace drhc {

// z and its derivatives: d[0] = (x, y), d[1] = (ẋ, ẏ), d[2], d[3].
struct WheeledFlatOutputs {
  Eigen::Vector2d d[4];
};

// The flat map for any scalar type (double, or autodiff for the Jacobians).
// Outputs θ, ω_L, ω_R, U_L, U_R.
template <class S>
void WheeledFlatMap(const WheeledParams& p, double sgn_eps, const S& xd, const S& yd, const S& xdd,
                    const S& ydd, const S& xddd, const S& yddd, S* theta, S* omega_l, S* omega_r,
                    S* u_l, S* u_r) {
  using std::atan2;
  using std::sqrt;
  using std::tanh;
  const S v2 = xd * xd + yd * yd;
  const S v = sqrt(v2);
  *theta = atan2(yd, xd);
  const S theta_dot = (xd * ydd - yd * xdd) / v2;
  const S v_dot = (xd * xdd + yd * ydd) / v;
  const S theta_ddot = (xd * yddd - yd * xddd) / v2 - 2.0 * theta_dot * v_dot / v;
  const double R = p.wheel_radius_m, l = p.half_axle_m;
  *omega_r = (v + l * theta_dot) / R;
  *omega_l = (v - l * theta_dot) / R;
  const S omega_r_dot = (v_dot + l * theta_ddot) / R;
  const S omega_l_dot = (v_dot - l * theta_ddot) / R;
  *u_r = (omega_r_dot + p.a2_right * *omega_r + p.a3_right * tanh(*omega_r / sgn_eps)) / p.a1_right;
  *u_l = (omega_l_dot + p.a2_left * *omega_l + p.a3_left * tanh(*omega_l / sgn_eps)) / p.a1_left;
}

// z, ż, z̈, z⃛ from a state and input (smooth friction). The component of z⃛
// along the velocity (v̈) is not set by (x, u); it is given.
WheeledFlatOutputs WheeledStateInputToFlat(const WheeledModel& model, const WheeledModel::State& x,
                                           const WheeledModel::Input& u, double v_ddot = 0.0);
void WheeledFlatToStateInput(const WheeledModel& model, const WheeledFlatOutputs& z,
                             WheeledModel::State* x, WheeledModel::Input* u);

struct FlatWheeledConfig {
  HorizonConfig horizon;
  double min_start_speed_m_s = 0.02;  // speed imposed at t when starting from rest
  int constraint_stride = 5;          // input limits checked every this many samples
};

// Decision variables: the control points of x(t) and y(t) except the first,
// which is the measured position. Constraints: the initial velocity and yaw
// rate (linear in p), and |U| ≤ U_max at every constraint_stride-th sample.
class FlatWheeledParameterization : public Parameterization {
 public:
  FlatWheeledParameterization(WheeledModel model, FlatWheeledConfig cfg);
  void set_initial_state(const WheeledModel::State& x0, double start_time_s);

  int num_variables() const override { return 2 * (nc_ - 1); }
  int num_states() const override { return WheeledModel::kNx; }
  int num_inputs() const override { return WheeledModel::kNu; }
  int num_stages() const override { return cfg_.horizon.interpolation_points; }
  void VariableBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const override;
  void Evaluate(const Eigen::VectorXd& p, bool with_sensitivities,
                TrajectorySamples* out) const override;
  int num_constraints() const override;
  void ConstraintBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const override;
  void Constraints(const Eigen::VectorXd& p, Eigen::VectorXd* g,
                   Eigen::MatrixXd* dg_dp) const override;

  // Initial guess: a straight line along the current heading at the current
  // speed (what a cold start uses).
  Eigen::VectorXd StraightLineGuess() const;
  // Decision variables reproducing a given position trajectory (x, y) at the
  // knots: the warm start from a previous flat plan.
  Eigen::VectorXd FromKnotPositions(const Eigen::MatrixXd& knot_xy) const;
  const SplineBasis& basis() const { return basis_; }

 private:
  // State, input and their sensitivities at sample k (each output optional).
  void Sample(int k, const Eigen::VectorXd& cx, const Eigen::VectorXd& cy, Eigen::VectorXd* x,
              Eigen::VectorXd* u, Eigen::MatrixXd* dx_dp, Eigen::MatrixXd* du_dp) const;
  Eigen::VectorXd FullX(const Eigen::VectorXd& p) const;
  Eigen::VectorXd FullY(const Eigen::VectorXd& p) const;

  WheeledModel model_;
  FlatWheeledConfig cfg_;
  int nc_;
  SplineBasis basis_;
  double dt_;
  std::vector<Eigen::MatrixXd> D_;  // D_[d](k, j): d-th derivative rows at t_k, k = 0..N
  WheeledModel::State x0_ = WheeledModel::State::Zero();
  double start_time_s_ = 0.0;
  double v0_ = 0.0, theta0_ = 0.0, theta_dot0_ = 0.0;
  std::vector<int> constrained_samples_;
};

}  // namespace drhc
