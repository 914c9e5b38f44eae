// The closed-loop cases of the foundation, set up as the thesis writes them:
//   (a) section 2.5: two angle-only hovercraft, θ_r = π/2 (38), start (37),
//       N_c = 3 (36); H2 follows H1's shared plan with θ_12 = 0 (33).
//   (b) wheeled circle (76) with the desired angle (66), weights (75), start
//       (73), N_c = 4 (58).
//   (c) one hovercraft leader with cost (87) along (91) past the obstacle
//       (90), starting on the far side of the obstacle from (2.5, 2.75). It
//       runs 19 s: at 20 s (91) turns into a 1 m/s climb that leaves a 5 m
//       arena in two seconds, and a 1 s horizon starts chasing it at 19 s.
// Plants use true parameters perturbed from nominal by the seed.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "common/cost/terms.h"
#include "common/rhc/shooting.h"
#include "common/sim/closed_loop.h"

namespace drhc {

struct CaseOptions {
  std::uint64_t seed = 1;
  double duration_s = 0.0;  // 0: the case's default
  bool measured_compute_delay = true;
  double fixed_compute_delay_s = 0.005;
  DesiredAngleMode angle_mode = DesiredAngleMode::kLateral;  // case (b)
  bool flat = false;  // case (b): flat outputs instead of input splines
  // Case (c): input effort weight C = effort·I (V⁻²). (87)/(89) say C = I, but
  // with inputs in volts that makes the leader trail the reference by metres
  // (keeping pace needs ≈ 1 V all the time); 1e-3 keeps the thesis's
  // structure with a lag of about a centimetre.
  double hovercraft_effort = 1e-3;
  double obstacle_weight = 1.0;  // case (c): P of (85)/(86)
  double start_offset_m = 0.15;  // case (c): sideways offset of the start
};

struct CaseResult {
  ClosedLoopLog log;
  // Obstacles of the case, for plots and checks (empty if none).
  std::vector<ObstacleConfig> obstacles;
};

CaseResult RunAngleRegulation(const CaseOptions& opt);
CaseResult RunWheeledCircle(const CaseOptions& opt);
CaseResult RunHovercraftObstacle(const CaseOptions& opt);

// The controller configurations of the cases (also used by the benchmark).
// Angle example (a): H1's (32), θ to a reference, N_c = 3 (36); and a follower
// (33), the same cost with its neighbour's predicted angle as the reference.
ControllerConfig AngleRegulationController();
ControllerConfig AngleFollowerController();
ControllerConfig WheeledCircleController(const CaseOptions& opt);
ControllerConfig HovercraftObstacleController(const CaseOptions& opt);
// The circle leader in flat outputs (from a rolling start on the nominal
// plant, where it tracks): N_c = 6, and the full Hessian (the flat form's
// input limits are curved constraints; Gauss-Newton, which leaves out their
// curvature, stalls on them).
ControllerConfig WheeledFlatController(const CaseOptions& opt);
// On (76) at t = 0, heading along it at its speed: a start without the
// approach transient, for comparing parameterizations.
WheeledModel::State Circle76RollingStart();
// A wheeled follower (57) with (61) P = K = 1 to neighbours at these r_ij (m),
// with the leader's small effort weight and heading alignment with its
// neighbours' motion (beyond the thesis, 0.03 s/m²); horizon and solver as
// the leader's.
ControllerConfig WheeledFollowerController(const std::vector<double>& r_ij_m);
// A hovercraft follower (88)/(89) to neighbours at these r_ij (m), with the
// leader's effort weight C = 1e-3·I in place of (89)'s I (see
// CaseOptions::hovercraft_effort) and K = 100 (stage and terminal) in place
// of 1 to match it; horizon (80).
ControllerConfig HovercraftFollowerController(const std::vector<double>& r_ij_m);

// One CSV row per control step and vehicle: t_s, vehicle, state, reference,
// input, solver statistics.
void WriteCsv(const ClosedLoopLog& log, std::ostream& out);

}  // namespace drhc
