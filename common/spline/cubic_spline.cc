#include "common/spline/cubic_spline.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace drhc {

SplineBasis::SplineBasis(int num_control_points, double duration_s, SplineEnds ends)
    : n_(num_control_points), duration_(duration_s) {
  if (n_ < 2) {
    throw std::invalid_argument("spline needs at least 2 control points, got " +
                                std::to_string(n_));
  }
  if (!(duration_s > 0.0)) {
    throw std::invalid_argument("spline duration must be > 0 s, got " + std::to_string(duration_s));
  }
  h_ = duration_ / (n_ - 1);
  // Second derivatives M at the knots solve A M = D c: interior knots satisfy
  // M_{j-1} + 4 M_j + M_{j+1} = 6/h² (c_{j-1} − 2 c_j + c_{j+1}); the first and
  // last rows are the end conditions.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n_, n_);
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n_, n_);
  for (int j = 1; j + 1 < n_; ++j) {
    A(j, j - 1) = 1.0;
    A(j, j) = 4.0;
    A(j, j + 1) = 1.0;
    D(j, j - 1) = 6.0 / (h_ * h_);
    D(j, j) = -12.0 / (h_ * h_);
    D(j, j + 1) = 6.0 / (h_ * h_);
  }
  if (ends == SplineEnds::kNatural || n_ == 2) {
    A(0, 0) = A(n_ - 1, n_ - 1) = 1.0;  // M_0 = M_{n-1} = 0
  } else if (n_ == 3) {
    A(0, 0) = 1.0, A(0, 1) = -1.0;  // one parabola: M_0 = M_1 = M_2
    A(2, 1) = 1.0, A(2, 2) = -1.0;
  } else {
    // M_0 − 2 M_1 + M_2 = 0 and M_{n-3} − 2 M_{n-2} + M_{n-1} = 0.
    A(0, 0) = 1.0, A(0, 1) = -2.0, A(0, 2) = 1.0;
    A(n_ - 1, n_ - 3) = 1.0, A(n_ - 1, n_ - 2) = -2.0, A(n_ - 1, n_ - 1) = 1.0;
  }
  G_ = A.fullPivLu().solve(D);
}

Eigen::RowVectorXd SplineBasis::Row(double t, int derivative) const {
  Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n_);
  if (t < 0.0 || t > duration_) {  // outside the horizon: hold the end value
    if (derivative == 0) row[t < 0.0 ? 0 : n_ - 1] = 1.0;
    return row;
  }
  const int i = std::min(static_cast<int>(std::floor(t / h_)), n_ - 2);
  const double a = ((i + 1) * h_ - t) / h_;
  const double b = 1.0 - a;
  switch (derivative) {
    case 0:
      row[i] += a;
      row[i + 1] += b;
      row += (a * a * a - a) * h_ * h_ / 6.0 * G_.row(i) +
             (b * b * b - b) * h_ * h_ / 6.0 * G_.row(i + 1);
      break;
    case 1:
      row[i] -= 1.0 / h_;
      row[i + 1] += 1.0 / h_;
      row += -(3.0 * a * a - 1.0) * h_ / 6.0 * G_.row(i) +
             (3.0 * b * b - 1.0) * h_ / 6.0 * G_.row(i + 1);
      break;
    case 2:
      row = a * G_.row(i) + b * G_.row(i + 1);
      break;
    case 3:
      row = (G_.row(i + 1) - G_.row(i)) / h_;
      break;
    default:
      throw std::invalid_argument("spline derivative must be 0..3, got " +
                                  std::to_string(derivative));
  }
  return row;
}

Eigen::MatrixXd SplineBasis::SampleMatrix(const Eigen::VectorXd& times, int derivative) const {
  Eigen::MatrixXd S(times.size(), n_);
  for (Eigen::Index k = 0; k < times.size(); ++k) S.row(k) = Row(times[k], derivative);
  return S;
}

SplineTrajectory::SplineTrajectory(SplineBasis basis, double start_time_s, Eigen::MatrixXd values)
    : basis_(std::move(basis)), start_time_s_(start_time_s), values_(std::move(values)) {
  if (values_.cols() != basis_.num_control_points()) {
    throw std::invalid_argument("spline trajectory has " + std::to_string(values_.cols()) +
                                " control points, basis expects " +
                                std::to_string(basis_.num_control_points()));
  }
}

Eigen::VectorXd SplineTrajectory::At(double t, int derivative) const {
  return values_ * basis_.Row(t - start_time_s_, derivative).transpose();
}

SplineTrajectory SplineTrajectory::ShiftedBy(double delta_s) const {
  Eigen::MatrixXd shifted(values_.rows(), values_.cols());
  for (int j = 0; j < basis_.num_control_points(); ++j) {
    shifted.col(j) = At(start_time_s_ + delta_s + basis_.knot_time_s(j));
  }
  return SplineTrajectory(basis_, start_time_s_ + delta_s, std::move(shifted));
}

}  // namespace drhc
