#include "common/rhc/flat_wheeled.h"

#include <algorithm>
#include <unsupported/Eigen/AutoDiff>

namespace drhc {
namespace {

constexpr double kSgnEps = 0.05;  // same smoothing as the optimizer's model
using Deriv6 = Eigen::Matrix<double, 6, 1>;
using AD = Eigen::AutoDiffScalar<Deriv6>;

}  // namespace

WheeledFlatOutputs WheeledStateInputToFlat(const WheeledModel& model, const WheeledModel::State& x,
                                           const WheeledModel::Input& u, double v_ddot) {
  const WheeledParams& p = model.params();
  const double R = p.wheel_radius_m, l = p.half_axle_m;
  const WheeledModel::State dx = model.f(x, u);
  const double th = x[WheeledModel::kTheta];
  const double wl = x[WheeledModel::kOmegaL], wr = x[WheeledModel::kOmegaR];
  const double v = 0.5 * R * (wr + wl);
  const double th_d = R * (wr - wl) / (2.0 * l);
  const double v_d = 0.5 * R * (dx[WheeledModel::kOmegaR] + dx[WheeledModel::kOmegaL]);
  const double th_dd = R * (dx[WheeledModel::kOmegaR] - dx[WheeledModel::kOmegaL]) / (2.0 * l);
  const double c = std::cos(th), s = std::sin(th);
  WheeledFlatOutputs z;
  z.d[0] = Eigen::Vector2d(x[WheeledModel::kX], x[WheeledModel::kY]);
  z.d[1] = Eigen::Vector2d(v * c, v * s);
  z.d[2] = Eigen::Vector2d(v_d * c - v * th_d * s, v_d * s + v * th_d * c);
  // d/dt of z̈: tangential part v̈ − v θ̇², normal part 2 v̇ θ̇ + v θ̈.
  const double tang = v_ddot - v * th_d * th_d, norm = 2.0 * v_d * th_d + v * th_dd;
  z.d[3] = Eigen::Vector2d(tang * c - norm * s, tang * s + norm * c);
  return z;
}

void WheeledFlatToStateInput(const WheeledModel& model, const WheeledFlatOutputs& z,
                             WheeledModel::State* x, WheeledModel::Input* u) {
  double th, wl, wr, ul, ur;
  WheeledFlatMap<double>(model.params(), kSgnEps, z.d[1].x(), z.d[1].y(), z.d[2].x(), z.d[2].y(),
                         z.d[3].x(), z.d[3].y(), &th, &wl, &wr, &ul, &ur);
  *x << z.d[0].x(), z.d[0].y(), th, wl, wr;
  *u << ul, ur;
}

FlatWheeledParameterization::FlatWheeledParameterization(WheeledModel model, FlatWheeledConfig cfg)
    : model_(model),
      cfg_(cfg),
      nc_(cfg.horizon.control_points),
      basis_(cfg.horizon.control_points, cfg.horizon.horizon_s, SplineEnds::kNotAKnot),
      dt_(cfg.horizon.horizon_s / cfg.horizon.interpolation_points) {
  const int N = cfg_.horizon.interpolation_points;
  Eigen::VectorXd times(N + 1);
  for (int k = 0; k <= N; ++k) times[k] = k * dt_;
  // The last sample sits exactly at T; nudge it inside so that derivatives
  // come from the last piece rather than the hold-outside rule.
  times[N] = cfg_.horizon.horizon_s * (1.0 - 1e-12);
  for (int d = 0; d < 4; ++d) D_.push_back(basis_.SampleMatrix(times, d));
  for (int k = 0; k < N; k += std::max(1, cfg_.constraint_stride))
    constrained_samples_.push_back(k);
}

void FlatWheeledParameterization::set_initial_state(const WheeledModel::State& x0,
                                                    double start_time_s) {
  x0_ = x0;
  start_time_s_ = start_time_s;
  const WheeledParams& p = model_.params();
  const double wl = x0[WheeledModel::kOmegaL], wr = x0[WheeledModel::kOmegaR];
  v0_ = std::max(0.5 * p.wheel_radius_m * (wl + wr), cfg_.min_start_speed_m_s);
  theta0_ = x0[WheeledModel::kTheta];
  theta_dot0_ = p.wheel_radius_m * (wr - wl) / (2.0 * p.half_axle_m);
}

void FlatWheeledParameterization::VariableBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const {
  // Positions are free; the inputs are limited through the constraints.
  lo->setConstant(num_variables(), -1e19);
  hi->setConstant(num_variables(), 1e19);
}

Eigen::VectorXd FlatWheeledParameterization::FullX(const Eigen::VectorXd& p) const {
  Eigen::VectorXd c(nc_);
  c[0] = x0_[WheeledModel::kX];
  c.tail(nc_ - 1) = p.head(nc_ - 1);
  return c;
}

Eigen::VectorXd FlatWheeledParameterization::FullY(const Eigen::VectorXd& p) const {
  Eigen::VectorXd c(nc_);
  c[0] = x0_[WheeledModel::kY];
  c.tail(nc_ - 1) = p.tail(nc_ - 1);
  return c;
}

void FlatWheeledParameterization::Sample(int k, const Eigen::VectorXd& cx,
                                         const Eigen::VectorXd& cy, Eigen::VectorXd* x,
                                         Eigen::VectorXd* u, Eigen::MatrixXd* dx_dp,
                                         Eigen::MatrixXd* du_dp) const {
  const int n = num_variables(), m = nc_ - 1;
  // Derivative values with their gradients w.r.t. (ẋ, ẏ, ẍ, ÿ, x⃛, y⃛).
  AD vx[4], vy[4];
  for (int d = 1; d < 4; ++d) {
    vx[d] = AD(D_[d].row(k).dot(cx), Deriv6::Zero());
    vy[d] = AD(D_[d].row(k).dot(cy), Deriv6::Zero());
    vx[d].derivatives()[2 * (d - 1)] = 1.0;
    vy[d].derivatives()[2 * (d - 1) + 1] = 1.0;
  }
  AD th, wl, wr, ul, ur;
  WheeledFlatMap<AD>(model_.params(), kSgnEps, vx[1], vy[1], vx[2], vy[2], vx[3], vy[3], &th, &wl,
                     &wr, &ul, &ur);
  if (x != nullptr) {
    x->resize(5);
    *x << D_[0].row(k).dot(cx), D_[0].row(k).dot(cy), th.value(), wl.value(), wr.value();
  }
  if (u != nullptr) *u = Eigen::Vector2d(ul.value(), ur.value());
  if (dx_dp == nullptr && du_dp == nullptr) return;
  // ∂(derivative values)/∂p: 6 × n, x part then y part.
  Eigen::Matrix<double, 6, Eigen::Dynamic> dz(6, n);
  dz.setZero();
  for (int d = 1; d < 4; ++d) {
    dz.block(2 * (d - 1), 0, 1, m) = D_[d].row(k).tail(m);
    dz.block(2 * (d - 1) + 1, m, 1, m) = D_[d].row(k).tail(m);
  }
  if (dx_dp != nullptr) {
    dx_dp->setZero(5, n);
    dx_dp->block(0, 0, 1, m) = D_[0].row(k).tail(m);
    dx_dp->block(1, m, 1, m) = D_[0].row(k).tail(m);
    dx_dp->row(2) = th.derivatives().transpose() * dz;
    dx_dp->row(3) = wl.derivatives().transpose() * dz;
    dx_dp->row(4) = wr.derivatives().transpose() * dz;
  }
  if (du_dp != nullptr) {
    du_dp->resize(2, n);
    du_dp->row(0) = ul.derivatives().transpose() * dz;
    du_dp->row(1) = ur.derivatives().transpose() * dz;
  }
}

void FlatWheeledParameterization::Evaluate(const Eigen::VectorXd& p, bool with_sensitivities,
                                           TrajectorySamples* out) const {
  const int N = cfg_.horizon.interpolation_points;
  const Eigen::VectorXd cx = FullX(p), cy = FullY(p);
  out->start_time_s = start_time_s_;
  out->dt_s = dt_;
  out->x.resize(N + 1);
  out->u.resize(N);
  if (with_sensitivities) {
    out->dx_dp.resize(N + 1);
    out->du_dp.resize(N);
  }
  for (int k = 0; k <= N; ++k) {
    const bool input = k < N;  // the last sample is a state only
    Sample(k, cx, cy, &out->x[k], input ? &out->u[k] : nullptr,
           with_sensitivities ? &out->dx_dp[k] : nullptr,
           with_sensitivities && input ? &out->du_dp[k] : nullptr);
  }
}

int FlatWheeledParameterization::num_constraints() const {
  return 3 + 2 * static_cast<int>(constrained_samples_.size());
}

void FlatWheeledParameterization::ConstraintBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const {
  const int m = num_constraints();
  lo->resize(m);
  hi->resize(m);
  const double c = std::cos(theta0_), s = std::sin(theta0_);
  (*lo)[0] = (*hi)[0] = v0_ * c;
  (*lo)[1] = (*hi)[1] = v0_ * s;
  (*lo)[2] = (*hi)[2] = v0_ * v0_ * theta_dot0_;
  const double umax = model_.params().voltage_limit_v;
  lo->tail(m - 3).setConstant(-umax);
  hi->tail(m - 3).setConstant(umax);
}

void FlatWheeledParameterization::Constraints(const Eigen::VectorXd& p, Eigen::VectorXd* g,
                                              Eigen::MatrixXd* dg_dp) const {
  const int n = num_variables(), m = nc_ - 1;
  const Eigen::VectorXd cx = FullX(p), cy = FullY(p);
  g->resize(num_constraints());
  if (dg_dp != nullptr) dg_dp->setZero(num_constraints(), n);
  // ẋ(0), ẏ(0) and ẋ(0)ÿ(0) − ẏ(0)ẍ(0) with ẋ(0), ẏ(0) at their required
  // values (so the yaw-rate condition stays linear).
  const double xd0 = v0_ * std::cos(theta0_), yd0 = v0_ * std::sin(theta0_);
  (*g)[0] = D_[1].row(0).dot(cx);
  (*g)[1] = D_[1].row(0).dot(cy);
  (*g)[2] = xd0 * D_[2].row(0).dot(cy) - yd0 * D_[2].row(0).dot(cx);
  if (dg_dp != nullptr) {
    dg_dp->block(0, 0, 1, m) = D_[1].row(0).tail(m);
    dg_dp->block(1, m, 1, m) = D_[1].row(0).tail(m);
    dg_dp->block(2, 0, 1, m) = -yd0 * D_[2].row(0).tail(m);
    dg_dp->block(2, m, 1, m) = xd0 * D_[2].row(0).tail(m);
  }
  // Only the constrained samples: the whole trajectory is not needed here.
  Eigen::VectorXd u;
  Eigen::MatrixXd du;
  for (size_t i = 0; i < constrained_samples_.size(); ++i) {
    Sample(constrained_samples_[i], cx, cy, nullptr, &u, nullptr, dg_dp != nullptr ? &du : nullptr);
    g->segment<2>(3 + 2 * i) = u;
    if (dg_dp != nullptr) dg_dp->middleRows(3 + 2 * i, 2) = du;
  }
}

Eigen::VectorXd FlatWheeledParameterization::StraightLineGuess() const {
  Eigen::MatrixXd knots(2, nc_);
  for (int j = 0; j < nc_; ++j) {
    const double t = basis_.knot_time_s(j);
    knots(0, j) = x0_[WheeledModel::kX] + v0_ * t * std::cos(theta0_);
    knots(1, j) = x0_[WheeledModel::kY] + v0_ * t * std::sin(theta0_);
  }
  return FromKnotPositions(knots);
}

Eigen::VectorXd FlatWheeledParameterization::FromKnotPositions(
    const Eigen::MatrixXd& knot_xy) const {
  Eigen::VectorXd p(num_variables());
  p.head(nc_ - 1) = knot_xy.row(0).tail(nc_ - 1).transpose();
  p.tail(nc_ - 1) = knot_xy.row(1).tail(nc_ - 1).transpose();
  return p;
}

}  // namespace drhc
