// A dense symmetric indefinite solver for Ipopt's augmented systems, in place
// of MUMPS. The local RHC problems have 8-40 variables, so Ipopt's KKT matrix
// is at most a few dozen rows: dense LDLᵀ with pivoting (Eigen) factors it in
// microseconds, where MUMPS spends most of a step on per-call bookkeeping.
//
// Included only by solver/ipopt_solver.cc. It uses Ipopt 3.11's internal
// linear-solver interface, whose headers Debian does not ship; they are
// vendored unchanged from the 3.11.9 release in third_party/ipopt-3.11.9.
#pragma once

#include <Eigen/Core>
#include <Eigen/Cholesky>
#include <IpSparseSymLinearSolverInterface.hpp>
#include <vector>

namespace drhc {

class IpoptDenseLinearSolver : public Ipopt::SparseSymLinearSolverInterface {
 public:
  bool InitializeImpl(const Ipopt::OptionsList& options, const std::string& prefix) override;
  // Triplet structure (1-based rows and columns of one triangle; repeated
  // entries add up), fixed for the run.
  Ipopt::ESymSolverStatus InitializeStructure(Ipopt::Index dim, Ipopt::Index nonzeros,
                                              const Ipopt::Index* ia,
                                              const Ipopt::Index* ja) override;
  double* GetValuesArrayPtr() override { return values_.data(); }
  // Factors A (when new_matrix) and overwrites each of the nrhs right-hand
  // sides with A⁻¹ b. SINGULAR when a pivot vanishes, WRONG_INERTIA when the
  // number of negative pivots is not the expected one: Ipopt then perturbs
  // the diagonal and asks again.
  Ipopt::ESymSolverStatus MultiSolve(bool new_matrix, const Ipopt::Index* ia,
                                     const Ipopt::Index* ja, Ipopt::Index nrhs, double* rhs_vals,
                                     bool check_NegEVals, Ipopt::Index numberOfNegEVals) override;
  Ipopt::Index NumberOfNegEVals() const override { return negative_pivots_; }
  // LDLᵀ with full diagonal pivoting has no pivot tolerance to raise.
  bool IncreaseQuality() override { return false; }
  bool ProvidesInertia() const override { return true; }
  EMatrixFormat MatrixFormat() const override { return Triplet_Format; }

 private:
  Ipopt::ESymSolverStatus Factor(const Ipopt::Index* ia, const Ipopt::Index* ja);

  int dim_ = 0;
  std::vector<double> values_;  // one per triplet, filled by Ipopt
  Eigen::MatrixXd a_;           // the assembled lower triangle
  Eigen::LDLT<Eigen::MatrixXd, Eigen::Lower> ldlt_;
  Eigen::VectorXd rhs_;
  int negative_pivots_ = 0;
  bool factored_ = false;
};

}  // namespace drhc
