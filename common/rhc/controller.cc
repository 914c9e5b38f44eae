#include "common/rhc/controller.h"

namespace drhc {

void FlatWheeledPolicy::Shifted(const Param& p, const Eigen::VectorXd& /*prev*/,
                                double /*prev_start*/, const Plan& last_plan, double t_s,
                                Eigen::VectorXd* out) {
  const SplineBasis& b = p.basis();
  const int n = static_cast<int>(last_plan.states.rows());
  const double t_end = last_plan.start_time_s + (n - 1) * last_plan.dt_s;
  const Eigen::Vector2d end = last_plan.states.row(n - 1).head<2>().transpose();
  const Eigen::Vector2d end_vel =
      (last_plan.states.row(n - 1).head<2>() - last_plan.states.row(n - 2).head<2>()).transpose() /
      last_plan.dt_s;
  Eigen::MatrixXd knots(2, b.num_control_points());
  for (int j = 0; j < b.num_control_points(); ++j) {
    const double t = t_s + b.knot_time_s(j);
    knots.col(j) = t <= t_end ? Eigen::Vector2d(last_plan.StateAt(t).head<2>())
                              : Eigen::Vector2d(end + end_vel * (t - t_end));
  }
  *out = p.FromKnotPositions(knots);
}

}  // namespace drhc
