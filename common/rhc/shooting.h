// Input parameterization + integration (single shooting), for any model:
// each input channel is a natural cubic spline through N_c control points over
// the horizon T (the decision variables, bounded by the input limits), sampled
// at the N_i interval starts and held over each interval; the state is
// integrated with RK4 and its sensitivities propagated exactly,
//   ∂x_{k+1}/∂p = A_k ∂x_k/∂p + B_k ∂u_k/∂p.
//
// Note: bounds on the control points bound the spline at its knots; between
// knots a natural cubic can overshoot slightly (the radio saturates anyway).
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "common/models/integrate.h"
#include "common/rhc/trajectory.h"
#include "common/spline/cubic_spline.h"

namespace drhc {

struct HorizonConfig {
  double horizon_s = 1.0;         // T
  int control_points = 4;         // N_c per input channel
  int interpolation_points = 50;  // N_i
};

template <class Model>
class ShootingParameterization : public Parameterization {
 public:
  using State = typename Model::State;
  using Input = typename Model::Input;
  static constexpr int kNx = Model::kNx;
  static constexpr int kNu = Model::kNu;

  ShootingParameterization(Model model, HorizonConfig cfg)
      : model_(model),
        cfg_(cfg),
        basis_(cfg.control_points, cfg.horizon_s),
        dt_(cfg.horizon_s / cfg.interpolation_points) {
    const int N = cfg.interpolation_points, nc = cfg.control_points;
    Eigen::VectorXd times(N);
    for (int k = 0; k < N; ++k) times[k] = k * dt_;
    sample_ = basis_.SampleMatrix(times);
    // ∂u_k/∂p is constant: block-diagonal copies of the sample row.
    du_dp_.assign(N, Eigen::MatrixXd::Zero(kNu, kNu * nc));
    for (int k = 0; k < N; ++k) {
      for (int c = 0; c < kNu; ++c) du_dp_[k].block(c, c * nc, 1, nc) = sample_.row(k);
    }
  }

  void set_initial_state(const State& x0, double start_time_s) {
    x0_ = x0;
    start_time_s_ = start_time_s;
  }

  int num_variables() const override { return kNu * cfg_.control_points; }
  int num_states() const override { return kNx; }
  int num_inputs() const override { return kNu; }
  int num_stages() const override { return cfg_.interpolation_points; }
  void VariableBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const override {
    const int nc = cfg_.control_points;
    lo->resize(num_variables());
    hi->resize(num_variables());
    for (int c = 0; c < kNu; ++c) {
      lo->segment(c * nc, nc).setConstant(model_.InputLower()[c]);
      hi->segment(c * nc, nc).setConstant(model_.InputUpper()[c]);
    }
  }

  void Evaluate(const Eigen::VectorXd& p, bool with_sensitivities,
                TrajectorySamples* out) const override {
    const int N = cfg_.interpolation_points, nc = cfg_.control_points;
    out->start_time_s = start_time_s_;
    out->dt_s = dt_;
    out->x.resize(N + 1);
    out->u.resize(N);
    if (with_sensitivities) {
      out->du_dp = du_dp_;
      out->dx_dp.resize(N + 1);
      out->dx_dp[0].setZero(kNx, num_variables());
    }
    Eigen::Matrix<double, Eigen::Dynamic, kNu>& samples = input_samples_;
    samples.resize(N, kNu);
    for (int c = 0; c < kNu; ++c) samples.col(c).noalias() = sample_ * p.segment(c * nc, nc);
    State x = x0_;
    out->x[0] = x;
    typename Model::StateJacobian A;
    typename Model::InputJacobian B;
    for (int k = 0; k < N; ++k) {
      const Input u = samples.row(k).transpose();
      out->u[k] = u;
      if (with_sensitivities) {
        x = Rk4Step(model_, x, u, dt_, &A, &B);
        out->dx_dp[k + 1].noalias() = A * out->dx_dp[k] + B * du_dp_[k];
      } else {
        x = Rk4Step(model_, x, u, dt_);
      }
      out->x[k + 1] = x;
    }
  }

  // The decision vector p of a problem that started at start_s as input
  // trajectories in absolute time.
  SplineTrajectory ToTrajectory(const Eigen::VectorXd& p, double start_s) const {
    const int nc = cfg_.control_points;
    Eigen::MatrixXd values(kNu, nc);
    for (int c = 0; c < kNu; ++c) values.row(c) = p.segment(c * nc, nc).transpose();
    return SplineTrajectory(basis_, start_s, std::move(values));
  }
  // p clamped to VariableBounds, in place.
  void ClampToBounds(Eigen::VectorXd* p) const {
    const int nc = cfg_.control_points;
    for (int c = 0; c < kNu; ++c) {
      p->segment(c * nc, nc) = p->segment(c * nc, nc)
                                   .cwiseMax(model_.InputLower()[c])
                                   .cwiseMin(model_.InputUpper()[c]);
    }
  }
  // The control points of a problem that started at start_s re-anchored
  // delta_s later, into *out: the warm-start shift of receding horizon
  // control, without building trajectories. Every spline value is linear in
  // the control points, so shifted = W(δ) c per channel, with W's row j the
  // basis row at δ + τ_j (held at the end value past the horizon); W is kept
  // for the last δ, so a steady run computes it once and allocates nothing.
  // δ = t − t_prev comes from floating-point times and differs from one step
  // to the next in its last bits: within 1 ns it is the same shift.
  void Shift(const Eigen::VectorXd& p, double delta_s, Eigen::VectorXd* out) const {
    const int nc = cfg_.control_points;
    if (shift_.rows() != nc || std::abs(delta_s - shift_delta_s_) > 1e-9) {
      shift_.resize(nc, nc);
      for (int j = 0; j < nc; ++j) shift_.row(j) = basis_.Row(delta_s + basis_.knot_time_s(j));
      shift_delta_s_ = delta_s;
    }
    out->resize(num_variables());
    for (int c = 0; c < kNu; ++c) {
      out->segment(c * nc, nc).noalias() = shift_ * p.segment(c * nc, nc);
    }
  }
  const Model& model() const { return model_; }
  void set_model(const Model& m) { model_ = m; }
  const HorizonConfig& config() const { return cfg_; }
  const SplineBasis& basis() const { return basis_; }

 private:
  Model model_;
  HorizonConfig cfg_;
  SplineBasis basis_;
  double dt_;
  Eigen::MatrixXd sample_;
  std::vector<Eigen::MatrixXd> du_dp_;
  State x0_ = State::Zero();
  double start_time_s_ = 0.0;
  // Buffers reused by every evaluation and shift (one controller per object).
  mutable Eigen::Matrix<double, Eigen::Dynamic, kNu> input_samples_;
  mutable Eigen::MatrixXd shift_;
  mutable double shift_delta_s_ = 0.0;
};

}  // namespace drhc
