// The local RHC problem as a least-squares NLP: a parameterization maps the
// decision variables to a predicted trajectory, the cost terms turn its stages
// into residuals, and the chain rule gives ∂r/∂p = ∂r/∂x_k·∂x_k/∂p +
// ∂r/∂u_{k-1}·∂u_{k-1}/∂p.
#pragma once

#include <vector>

#include "common/cost/terms.h"
#include "common/rhc/trajectory.h"
#include "common/solver/nlp.h"

namespace drhc {

class RhcProblem : public LeastSquaresNlp {
 public:
  // The parameterization and the terms must outlive the problem.
  RhcProblem(const Parameterization* parameterization, std::vector<const CostTerm*> terms);

  int num_variables() const override { return param_->num_variables(); }
  int num_residuals() const override { return num_residuals_; }
  int num_constraints() const override { return param_->num_constraints(); }
  void VariableBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const override {
    param_->VariableBounds(lo, hi);
  }
  void ConstraintBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const override {
    param_->ConstraintBounds(lo, hi);
  }
  void Residuals(const Eigen::VectorXd& p, Eigen::VectorXd* r,
                 Eigen::MatrixXd* dr_dp) const override;
  void Constraints(const Eigen::VectorXd& p, Eigen::VectorXd* g,
                   Eigen::MatrixXd* dg_dp) const override {
    param_->Constraints(p, g, dg_dp);
  }
  // The trajectory (and, if the Jacobian was asked for, its sensitivities)
  // of the last Residuals call: the joint problem reads its members' here.
  const TrajectorySamples& samples() const { return samples_; }
  const Parameterization& parameterization() const { return *param_; }

 private:
  const Parameterization* param_;
  std::vector<const CostTerm*> terms_;
  int stage_rows_ = 0, terminal_rows_ = 0, num_residuals_ = 0;
  bool has_rate_ = false;  // some term depends on u_{k-2}
  // Scratch reused by every evaluation (the solver calls from one thread).
  mutable TrajectorySamples samples_;
  mutable Eigen::MatrixXd rx_, ru_, rup_;
};

}  // namespace drhc
