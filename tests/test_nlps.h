// Least-squares programs with known optima, shared by the solver tests of
// both backends (solver_test.cc, dense_lm_test.cc).
#pragma once

#include <Eigen/Core>
#include <utility>

#include "common/solver/nlp.h"

namespace drhc::testing {

// min Σ (p_i − a_i)² s.t. lo ≤ p ≤ hi: the answer is clamp(a, lo, hi).
class BoxedDistance : public LeastSquaresNlp {
 public:
  BoxedDistance(Eigen::VectorXd a, Eigen::VectorXd lo, Eigen::VectorXd hi)
      : a_(std::move(a)), lo_(std::move(lo)), hi_(std::move(hi)) {}
  int num_variables() const override { return static_cast<int>(a_.size()); }
  int num_residuals() const override { return static_cast<int>(a_.size()); }
  void VariableBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const override {
    *lo = lo_;
    *hi = hi_;
  }
  void Residuals(const Eigen::VectorXd& p, Eigen::VectorXd* r, Eigen::MatrixXd* J) const override {
    *r = p - a_;
    if (J) *J = Eigen::MatrixXd::Identity(a_.size(), a_.size());
  }

 private:
  Eigen::VectorXd a_, lo_, hi_;
};

// Rosenbrock as residuals (10 (p2 − p1²), 1 − p1) in [−5, 5]², p1 at most
// p1_max: minimum 0 at (1, 1) when p1_max ≥ 1, else at (p1_max, p1_max²)
// with cost (1 − p1_max)².
class Rosenbrock : public LeastSquaresNlp {
 public:
  explicit Rosenbrock(double p1_max = 5.0) : p1_max_(p1_max) {}
  int num_variables() const override { return 2; }
  int num_residuals() const override { return 2; }
  void VariableBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const override {
    *lo = Eigen::Vector2d::Constant(-5);
    *hi = Eigen::Vector2d(p1_max_, 5);
  }
  void Residuals(const Eigen::VectorXd& p, Eigen::VectorXd* r, Eigen::MatrixXd* J) const override {
    *r = Eigen::Vector2d(10 * (p[1] - p[0] * p[0]), 1 - p[0]);
    if (J) *J = (Eigen::Matrix2d() << -20 * p[0], 10, -1, 0).finished();
  }

 private:
  double p1_max_;
};

}  // namespace drhc::testing
