#include "common/sim/cases.h"

#include <cmath>
#include <numbers>

#include "common/models/perturb.h"
#include "common/rhc/reference.h"

namespace drhc {
namespace {

ClosedLoopConfig LoopConfig(const CaseOptions& opt, double default_duration_s) {
  ClosedLoopConfig c;
  c.duration_s = opt.duration_s > 0.0 ? opt.duration_s : default_duration_s;
  c.measured_compute_delay = opt.measured_compute_delay;
  c.fixed_compute_delay_s = opt.fixed_compute_delay_s;
  return c;
}

void Label(ClosedLoopLog* log, std::vector<std::string> states, std::vector<std::string> inputs) {
  log->state_names = std::move(states);
  log->input_names = std::move(inputs);
}

}  // namespace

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

CaseResult RunAngleRegulation(const CaseOptions& opt) {
  static constexpr double kThetaR = std::numbers::pi / 2.0;  // (38)
  static constexpr double kTheta12 = 0.0;                    // desired angle between H1 and H2
  const ControllerConfig c = AngleRegulationController();
  auto context = [&](int i, double /*t_s*/, const std::vector<Plan>& shared) {
    StepContext ctx;
    if (i == 0) {
      ctx.reference = [](double) { return Eigen::VectorXd(Eigen::Vector2d(0.0, kThetaR)); };
      return ctx;
    }
    // H2 tracks H1's shared plan (33); before the first plan arrives it
    // knows H1's initial angle.
    const Plan h1 = shared[0];
    ctx.reference = [h1](double t) {
      const double th1 = h1.empty() ? 0.5 : h1.StateAt(t)[AngleModel::kTheta];
      return Eigen::VectorXd(Eigen::Vector2d(0.0, th1 - kTheta12));
    };
    return ctx;
  };
  ClosedLoop<AngleModel> loop(LoopConfig(opt, 10.0), context);
  const AngleParams nominal;
  loop.AddVehicle(AngleModel(PerturbWithinBounds(nominal, opt.seed)), AngleModel(nominal), c,
                  AngleModel::State(0.0, 0.5));  // (37)
  loop.AddVehicle(AngleModel(PerturbWithinBounds(nominal, opt.seed + 1)), AngleModel(nominal), c,
                  AngleModel::State(0.0, 1.0));
  CaseResult out;
  out.log = loop.Run();
  Label(&out.log, {"r", "theta"}, {"F"});
  return out;
}

ControllerConfig WheeledCircleController(const CaseOptions& opt) {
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

CaseResult RunWheeledCircle(const CaseOptions& opt) {
  const PositionReference ref = ThesisCircle76();
  auto context = [ref](int, double, const std::vector<Plan>&) {
    StepContext ctx;
    ctx.reference = PositionStateReference(ref, WheeledModel::kNx);
    return ctx;
  };
  const WheeledParams nominal;
  const WheeledModel plant(PerturbWithinBounds(nominal, opt.seed), Friction::kDiscontinuous);
  const WheeledModel::State x0 =
      (WheeledModel::State() << 2.051, 0.815, 0, 0, 0).finished();  // (73)
  CaseResult out;
  if (opt.flat) {
    ControllerConfig c = WheeledFlatController(opt);
    c.horizon = WheeledCircleController(opt).horizon;  // (58)'s N_c = 4, as the spline case
    ClosedLoop<WheeledModel, FlatWheeledPolicy> loop(LoopConfig(opt, 30.0), context);
    loop.AddVehicle(plant, WheeledModel(nominal), c, x0);
    out.log = loop.Run();
  } else {
    ClosedLoop<WheeledModel> loop(LoopConfig(opt, 30.0), context);
    loop.AddVehicle(plant, WheeledModel(nominal), WheeledCircleController(opt), x0);
    out.log = loop.Run();
  }
  Label(&out.log, {"x", "y", "theta", "omega_l", "omega_r"}, {"U_l", "U_r"});
  return out;
}

ControllerConfig WheeledFlatController(const CaseOptions& opt) {
  ControllerConfig c = WheeledCircleController(opt);
  c.horizon.control_points = 6;
  c.solver.hessian = HessianMode::kGradientDifferences;
  return c;
}

WheeledModel::State Circle76RollingStart() {
  return (WheeledModel::State() << 2.35, 1.2, std::numbers::pi / 2, 13.0, 17.0).finished();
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

ControllerConfig HovercraftObstacleController(const CaseOptions& opt) {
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
  return c;
}

ControllerConfig HovercraftFollowerController(const std::vector<double>& r_ij_m) {
  ControllerConfig c;
  c.horizon = {1.0, 4, 50};  // (80)
  c.cost.effort_c = Eigen::Vector2d::Constant(CaseOptions{}.hovercraft_effort);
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

CaseResult RunHovercraftObstacle(const CaseOptions& opt) {
  const PositionReference ref = ThesisLine91();
  auto context = [ref](int, double, const std::vector<Plan>&) {
    StepContext ctx;
    ctx.reference =
        PositionStateReference(ref, HovercraftModel::kNx, HovercraftModel::kX, HovercraftModel::kY);
    return ctx;
  };
  // The start lies behind the obstacle as seen from (2.5, 2.75): 0.9 m past
  // its centre on the line from (2.5, 2.75) through it, then offset_m to the
  // side, at rest and heading at (2.5, 2.75). The straight approach still
  // crosses the obstacle (it passes ≈ 0.67·offset from the centre); exactly
  // on the line (offset 0) the potential field has a saddle there.
  const Eigen::Vector2d target(2.5, 2.75), center(1.5, 1.25);
  const Eigen::Vector2d dir = (center - target).normalized();
  const Eigen::Vector2d side(-dir.y(), dir.x());
  const Eigen::Vector2d start = center + dir * 0.9 + side * opt.start_offset_m;
  const Eigen::Vector2d to_target = target - start;
  const double heading = std::atan2(to_target.y(), to_target.x());
  const HovercraftParams nominal;
  ClosedLoop<HovercraftModel> loop(LoopConfig(opt, 19.0), context);
  const ControllerConfig c = HovercraftObstacleController(opt);
  loop.AddVehicle(HovercraftModel(PerturbWithinBounds(nominal, opt.seed)), HovercraftModel(nominal),
                  c,
                  (HovercraftModel::State() << 0, 0, 0, start.x(), start.y(), heading).finished());
  CaseResult out;
  out.log = loop.Run();
  out.obstacles = c.cost.obstacles;
  Label(&out.log, {"u", "v", "r", "x", "y", "theta"}, {"U_hM", "U_hT"});
  return out;
}

void WriteCsv(const ClosedLoopLog& log, std::ostream& out) {
  out << "t_s,vehicle";
  for (const auto& n : log.state_names) out << ',' << n;
  for (const auto& n : log.state_names) out << ",ref_" << n;
  for (const auto& n : log.input_names) out << ',' << n;
  out << ",solve_ms,step_ms,compute_delay_s,iterations,status,cost,fallback,neutral\n";
  out.precision(9);
  for (const StepRecord& s : log.steps) {
    out << s.t_s << ',' << s.vehicle;
    for (int i = 0; i < s.x.size(); ++i) out << ',' << s.x[i];
    for (size_t i = 0; i < log.state_names.size(); ++i) {
      out << ',';
      if (static_cast<Eigen::Index>(i) < s.ref.size()) out << s.ref[i];
    }
    for (int i = 0; i < s.u.size(); ++i) out << ',' << s.u[i];
    out << ',' << s.solve_ms << ',' << s.step_ms << ',' << s.compute_delay_s << ',' << s.iterations
        << ',' << ToString(s.status) << ',' << s.cost << ',' << s.fallback << ',' << s.neutral
        << '\n';
  }
}

}  // namespace drhc
