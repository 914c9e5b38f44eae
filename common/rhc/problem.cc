#include "common/rhc/problem.h"

namespace drhc {

RhcProblem::RhcProblem(const Parameterization* parameterization, std::vector<const CostTerm*> terms)
    : param_(parameterization), terms_(std::move(terms)) {
  for (const CostTerm* t : terms_) {
    has_rate_ = has_rate_ || t->uses_previous_input();
    stage_rows_ += t->stage_rows();
    terminal_rows_ += t->terminal_rows();
  }
  num_residuals_ = param_->num_stages() * stage_rows_ + terminal_rows_;
  const int rows = std::max(stage_rows_, terminal_rows_);
  rx_.resize(rows, param_->num_states());
  ru_.resize(rows, param_->num_inputs());
  rup_.resize(rows, param_->num_inputs());
}

void RhcProblem::Residuals(const Eigen::VectorXd& p, Eigen::VectorXd* r,
                           Eigen::MatrixXd* dr_dp) const {
  const bool jac = dr_dp != nullptr;
  param_->Evaluate(p, jac, &samples_);
  const int N = samples_.num_stages();
  r->setZero(num_residuals_);
  if (jac) dr_dp->resize(num_residuals_, p.size());  // every row block is assigned below
  Stage s;
  s.dt_s = samples_.dt_s;
  s.x0 = &samples_.x[0];
  int row0 = 0;
  for (int k = 1; k <= N + 1; ++k) {
    s.terminal = k == N + 1;
    s.k = s.terminal ? N : k;
    s.t_s = samples_.time_s(s.k);
    s.x = &samples_.x[s.k];
    s.u = &samples_.u[s.k - 1];
    s.u_prev = s.k >= 2 ? &samples_.u[s.k - 2] : nullptr;
    const int rows = s.terminal ? terminal_rows_ : stage_rows_;
    rx_.topRows(rows).setZero();
    ru_.topRows(rows).setZero();
    if (has_rate_) rup_.topRows(rows).setZero();
    int offset = 0;
    for (const CostTerm* t : terms_) {
      const int n = s.terminal ? t->terminal_rows() : t->stage_rows();
      if (n == 0) continue;
      t->Evaluate(s, r->segment(row0 + offset, n), rx_.middleRows(offset, n),
                  ru_.middleRows(offset, n), rup_.middleRows(offset, n));
      offset += n;
    }
    if (jac && rows > 0) {
      dr_dp->middleRows(row0, rows).noalias() =
          rx_.topRows(rows) * samples_.dx_dp[s.k] + ru_.topRows(rows) * samples_.du_dp[s.k - 1];
      if (s.u_prev != nullptr && has_rate_) {
        dr_dp->middleRows(row0, rows).noalias() += rup_.topRows(rows) * samples_.du_dp[s.k - 2];
      }
    }
    row0 += rows;
  }
}

}  // namespace drhc
