// A controller's plan over one horizon, in absolute (global) time: the inputs
// it will apply (held over each sample interval) and the states it predicts.
// This is what a node sends to the radio (inputs) and to its neighbours
// (states), and what the on-the-fly rule keeps applying until the next plan.
#pragma once

#include <Eigen/Core>

#include "common/rhc/trajectory.h"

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
  // The position (states' columns ix, iy) at t, linearly interpolated; past
  // the plan's end it goes on at its last velocity rather than stopping
  // there, as a shared plan is predicted (NeighbourTable::PositionAt), and
  // before its start it is held.
  Eigen::Vector2d PositionAt(double t, int ix, int iy) const;
};

// The plan of a solved trajectory's samples: its inputs clipped to the
// model's limits (the spline between bounded control points may overshoot
// them), its states as predicted; into *out, whose matrices are reused. The
// one way every controller (a node's, the centralized one) makes its plan.
template <class Model>
void PlanOfSamples(const Model& model, const TrajectorySamples& s, Plan* out) {
  out->start_time_s = s.start_time_s;
  out->dt_s = s.dt_s;
  const int n = s.num_stages();
  out->inputs.resize(n, Model::kNu);
  out->states.resize(n + 1, Model::kNx);
  for (int k = 0; k < n; ++k) {
    out->inputs.row(k) =
        s.u[k].cwiseMax(model.InputLower()).cwiseMin(model.InputUpper()).transpose();
  }
  for (int k = 0; k <= n; ++k) out->states.row(k) = s.x[k].transpose();
}

// The neutral plan: zero inputs (clipped into the limits), the state x held,
// over `samples` intervals of dt_s from t_s.
template <class Model>
Plan NeutralPlanOf(const Model& model, double t_s, const typename Model::State& x, double dt_s,
                   int samples) {
  Plan plan;
  plan.start_time_s = t_s;
  plan.dt_s = dt_s;
  const typename Model::Input neutral =
      Model::Input::Zero().cwiseMax(model.InputLower()).cwiseMin(model.InputUpper());
  plan.inputs = neutral.transpose().replicate(samples, 1);
  plan.states = x.transpose().replicate(samples + 1, 1);
  return plan;
}

}  // namespace drhc
