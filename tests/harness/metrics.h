// Summary numbers of a closed-loop run, computed from its step records.
#pragma once

#include <vector>

#include "common/cost/terms.h"
#include "common/rhc/cost_set.h"
#include "tests/harness/closed_loop.h"

namespace drhc {

struct RunMetrics {
  double tracking_rms_m = 0.0;         // leader (vehicle 0) vs reference, whole run
  double tracking_rms_window_m = 0.0;  // over [window_start_s, end]
  double final_tracking_error_m = 0.0;
  double min_obstacle_clearance_m = 0.0;  // min over steps of ‖p − z_o‖ − R_o
  double solve_ms_p50 = 0.0, solve_ms_p99 = 0.0, solve_ms_max = 0.0;
  int unusable_solves = 0;
};

// Positions live at pos in each record's state; reference in rec.ref.
RunMetrics ComputeMetrics(const ClosedLoopLog& log, PositionIndex pos, double window_start_s,
                          const std::vector<ObstacleConfig>& obstacles);

}  // namespace drhc
