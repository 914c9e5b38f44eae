// A nonlinear least-squares program, the shape of every local RHC problem:
//
//   min_p  Σ_i r_i(p)²   s.t.  p_lo ≤ p ≤ p_hi,  g_lo ≤ g(p) ≤ g_hi
//
// The residuals come with their exact Jacobian J = ∂r/∂p; the solver builds the
// gradient 2 Jᵀr and the Gauss-Newton Hessian 2 JᵀJ from them. Dense storage:
// these problems have 4-40 variables.
#pragma once

#include <Eigen/Core>

namespace drhc {

class LeastSquaresNlp {
 public:
  virtual ~LeastSquaresNlp() = default;

  virtual int num_variables() const = 0;
  virtual int num_residuals() const = 0;
  virtual int num_constraints() const { return 0; }

  virtual void VariableBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const = 0;
  virtual void ConstraintBounds(Eigen::VectorXd* /*lower*/, Eigen::VectorXd* /*upper*/) const {}

  // r (num_residuals) and, when dr_dp is non-null, J (num_residuals × n).
  virtual void Residuals(const Eigen::VectorXd& p, Eigen::VectorXd* r,
                         Eigen::MatrixXd* dr_dp) const = 0;
  // g (num_constraints) and, when dg_dp is non-null, ∂g/∂p (num_constraints × n).
  virtual void Constraints(const Eigen::VectorXd& /*p*/, Eigen::VectorXd* /*g*/,
                           Eigen::MatrixXd* /*dg_dp*/) const {}

  // JᵀJ of a Jacobian this problem returned, into *JtJ (n × n; the
  // solvers' Gauss-Newton Hessian). A problem whose J is block-sparse (the
  // centralized one: each vehicle's rows touch its own variables) overrides
  // it with the block products.
  virtual void NormalMatrix(const Eigen::MatrixXd& J, Eigen::MatrixXd* JtJ) const {
    JtJ->noalias() = J.transpose() * J;
  }

  // Jᵀr (half the cost's gradient) into *out, for the same reason.
  virtual void TransposeTimes(const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                              Eigen::VectorXd* out) const {
    out->noalias() = J.transpose() * r;
  }

  double Cost(const Eigen::VectorXd& p) const {
    Eigen::VectorXd r;
    Residuals(p, &r, nullptr);
    return r.squaredNorm();
  }
};

}  // namespace drhc
