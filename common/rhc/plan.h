// A controller's plan over one horizon, in absolute (global) time: the inputs
// it will apply (held over each sample interval) and the states it predicts.
// This is what a node sends to the radio (inputs) and to its neighbours
// (states), and what the on-the-fly rule keeps applying until the next plan.
#pragma once

#include <Eigen/Core>

namespace drhc {

struct Plan {
  double start_time_s = 0.0;
  double dt_s = 0.0;
  Eigen::MatrixXd inputs;  // N × n_u, row k applied over [t_k, t_k+1)
  Eigen::MatrixXd states;  // (N + 1) × n_x, row k = x(t_k)

  bool empty() const { return inputs.rows() == 0; }
  // Input at t; the first/last row outside the plan.
  Eigen::VectorXd InputAt(double t) const;
  // State at t, linearly interpolated; held outside the plan.
  Eigen::VectorXd StateAt(double t) const;
};

}  // namespace drhc
