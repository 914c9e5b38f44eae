#include "tests/harness/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/util/percentile.h"

namespace drhc {

RunMetrics ComputeMetrics(const ClosedLoopLog& log, PositionIndex pos, double window_start_s,
                          const std::vector<ObstacleConfig>& obstacles) {
  RunMetrics m;
  double sum = 0.0, sum_w = 0.0;
  int n = 0, n_w = 0;
  m.min_obstacle_clearance_m = std::numeric_limits<double>::infinity();
  std::vector<double> solve_ms;
  for (const StepRecord& s : log.steps) {
    solve_ms.push_back(s.solve_ms);
    if (!IsUsable(s.status)) ++m.unusable_solves;
    const Eigen::Vector2d p(s.x[pos.x], s.x[pos.y]);
    for (const ObstacleConfig& o : obstacles) {
      m.min_obstacle_clearance_m =
          std::min(m.min_obstacle_clearance_m, (p - o.center_m).norm() - o.radius_m);
    }
    if (s.vehicle != 0 || s.ref.size() == 0) continue;
    const double e2 = (p - Eigen::Vector2d(s.ref[pos.x], s.ref[pos.y])).squaredNorm();
    sum += e2;
    ++n;
    if (s.t_s >= window_start_s) {
      sum_w += e2;
      ++n_w;
    }
    m.final_tracking_error_m = std::sqrt(e2);
  }
  if (n > 0) m.tracking_rms_m = std::sqrt(sum / n);
  if (n_w > 0) m.tracking_rms_window_m = std::sqrt(sum_w / n_w);
  if (obstacles.empty()) m.min_obstacle_clearance_m = 0.0;
  m.solve_ms_p50 = Percentile(solve_ms, 0.5).value_or(0.0);
  m.solve_ms_p99 = Percentile(solve_ms, 0.99).value_or(0.0);
  m.solve_ms_max = solve_ms.empty() ? 0.0 : *std::max_element(solve_ms.begin(), solve_ms.end());
  return m;
}

}  // namespace drhc
