// Samples of a predicted trajectory over one horizon, with their sensitivities
// to the decision variables p. This is the contract between a
// parameterization (inputs as splines, or flat outputs) and the cost terms.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace drhc {

struct TrajectorySamples {
  double start_time_s = 0.0;  // absolute time of x[0] (global time, s)
  double dt_s = 0.0;          // spacing of the N_i samples: T / N_i
  // x[k] at t_k = start + k·dt for k = 0..N; u[k] is applied over [t_k, t_k+1),
  // k = 0..N-1.
  std::vector<Eigen::VectorXd> x;
  std::vector<Eigen::VectorXd> u;
  // ∂x[k]/∂p (n_x × n) and ∂u[k]/∂p (n_u × n); filled only when asked for.
  std::vector<Eigen::MatrixXd> dx_dp;
  std::vector<Eigen::MatrixXd> du_dp;

  int num_stages() const { return static_cast<int>(u.size()); }
  double time_s(int k) const { return start_time_s + k * dt_s; }
};

// Maps decision variables to a trajectory. Fixed structure: sizes never change
// after construction.
class Parameterization {
 public:
  virtual ~Parameterization() = default;
  virtual int num_variables() const = 0;
  virtual int num_states() const = 0;
  virtual int num_inputs() const = 0;
  virtual int num_stages() const = 0;
  virtual void VariableBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const = 0;
  virtual void Evaluate(const Eigen::VectorXd& p, bool with_sensitivities,
                        TrajectorySamples* out) const = 0;
  // Extra constraints some parameterizations need (the flat form's input
  // limits and initial conditions).
  virtual int num_constraints() const { return 0; }
  virtual void ConstraintBounds(Eigen::VectorXd*, Eigen::VectorXd*) const {}
  virtual void Constraints(const Eigen::VectorXd&, Eigen::VectorXd*, Eigen::MatrixXd*) const {}
};

}  // namespace drhc
