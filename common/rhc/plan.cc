#include "common/rhc/plan.h"

#include <algorithm>
#include <cmath>

namespace drhc {

Eigen::VectorXd Plan::InputAt(double t) const {
  const int n = static_cast<int>(inputs.rows());
  const int k =
      std::clamp(static_cast<int>(std::floor((t - start_time_s) / dt_s + 1e-9)), 0, n - 1);
  return inputs.row(k).transpose();
}

Eigen::VectorXd Plan::StateAt(double t) const {
  const int n = static_cast<int>(states.rows());
  const double s = (t - start_time_s) / dt_s;
  if (s <= 0.0) return states.row(0).transpose();
  if (s >= n - 1) return states.row(n - 1).transpose();
  const int k = static_cast<int>(std::floor(s));
  const double a = s - k;
  return ((1.0 - a) * states.row(k) + a * states.row(k + 1)).transpose();
}

Eigen::Vector2d Plan::PositionAt(double t, int ix, int iy) const {
  const int n = static_cast<int>(states.rows());
  const double end_s = start_time_s + (n - 1) * dt_s;
  if (n < 2 || t <= end_s) {  // StateAt's interpolation, on two columns (no allocation)
    const double s = (t - start_time_s) / dt_s;
    if (s <= 0.0) return Eigen::Vector2d(states(0, ix), states(0, iy));
    if (s >= n - 1) return Eigen::Vector2d(states(n - 1, ix), states(n - 1, iy));
    const int k = static_cast<int>(std::floor(s));
    const double a = s - k;
    return Eigen::Vector2d((1.0 - a) * states(k, ix) + a * states(k + 1, ix),
                           (1.0 - a) * states(k, iy) + a * states(k + 1, iy));
  }
  const Eigen::Vector2d last(states(n - 1, ix), states(n - 1, iy));
  const Eigen::Vector2d v = (last - Eigen::Vector2d(states(n - 2, ix), states(n - 2, iy))) / dt_s;
  return Eigen::Vector2d(last + v * (t - end_s));
}

}  // namespace drhc
