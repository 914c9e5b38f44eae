// An open-loop input schedule (the step tests of chapters 3-4): piecewise
// segments in experiment time, each either constant voltages or a sine
// a·sin(ω (t − t_0)) per input; zero before the first segment. A vehicle
// with one (`role: open_loop` in a scenario) has its node send the schedule
// to the radio instead of solving, so the data goes through the same radio,
// plant and camera as a controlled run.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace drhc {

struct ScheduleSegment {
  double from_s = 0.0;     // the segment holds from here to the next one
  Eigen::VectorXd volts;   // constant part (V)
  Eigen::VectorXd sine_v;  // sine amplitude per input (V); empty: none
  double omega_rad_s = 0.0;
};

struct InputSchedule {
  std::vector<ScheduleSegment> segments;  // in time order
  int num_inputs = 2;

  Eigen::VectorXd At(double t_s) const {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(num_inputs);
    for (const ScheduleSegment& s : segments) {
      if (t_s < s.from_s) break;
      u = s.volts;
      if (s.sine_v.size() > 0) u += s.sine_v * std::sin(s.omega_rad_s * (t_s - s.from_s));
    }
    return u;
  }
};

}  // namespace drhc
