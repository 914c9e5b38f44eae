// The thesis's controllers, as presets a scenario starts from before its
// overrides: wheeled leader (75) with (66), wheeled follower (57)/(61),
// hovercraft leader (87) with (84)/(86), hovercraft follower (88)/(89),
// angle-only leader (32) and follower (33) (section 2.5). Each says where and
// why it departs from the thesis.
#pragma once

#include <vector>

#include "common/cost/terms.h"
#include "common/models/kind.h"
#include "common/rhc/controller.h"

namespace drhc {

struct PresetOptions {
  DesiredAngleMode angle_mode = DesiredAngleMode::kLateral;  // the wheeled leader's (66)
  // The hovercraft's input effort weight C = effort·I (V⁻²). (87)/(89) say
  // C = I, but with inputs in volts that makes the leader trail the
  // reference by metres (keeping pace needs ≈ 1 V all the time); 1e-3 keeps
  // the thesis's structure with a lag of about a centimetre.
  double hovercraft_effort = 1e-3;
  double obstacle_weight = 1.0;  // the hovercraft leader's P of (85)/(86)
};

// Angle example: H1's (32), θ to a reference, N_c = 3 (36); and a follower
// (33), the same cost with its neighbour's predicted angle as the reference.
ControllerConfig AngleRegulationController();
ControllerConfig AngleFollowerController();
// The circle leader (75) with (66) in the chosen form, N_c = 4 (58).
ControllerConfig WheeledCircleController(const PresetOptions& opt = {});
// The circle leader in flat outputs: N_c = 6, and the full Hessian (the flat
// form's input limits are curved constraints; Gauss-Newton, which leaves out
// their curvature, stalls on them).
ControllerConfig WheeledFlatController(const PresetOptions& opt = {});
// A wheeled follower (57) to neighbours at these r_ij (m); see the
// definition for where it departs from (61).
ControllerConfig WheeledFollowerController(const std::vector<double>& r_ij_m);
// The hovercraft leader (87) past the obstacle (90), horizon (80).
ControllerConfig HovercraftObstacleController(const PresetOptions& opt = {});
// A hovercraft follower (88)/(89) to neighbours at these r_ij (m).
ControllerConfig HovercraftFollowerController(const std::vector<double>& r_ij_m);

// The preset of a model kind and role (leader or not), with the scenario's
// horizon, period and obstacles (a leader avoids them; a follower carries
// them with weight 0).
ControllerConfig ControllerPreset(ModelKind model, bool leader, const HorizonConfig& horizon,
                                  double period_s, const std::vector<double>& r_ij_m,
                                  const std::vector<ObstacleConfig>& obstacles);

}  // namespace drhc
