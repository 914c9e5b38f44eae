// The Ipopt backend: a TNLP adapter over LeastSquaresNlp, and the algorithm
// built with the dense linear solver (or MUMPS). With
// ipopt_dense_linear_solver.cc, the only file that includes Ipopt.
#include <IpAlgBuilder.hpp>
#include <IpIpoptApplication.hpp>
#include <IpStdAugSystemSolver.hpp>
#include <IpTNLP.hpp>
#include <IpTNLPAdapter.hpp>
#include <IpTSymLinearSolver.hpp>
#include <chrono>
#include <cmath>
#include <exception>

#include "common/solver/dense_lm.h"
#include "common/solver/ipopt_dense_linear_solver.h"
#include "common/solver/solver.h"

namespace drhc {

std::string_view ToString(SolveStatus status) {
  switch (status) {
    case SolveStatus::kSuccess:
      return "success";
    case SolveStatus::kAcceptable:
      return "acceptable";
    case SolveStatus::kMaxIterations:
      return "max_iterations";
    case SolveStatus::kTimeBudgetExceeded:
      return "time_budget_exceeded";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kNumericalError:
      return "numerical_error";
    case SolveStatus::kInvalidProblem:
      return "invalid_problem";
    case SolveStatus::kNotSolved:
      return "not_solved";
  }
  return "unknown";
}

std::string_view ToString(SolverBackend b) {
  return b == SolverBackend::kIpopt ? "ipopt" : "dense_lm";
}

std::string_view ToString(IpoptLinearSolver s) {
  return s == IpoptLinearSolver::kDense ? "dense" : "mumps";
}

std::string_view ToString(IpoptMuOracle o) {
  return o == IpoptMuOracle::kProbing ? "probing" : "quality_function";
}

namespace {

using Clock = std::chrono::steady_clock;
using Ipopt::Index;
using Ipopt::Number;

SolveStatus FromIpopt(Ipopt::SolverReturn s) {
  switch (s) {
    case Ipopt::SUCCESS:
      return SolveStatus::kSuccess;
    case Ipopt::STOP_AT_ACCEPTABLE_POINT:
      return SolveStatus::kAcceptable;
    case Ipopt::MAXITER_EXCEEDED:
      return SolveStatus::kMaxIterations;
    case Ipopt::CPUTIME_EXCEEDED:
    case Ipopt::USER_REQUESTED_STOP:  // only our wall-clock deadline stops it
      return SolveStatus::kTimeBudgetExceeded;
    case Ipopt::LOCAL_INFEASIBILITY:
      return SolveStatus::kInfeasible;
    case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM:
    case Ipopt::INVALID_NUMBER_DETECTED:
      return SolveStatus::kNumericalError;
    default:
      return SolveStatus::kNumericalError;
  }
}

// Presents the current LeastSquaresNlp to Ipopt. One adapter lives as long as
// the Solver, so that Ipopt's ReOptimizeTNLP can reuse its structures.
class Adapter : public Ipopt::TNLP {
 public:
  const LeastSquaresNlp* nlp = nullptr;
  const WarmStart* start = nullptr;
  HessianMode hessian = HessianMode::kGaussNewton;
  double damping = 0.0;
  bool use_multipliers = false;
  Clock::time_point deadline = Clock::time_point::max();
  // Outputs of the last solve.
  SolveStatus status = SolveStatus::kInvalidProblem;
  int iterations = 0;
  double cost = 0.0;
  WarmStart* solution = nullptr;  // the caller's, written by finalize_solution
  bool finalized = false;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = nlp->num_variables();
    m = nlp->num_constraints();
    nnz_jac_g = n * m;
    nnz_h_lag = n * (n + 1) / 2;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    lo_.resize(n);
    hi_.resize(n);
    nlp->VariableBounds(&lo_, &hi_);
    Eigen::Map<Eigen::VectorXd>(x_l, n) = lo_;
    Eigen::Map<Eigen::VectorXd>(x_u, n) = hi_;
    if (m > 0) {
      lo_.resize(m);
      hi_.resize(m);
      nlp->ConstraintBounds(&lo_, &hi_);
      Eigen::Map<Eigen::VectorXd>(g_l, m) = lo_;
      Eigen::Map<Eigen::VectorXd>(g_u, m) = hi_;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          Index m, bool init_lambda, Number* lambda) override {
    if (init_x) Eigen::Map<Eigen::VectorXd>(x, n) = start->p;
    if (init_z) {
      if (!use_multipliers) return false;
      Eigen::Map<Eigen::VectorXd>(z_L, n) = start->z_lower;
      Eigen::Map<Eigen::VectorXd>(z_U, n) = start->z_upper;
    }
    if (init_lambda && m > 0) {
      if (start->lambda.size() == m) {
        Eigen::Map<Eigen::VectorXd>(lambda, m) = start->lambda;
      } else {
        Eigen::Map<Eigen::VectorXd>(lambda, m).setZero();
      }
    }
    return true;
  }

  bool eval_f(Index n, const Number* x, bool /*new_x*/, Number& obj) override {
    if (!Update(n, x, /*jacobian=*/false)) return false;
    obj = r_.squaredNorm();
    return std::isfinite(obj);
  }

  bool eval_grad_f(Index n, const Number* x, bool /*new_x*/, Number* grad) override {
    if (!Update(n, x, /*jacobian=*/true)) return false;
    nlp->TransposeTimes(J_, r_, &g_);
    Eigen::Map<Eigen::VectorXd>(grad, n) = 2.0 * g_;
    // A non-finite entry of J reaches Jᵀr (NaN·0 is NaN), so this is J's check too.
    return g_.allFinite();
  }

  bool eval_g(Index n, const Number* x, bool /*new_x*/, Index m, Number* g) override {
    if (m == 0) return true;
    Eigen::VectorXd gv(m);
    nlp->Constraints(Eigen::Map<const Eigen::VectorXd>(x, n), &gv, nullptr);
    Eigen::Map<Eigen::VectorXd>(g, m) = gv;
    return gv.allFinite();
  }

  bool eval_jac_g(Index n, const Number* x, bool /*new_x*/, Index m, Index /*nele*/, Index* iRow,
                  Index* jCol, Number* values) override {
    if (values == nullptr) {
      Index k = 0;
      for (Index i = 0; i < m; ++i) {
        for (Index j = 0; j < n; ++j, ++k) {
          iRow[k] = i;
          jCol[k] = j;
        }
      }
      return true;
    }
    Eigen::VectorXd gv(m);
    Eigen::MatrixXd dg(m, n);
    nlp->Constraints(Eigen::Map<const Eigen::VectorXd>(x, n), &gv, &dg);
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(values, m,
                                                                                       n) = dg;
    return dg.allFinite();
  }

  // kGaussNewton: ∇²L ≈ obj_factor · 2 JᵀJ, constraint curvature left out
  // (Ipopt accepts an inexact Hessian; the spline problems have bounds only).
  // kGradientDifferences: central differences of the exact Lagrangian
  // gradient obj_factor · 2 Jᵀr + Σ λ_i ∇g_i, constraint curvature included.
  bool eval_h(Index n, const Number* x, bool /*new_x*/, Number obj_factor, Index m,
              const Number* lambda, bool /*new_lambda*/, Index /*nele*/, Index* iRow, Index* jCol,
              Number* values) override {
    if (values == nullptr) {
      Index k = 0;
      for (Index i = 0; i < n; ++i) {
        for (Index j = 0; j <= i; ++j, ++k) {
          iRow[k] = i;
          jCol[k] = j;
        }
      }
      return true;
    }
    if (!Update(n, x, /*jacobian=*/true)) return false;
    Eigen::MatrixXd& H = H_;
    if (hessian == HessianMode::kGradientDifferences) {
      const Eigen::Map<const Eigen::VectorXd> lam(lambda, m);
      // Buffers shared by the 2n gradient evaluations of this call.
      Eigen::VectorXd r, g, grad_plus, grad_minus;
      Eigen::MatrixXd J, G;
      auto lagrangian_gradient = [&](const Eigen::VectorXd& p, Eigen::VectorXd* grad) {
        nlp->Residuals(p, &r, &J);
        nlp->TransposeTimes(J, r, grad);
        *grad *= 2.0 * obj_factor;
        if (m > 0) {
          nlp->Constraints(p, &g, &G);
          grad->noalias() += G.transpose() * lam;
        }
      };
      H.resize(n, n);
      Eigen::VectorXd p = x_;
      for (Index j = 0; j < n; ++j) {
        const double h = 1e-6 * std::max(1.0, std::abs(x_[j]));
        p[j] = x_[j] + h;
        lagrangian_gradient(p, &grad_plus);
        p[j] = x_[j] - h;
        lagrangian_gradient(p, &grad_minus);
        H.col(j) = (grad_plus - grad_minus) / (2.0 * h);
        p[j] = x_[j];
      }
      H = 0.5 * (H + H.transpose());
    } else {
      // A little Levenberg-Marquardt damping keeps 2 JᵀJ nonsingular in
      // directions the cost does not see (a follower's free bearing around a
      // single neighbour), which would otherwise make Ipopt refactorize for
      // inertia correction.
      H.resize(n, n);
      nlp->NormalMatrix(J_, &H);
      H *= 2.0 * obj_factor;
      H.diagonal().array() += obj_factor * damping;
    }
    Index k = 0;
    for (Index i = 0; i < n; ++i) {
      for (Index j = 0; j <= i; ++j) values[k++] = H(i, j);
    }
    return H.allFinite();
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number,
                             Number, Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations = iter;
    return Clock::now() < deadline;
  }

  void finalize_solution(Ipopt::SolverReturn s, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number*, const Number* lambda,
                         Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status = FromIpopt(s);
    cost = obj;
    solution->p = Eigen::Map<const Eigen::VectorXd>(x, n);
    solution->z_lower = Eigen::Map<const Eigen::VectorXd>(z_L, n);
    solution->z_upper = Eigen::Map<const Eigen::VectorXd>(z_U, n);
    solution->lambda = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    finalized = true;
  }

  void ResetCache() { cached_ = cached_jacobian_ = false; }

 private:
  // Ipopt's new_x flag goes to whichever callback comes first (often eval_g),
  // so the residual cache is keyed on the point itself. The Jacobian (n
  // sensitivity columns, several times the cost of r alone) is evaluated
  // only where a gradient or Hessian is asked for: the line search's trial
  // points need the cost only.
  bool Update(Index n, const Number* x, bool jacobian) {
    const Eigen::Map<const Eigen::VectorXd> p(x, n);
    if (!cached_ || p != x_) {
      x_ = p;
      cached_ = cached_jacobian_ = false;
    }
    if (cached_ && (cached_jacobian_ || !jacobian)) return true;
    nlp->Residuals(x_, &r_, jacobian ? &J_ : nullptr);
    // J's finiteness is checked where it is used: the gradient and the
    // Hessian (a pass over a joint problem's J costs more than its use).
    cached_ = r_.allFinite();
    cached_jacobian_ = cached_ && jacobian;
    return cached_;
  }

  bool cached_ = false, cached_jacobian_ = false;
  // Buffers sized by the first solve of a structure, then reused.
  Eigen::VectorXd x_, r_, g_, lo_, hi_;
  Eigen::MatrixXd J_, H_;
};

}  // namespace

struct Solver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<Adapter> adapter;
  Ipopt::SmartPtr<Ipopt::TNLPAdapter> nlp;      // adapter seen as Ipopt's NLP
  Ipopt::SmartPtr<Ipopt::AlgorithmBuilder> builder;
  int last_n = -1, last_m = -1;  // structure of the last solve, for ReOptimizeNLP
  bool initialized = false;
};

Solver::Solver(SolverOptions options) : options_(options) {
  if (options_.external) {
    box_ = options_.external(options_);
    return;
  }
  if (options_.backend == SolverBackend::kDenseLm) {
    box_ = std::make_unique<DenseLmSolver>(options_);
    return;
  }
  // The naive baseline keeps every Ipopt default, MUMPS included.
  if (options_.defaults_only) options_.ipopt_linear_solver = IpoptLinearSolver::kMumps;
  impl_ = std::make_unique<Impl>();
  impl_->app = IpoptApplicationFactory();
  impl_->adapter = new Adapter();
  Ipopt::OptionsList& o = *impl_->app->Options();
  o.SetStringValue("sb", "yes");  // no banner
  o.SetIntegerValue("print_level", options_.print_level);
  o.SetStringValue("hessian_approximation",
                   options_.hessian == HessianMode::kLimitedMemory ? "limited-memory" : "exact");
  if (!options_.defaults_only) {
    o.SetIntegerValue("max_iter", options_.max_iterations);
    o.SetNumericValue("tol", options_.tolerance);
    o.SetNumericValue("acceptable_tol", options_.acceptable_tolerance);
    o.SetIntegerValue("acceptable_iter", options_.acceptable_iterations);
    o.SetStringValue("mu_strategy", "adaptive");
    if (options_.ipopt_mu_oracle == IpoptMuOracle::kProbing) {
      // Probing with Ipopt's default globalization (a filter on objective
      // and constraint violation) stalls at the iteration limit in hard
      // start-up steps (wheeled_formation_6); globalizing on the KKT error
      // does not (docs/rhc.md).
      o.SetStringValue("mu_oracle", "probing");
      o.SetStringValue("adaptive_mu_globalization", "kkt-error");
    } else {
      o.SetStringValue("mu_oracle", "quality-function");
    }
  }
  if (options_.ipopt_linear_solver == IpoptLinearSolver::kDense) {
    // Ipopt 3.11 takes a custom augmented-system solver through its
    // algorithm builder when linear_solver is "custom". The standard
    // augmented system, solved by our dense LDLᵀ without scaling (MUMPS's
    // default here is none as well).
    Ipopt::SmartPtr<Ipopt::SymLinearSolver> linear =
        new Ipopt::TSymLinearSolver(new IpoptDenseLinearSolver(), nullptr);
    impl_->builder = new Ipopt::AlgorithmBuilder(new Ipopt::StdAugSystemSolver(*linear));
    o.SetStringValue("linear_solver", "custom");
  } else {
    impl_->builder = new Ipopt::AlgorithmBuilder();
    o.SetStringValue("linear_solver", "mumps");
  }
  impl_->initialized = impl_->app->Initialize() == Ipopt::Solve_Succeeded;
  if (impl_->initialized) {
    impl_->nlp = new Ipopt::TNLPAdapter(Ipopt::GetRawPtr(impl_->adapter),
                                        Ipopt::ConstPtr(impl_->app->Jnlst()));
  }
}

Solver::~Solver() = default;

void Solver::set_time_budget_s(double s) {
  options_.time_budget_s = s;
  if (box_) box_->set_time_budget_s(s);
}

SolveResult Solver::Solve(const LeastSquaresNlp& nlp, const WarmStart& start) {
  SolveResult result;
  Solve(nlp, start, &result);
  return result;
}

void Solver::Solve(const LeastSquaresNlp& nlp, const WarmStart& start, SolveResult* out) {
  if (box_) {
    box_->Solve(nlp, start, out);
    return;
  }
  SolveResult& result = *out;  // scalars reset; solution vectors reused
  result.status = SolveStatus::kInvalidProblem;
  result.iterations = 0;
  result.solve_time_s = 0.0;
  result.cost = 0.0;
  const auto t0 = Clock::now();
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  if (!impl_->initialized || n <= 0 || start.p.size() != n) {
    result.solution = WarmStart{};
    return;
  }
  Adapter& a = *impl_->adapter;
  a.nlp = &nlp;
  a.start = &start;
  a.hessian = options_.hessian;
  a.damping = options_.gauss_newton_damping;
  a.status = SolveStatus::kNumericalError;
  a.iterations = 0;
  a.solution = &result.solution;
  a.finalized = false;
  a.ResetCache();
  // Multipliers given (a warm start): start near the central path.
  a.use_multipliers =
      !options_.defaults_only && start.z_lower.size() == n && start.z_upper.size() == n;
  a.deadline = options_.time_budget_s > 0.0
                   ? t0 + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(options_.time_budget_s))
                   : Clock::time_point::max();

  Ipopt::OptionsList& o = *impl_->app->Options();
  if (!options_.defaults_only) {
    // A warm start with multipliers begins close to the central path: small
    // barrier parameter and small pushes away from the bounds.
    o.SetStringValue("warm_start_init_point", a.use_multipliers ? "yes" : "no");
    o.SetNumericValue("mu_init", a.use_multipliers ? 1e-4 : 0.1);
    o.SetNumericValue("warm_start_bound_push", 1e-6);
    o.SetNumericValue("warm_start_mult_bound_push", 1e-6);
  }

  Ipopt::ApplicationReturnStatus ret;
  try {
    const bool same_structure = impl_->last_n == n && impl_->last_m == m;
    ret = same_structure ? impl_->app->ReOptimizeNLP(Ipopt::GetRawPtr(impl_->nlp))
                         : impl_->app->OptimizeNLP(Ipopt::GetRawPtr(impl_->nlp), impl_->builder);
    impl_->last_n = n;
    impl_->last_m = m;
  } catch (const std::exception&) {
    ret = Ipopt::Internal_Error;
  }
  result.solve_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  result.iterations = a.iterations;
  if (ret == Ipopt::Invalid_Problem_Definition || ret == Ipopt::Invalid_Option ||
      ret == Ipopt::Not_Enough_Degrees_Of_Freedom) {
    result.status = SolveStatus::kInvalidProblem;
    result.solution = WarmStart{};
    impl_->last_n = impl_->last_m = -1;
    return;
  }
  result.status = a.status;
  result.cost = a.cost;
  if (!a.finalized) result.solution = start;  // Ipopt ended before a solution
}

}  // namespace drhc
