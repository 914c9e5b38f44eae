// Cubic splines on uniform knots over a horizon [0, T]: the parameterization
// of the thesis (section 2.3.2, Fig.2).
//
// N_c control points c_j sit at the knots τ_j = j·T/(N_c − 1); the spline
// passes through them. Ends are natural (zero curvature; used for inputs) or
// not-a-knot (third derivative continuous at the second and last-but-one
// knots; used for flat outputs, whose curvature at t is the vehicle's
// measured acceleration and yaw rate and must not be forced to zero). Every value or
// derivative of the spline is linear in c, so SplineBasis builds, once per
// problem, the rows that map control points to samples (Row, SampleMatrix).
// Outside [0, T] the spline holds its end value (derivatives are zero there).
#pragma once

#include <Eigen/Core>

namespace drhc {

enum class SplineEnds { kNatural, kNotAKnot };

class SplineBasis {
 public:
  // num_control_points ≥ 2, duration_s > 0; throws std::invalid_argument
  // otherwise. With kNotAKnot, 3 points give a parabola and 4 one cubic.
  SplineBasis(int num_control_points, double duration_s, SplineEnds ends = SplineEnds::kNatural);

  int num_control_points() const { return n_; }
  double duration_s() const { return duration_; }
  double knot_spacing_s() const { return h_; }
  double knot_time_s(int j) const { return j * h_; }

  // The row b such that s^(derivative)(t) = b · c, derivative in 0..3.
  Eigen::RowVectorXd Row(double t, int derivative = 0) const;
  // Rows for many sample times: S(k, :) = Row(times[k], derivative).
  Eigen::MatrixXd SampleMatrix(const Eigen::VectorXd& times, int derivative = 0) const;
  // M = G c gives the second derivatives at the knots.
  const Eigen::MatrixXd& SecondDerivativeMap() const { return G_; }

 private:
  int n_;
  double duration_;
  double h_;
  Eigen::MatrixXd G_;
};

// A multi-channel spline trajectory anchored at an absolute start time: what a
// controller plans and what gets applied (values(channel, j) at knot j).
class SplineTrajectory {
 public:
  SplineTrajectory(SplineBasis basis, double start_time_s, Eigen::MatrixXd values);

  // All channels at absolute time t (s); held constant outside the horizon.
  Eigen::VectorXd At(double t, int derivative = 0) const;
  // The same trajectory re-anchored δ later: new knot values sampled from this
  // one (the warm-start shift of receding horizon control).
  SplineTrajectory ShiftedBy(double delta_s) const;

  double start_time_s() const { return start_time_s_; }
  const Eigen::MatrixXd& values() const { return values_; }
  const SplineBasis& basis() const { return basis_; }

 private:
  SplineBasis basis_;
  double start_time_s_;
  Eigen::MatrixXd values_;
};

}  // namespace drhc
