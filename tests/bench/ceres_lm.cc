#include "tests/bench/ceres_lm.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <limits>
#include <memory>

#include "common/solver/dense_lm.h"

namespace drhc {
namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The problem's residuals as one Ceres cost of one parameter block. Ceres
// minimizes ½‖r‖² (the same minimizer as Σ r²) and wants J row-major.
class NlpCost final : public ceres::CostFunction {
 public:
  NlpCost(int n, int m) : p_(n), r_(m), J_(m, n) {
    set_num_residuals(m);
    mutable_parameter_block_sizes()->push_back(n);
  }
  void set_nlp(const LeastSquaresNlp* nlp) { nlp_ = nlp; }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int n = static_cast<int>(p_.size()), m = static_cast<int>(r_.size());
    p_ = Eigen::Map<const Eigen::VectorXd>(parameters[0], n);
    const bool want_j = jacobians != nullptr && jacobians[0] != nullptr;
    nlp_->Residuals(p_, &r_, want_j ? &J_ : nullptr);
    if (r_.size() != m || !r_.allFinite()) return false;
    Eigen::Map<Eigen::VectorXd>(residuals, m) = r_;
    if (want_j) {
      if (!J_.allFinite()) return false;
      Eigen::Map<RowMajorMatrix>(jacobians[0], m, n) = J_;
    }
    return true;
  }

 private:
  const LeastSquaresNlp* nlp_ = nullptr;
  mutable Eigen::VectorXd p_, r_;
  mutable Eigen::MatrixXd J_;
};

class CeresLm final : public BoxBackend {
 public:
  explicit CeresLm(const SolverOptions& o) {
    options_.minimizer_type = ceres::TRUST_REGION;
    options_.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    options_.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
    options_.dense_linear_algebra_library_type = ceres::EIGEN;
    options_.max_num_iterations = o.lm_max_iterations;
    options_.function_tolerance = o.lm_relative_decrease;
    options_.gradient_tolerance = o.lm_gradient_tolerance;
    // dense_lm has no step-length stop and accepts a step at 1e-4 of the
    // predicted decrease: the same here (Ceres's defaults are 1e-8, 1e-3).
    options_.parameter_tolerance = std::numeric_limits<double>::epsilon();
    options_.min_relative_decrease = 1e-4;
    options_.num_threads = 1;
    options_.logging_type = ceres::SILENT;
    options_.minimizer_progress_to_stdout = false;
    set_time_budget_s(o.time_budget_s);
  }

  void set_time_budget_s(double s) override {
    // Ceres's default (1e9 s) stands for "none", as ≤ 0 does in the facade.
    options_.max_solver_time_in_seconds = s > 0.0 ? s : 1e9;
  }

  void Solve(const LeastSquaresNlp& nlp, const WarmStart& start, SolveResult* out) override {
    SolveResult& result = *out;
    const int n = nlp.num_variables(), m = nlp.num_residuals();
    if (!StartBoxSolve(nlp, start, out)) return;
    if (n != n_ || m != m_) Build(n, m);
    nlp.VariableBounds(&lo_, &hi_);
    cost_->set_nlp(&nlp);
    // Ceres refuses a start outside its bounds: the warm start, projected.
    p_ = start.p.cwiseMax(lo_).cwiseMin(hi_);
    for (int i = 0; i < n; ++i) {
      problem_->SetParameterLowerBound(p_.data(), i, lo_[i]);
      problem_->SetParameterUpperBound(p_.data(), i, hi_[i]);
    }
    ceres::Solve(options_, problem_.get(), &summary_);
    result.solution.p = p_;
    result.iterations = summary_.num_successful_steps + summary_.num_unsuccessful_steps;
    result.solve_time_s = summary_.total_time_in_seconds;
    result.cost = 2.0 * summary_.final_cost;
    switch (summary_.termination_type) {
      case ceres::CONVERGENCE:
        result.status = SolveStatus::kSuccess;
        break;
      case ceres::NO_CONVERGENCE:
        result.status = summary_.total_time_in_seconds >= options_.max_solver_time_in_seconds
                            ? SolveStatus::kTimeBudgetExceeded
                            : SolveStatus::kMaxIterations;
        break;
      default:  // FAILURE, USER_FAILURE: bad numbers or a failed factorization
        result.status = SolveStatus::kNumericalError;
        break;
    }
  }

 private:
  void Build(int n, int m) {
    n_ = n;
    m_ = m;
    p_.resize(n);
    cost_ = std::make_unique<NlpCost>(n, m);
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_ = std::make_unique<ceres::Problem>(po);
    problem_->AddResidualBlock(cost_.get(), nullptr, p_.data());
  }

  ceres::Solver::Options options_;
  ceres::Solver::Summary summary_;
  int n_ = -1, m_ = -1;
  Eigen::VectorXd p_, lo_, hi_;  // p_ is the parameter block Ceres works in
  std::unique_ptr<NlpCost> cost_;
  std::unique_ptr<ceres::Problem> problem_;
};

}  // namespace

BoxBackendFactory CeresBackend() {
  return [](const SolverOptions& o) -> std::unique_ptr<BoxBackend> {
    return std::make_unique<CeresLm>(o);
  };
}

}  // namespace drhc
