#include "common/solver/ipopt_dense_linear_solver.h"

#include <cmath>

namespace drhc {

using Ipopt::ESymSolverStatus;
using Ipopt::Index;

bool IpoptDenseLinearSolver::InitializeImpl(const Ipopt::OptionsList&, const std::string&) {
  return true;
}

ESymSolverStatus IpoptDenseLinearSolver::InitializeStructure(Index dim, Index nonzeros,
                                                             const Index* ia, const Index* ja) {
  if (dim < 0 || nonzeros < 0) return Ipopt::SYMSOLVER_FATAL_ERROR;
  for (Index k = 0; k < nonzeros; ++k) {
    if (ia[k] < 1 || ia[k] > dim || ja[k] < 1 || ja[k] > dim) return Ipopt::SYMSOLVER_FATAL_ERROR;
  }
  dim_ = dim;
  values_.assign(static_cast<size_t>(nonzeros), 0.0);
  a_.resize(dim, dim);
  rhs_.resize(dim);
  factored_ = false;
  return Ipopt::SYMSOLVER_SUCCESS;
}

ESymSolverStatus IpoptDenseLinearSolver::Factor(const Index* ia, const Index* ja) {
  a_.setZero();
  for (size_t k = 0; k < values_.size(); ++k) {
    const Index i = ia[k] - 1, j = ja[k] - 1;
    // Either triangle may be given; keep the lower one.
    if (i >= j) {
      a_(i, j) += values_[k];
    } else {
      a_(j, i) += values_[k];
    }
  }
  if (!a_.allFinite()) return Ipopt::SYMSOLVER_FATAL_ERROR;
  ldlt_.compute(a_);
  factored_ = false;
  if (ldlt_.info() != Eigen::Success) return Ipopt::SYMSOLVER_SINGULAR;
  // P A Pᵀ = L D Lᵀ is a congruence, so D has A's inertia (Sylvester). A
  // pivot below dim·ε of the largest counts as zero: the matrix is singular.
  const Eigen::VectorXd& d = ldlt_.vectorD();
  const double largest = d.cwiseAbs().maxCoeff();
  const double zero = static_cast<double>(dim_) * 1e-15 * largest;
  negative_pivots_ = 0;
  for (Index i = 0; i < dim_; ++i) {
    if (!(std::abs(d[i]) > zero)) return Ipopt::SYMSOLVER_SINGULAR;
    if (d[i] < 0.0) ++negative_pivots_;
  }
  factored_ = true;
  return Ipopt::SYMSOLVER_SUCCESS;
}

ESymSolverStatus IpoptDenseLinearSolver::MultiSolve(bool new_matrix, const Index* ia,
                                                    const Index* ja, Index nrhs, double* rhs_vals,
                                                    bool check_NegEVals, Index numberOfNegEVals) {
  if (new_matrix || !factored_) {
    const ESymSolverStatus s = Factor(ia, ja);
    if (s != Ipopt::SYMSOLVER_SUCCESS) return s;
  }
  if (check_NegEVals && negative_pivots_ != numberOfNegEVals) return Ipopt::SYMSOLVER_WRONG_INERTIA;
  for (Index r = 0; r < nrhs; ++r) {
    Eigen::Map<Eigen::VectorXd> b(rhs_vals + static_cast<size_t>(r) * dim_, dim_);
    rhs_ = b;
    b = ldlt_.solve(rhs_);
  }
  return Ipopt::SYMSOLVER_SUCCESS;
}

}  // namespace drhc
