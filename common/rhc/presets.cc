#include "common/rhc/presets.h"

namespace drhc {

ControllerConfig AngleRegulationController() {
  ControllerConfig c;
  c.horizon = {1.0, 3, 50};                       // (36)
  c.cost.tracking_q = Eigen::Vector2d(0.0, 1.0);  // (θ − θ_ref)² of (32)/(33)
  c.cost.tracking_r = Eigen::Vector2d(0.0, 1.0);
  return c;
}

ControllerConfig AngleFollowerController() {
  // (33) is (32) with the neighbour's predicted angle minus θ_ij as the
  // reference (the node builds that reference; a distance term would put a
  // kink at θ_ij = 0).
  return AngleRegulationController();
}

ControllerConfig WheeledCircleController(const PresetOptions& opt) {
  ControllerConfig c;
  c.horizon = {1.0, 4, 50};  // (58)
  // (75): Q = R = diag(1.0, 1.2, 0.5, 0, 0); the 0.5 on θ goes to (66).
  c.cost.tracking_q = (Eigen::VectorXd(5) << 1.0, 1.2, 0.0, 0.0, 0.0).finished();
  c.cost.tracking_r = c.cost.tracking_q;
  c.cost.angle_mode = opt.angle_mode;
  c.cost.angle_weight = 0.5;
  c.cost.angle_terminal_weight = 0.5;
  // Beyond (56): a small effort weight (V⁻²). Without any input cost the
  // inputs late in the horizon barely move the cost; the optimum goes
  // bang-bang there, Ipopt needs 10-17 iterations a step and the loop can
  // settle into lagging the circle by 30 cm. 1e-4 keeps 2-3 iterations.
  c.cost.effort_c = Eigen::Vector2d::Constant(1e-4);
  return c;
}

ControllerConfig WheeledFlatController(const PresetOptions& opt) {
  ControllerConfig c = WheeledCircleController(opt);
  c.horizon.control_points = 6;
  c.solver.hessian = HessianMode::kGradientDifferences;
  return c;
}

ControllerConfig WheeledFollowerController(const std::vector<double>& r_ij_m) {
  ControllerConfig c = WheeledCircleController({});
  c.cost = CostConfig{};  // no reference: (57) with the leader's effort weight
  c.cost.effort_c = WheeledCircleController({}).cost.effort_c;
  // P = K = 10 instead of (61)'s 1, and the terminal term against the
  // neighbour's predicted position at t + T, not at t as (57) writes it:
  // with the offset-free estimator (the nodes' default for wheeled vehicles,
  // StateFilter::kOffsetFree) the models are right and the leader keeps to
  // its reference at full speed; against it K = 1 and the literal terminal
  // leave the followers 2-3.5 cm off (wheeled_formation_3, lockstep seed 1;
  // P = K = 3: 1.55 cm worst edge, 10: 0.26 cm).
  for (double r : r_ij_m) c.cost.formation.push_back({r, 10.0, 10.0});
  c.cost.formation_terminal_at_end = true;
  // Beyond (57): heading alignment with the neighbours' motion (see
  // HeadingAlignmentTerm). Without it followers now and then turn round on
  // the spot and the gap opens by 20 cm, even with exact states; 0.03 s/m²
  // (0.02-0.1 work; 0.3 and more fight the heading a circle needs) brings
  // wheeled_formation_3 to 1-2 cm per edge. heading_weight: 0 gives (57).
  c.cost.heading_weight = 0.03;
  // Gauss-Newton, as the leader. Scenarios whose followers start on top of
  // each other, (77), use the Hessian from gradient differences instead
  // (wheeled_formation_3): there a follower turns its plan round in its
  // first steps and Gauss-Newton needs 35-40 iterations, a missed deadline.
  // Not by default: it costs 8 gradients an iteration, and many nodes on
  // two cores then run into the 50 ms budget (wheeled_formation_6 on it:
  // 170 times in a 30 s process run).
  return c;
}

ControllerConfig HovercraftObstacleController(const PresetOptions& opt) {
  ControllerConfig c;
  c.horizon = {1.0, 4, 50};  // (80)
  // (84): Q = R = diag(0, 0, 0, 1, 1, 0); (86): P = 1; (90): obstacle.
  c.cost.tracking_q = (Eigen::VectorXd(6) << 0, 0, 0, 1, 1, 0).finished();
  c.cost.tracking_r = c.cost.tracking_q;
  c.cost.effort_c = Eigen::Vector2d::Constant(opt.hovercraft_effort);
  // Far from the reference (2.7 m at the start) the residuals are large and
  // Gauss-Newton needs 10-40 iterations a step; the full Hessian from
  // differences of the exact gradient needs 2-3.
  c.solver.hessian = HessianMode::kGradientDifferences;
  c.cost.obstacles.push_back({Eigen::Vector2d(1.5, 1.25), 0.4, opt.obstacle_weight});
  // Beyond the thesis: (84)'s distance measured round the obstacles, and a
  // pull to face along that path (PathTrackingTerm, PathFacingTerm). With
  // (87) as written (path_around_obstacles: false) a leader behind the
  // obstacle stops where the potential and the tracking pull balance, and
  // one at rest facing away from its path stays there (docs/design.md).
  c.cost.path_around_obstacles = true;
  c.cost.path_facing_weight = 3.0;
  return c;
}

ControllerConfig HovercraftFollowerController(const std::vector<double>& r_ij_m) {
  ControllerConfig c;
  c.horizon = {1.0, 4, 50};  // (80)
  c.cost.effort_c = Eigen::Vector2d::Constant(PresetOptions{}.hovercraft_effort);
  // K = 100 with a terminal term of 100 instead of (89)'s K = 1 and none:
  // against C = 1e-3·I, K = 1 leaves 5-7 cm errors at rest (a few cm are
  // not worth turning around for within a 1 s horizon); 100 brings them to
  // 1-2 cm (hovercraft_formation_3, raw camera state; 0.3-0.6 cm filtered).
  for (double r : r_ij_m) c.cost.formation.push_back({r, 100.0, 100.0});
  // The terminal term against the neighbour's predicted position at t + T,
  // not at t as (57) writes it: the literal form pulls the end of the plan
  // back towards where a moving neighbour is now. hovercraft_formation_3
  // (raw camera state), lockstep seeds 1-5: final error 0.8-2.8 cm (1.6-3.1
  // literal), RMS over the run 2.8-5.0 cm (10.7-13.1).
  c.cost.formation_terminal_at_end = true;
  // And a terminal pull to face where the formation error says to go
  // (FacingTerm): a follower at rest facing away from its place otherwise
  // stays there (seen in 1 of 6 process runs: 14.5 cm final error).
  c.cost.facing_weight = 30.0;
  c.solver.hessian = HessianMode::kGradientDifferences;
  return c;
}

ControllerConfig ControllerPreset(ModelKind model, bool leader, const HorizonConfig& horizon,
                                  double period_s, const std::vector<double>& r_ij_m,
                                  const std::vector<ObstacleConfig>& obstacles) {
  ControllerConfig c;
  switch (model) {
    case ModelKind::kWheeled:
      c = leader ? WheeledCircleController() : WheeledFollowerController(r_ij_m);
      break;
    case ModelKind::kHovercraft:
      c = leader ? HovercraftObstacleController() : HovercraftFollowerController(r_ij_m);
      break;
    case ModelKind::kAngle:
    case ModelKind::kMotor:
    case ModelKind::kFan:
      // A test stand is only ever open loop (LoadScenario): its preset is
      // never used, but it has one input.
      c = leader ? AngleRegulationController() : AngleFollowerController();
      break;
  }
  c.horizon = horizon;
  c.period_s = period_s;
  // Leaders avoid the world's obstacles with P of (86); followers keep
  // formation only, as (88) (an obstacle_weight override turns it on).
  c.cost.obstacles.clear();
  for (ObstacleConfig o : obstacles) {
    o.weight = leader ? o.weight : 0.0;
    c.cost.obstacles.push_back(o);
  }
  return c;
}

}  // namespace drhc
