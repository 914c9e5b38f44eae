#include "tests/harness/cases.h"

#include <cmath>
#include <numbers>

#include "common/models/perturb.h"
#include "common/rhc/reference.h"

namespace drhc {
namespace {

// The case's choices of backend and Ipopt path, and its budget if it sets one.
void ApplySolverOptions(const CaseOptions& opt, SolverOptions* s) {
  s->backend = opt.backend;
  s->ipopt_linear_solver = opt.ipopt_linear_solver;
  s->ipopt_mu_oracle = opt.ipopt_mu_oracle;
  s->external = opt.external_backend;
  if (opt.time_budget_s) s->time_budget_s = *opt.time_budget_s;
}

ClosedLoopConfig LoopConfig(const CaseOptions& opt, double default_duration_s) {
  ClosedLoopConfig c;
  c.duration_s = opt.duration_s > 0.0 ? opt.duration_s : default_duration_s;
  c.measured_compute_delay = opt.measured_compute_delay;
  c.fixed_compute_delay_s = opt.fixed_compute_delay_s;
  c.allocations = opt.allocations;
  c.on_step = opt.on_step;
  return c;
}

void Label(ClosedLoopLog* log, std::vector<std::string> states, std::vector<std::string> inputs) {
  log->state_names = std::move(states);
  log->input_names = std::move(inputs);
}

}  // namespace

CaseResult RunAngleRegulation(const CaseOptions& opt) {
  static constexpr double kThetaR = std::numbers::pi / 2.0;  // (38)
  static constexpr double kTheta12 = 0.0;                    // desired angle between H1 and H2
  const ControllerConfig c = AngleRegulationController();
  auto context = [&](int i, double /*t_s*/, const std::vector<Plan>& shared) {
    StepContext ctx;
    if (i == 0) {
      ctx.reference = [](double) { return ReferenceState(Eigen::Vector2d(0.0, kThetaR)); };
      return ctx;
    }
    // H2 tracks H1's shared plan (33); before the first plan arrives it
    // knows H1's initial angle.
    const Plan h1 = shared[0];
    ctx.reference = [h1](double t) {
      const double th1 = h1.empty() ? 0.5 : h1.StateAt(t)[AngleModel::kTheta];
      return ReferenceState(Eigen::Vector2d(0.0, th1 - kTheta12));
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

WheeledModel::State Circle76RollingStart() {
  return (WheeledModel::State() << 2.35, 1.2, std::numbers::pi / 2, 13.0, 17.0).finished();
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
  ControllerConfig c = HovercraftObstacleController(opt);
  ApplySolverOptions(opt, &c.solver);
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

FollowerGeometry FollowerOnCircle(int neighbours) {
  FollowerGeometry g;
  g.center = Eigen::Vector2d(1.6, 1.2);
  auto on_circle = [c = g.center](double radius, double lag_rad) {
    return [c, radius, lag_rad](double t) {
      return Eigen::Vector2d(c + radius *
                                     Eigen::Vector2d(std::cos(t - lag_rad), std::sin(t - lag_rad)));
    };
  };
  g.slot = on_circle(0.75, 0.2);
  const std::vector<std::function<Eigen::Vector2d(double)>> all = {
      on_circle(0.75, 0.0), on_circle(0.9, 0.25), on_circle(0.75, 0.4), on_circle(0.6, 0.15)};
  g.neighbours.assign(all.begin(), all.begin() + neighbours);
  for (const auto& nb : g.neighbours) g.r_ij.push_back((g.slot(0.0) - nb(0.0)).norm());
  return g;
}

FollowerCase RunFollowerOnCircle(const CaseOptions& opt, int neighbours, double slot_offset_m) {
  FollowerCase out;
  out.geometry = FollowerOnCircle(neighbours);
  const FollowerGeometry& g = out.geometry;
  ControllerConfig cfg = WheeledFollowerController(g.r_ij);
  ApplySolverOptions(opt, &cfg.solver);
  ClosedLoop<WheeledModel> loop(LoopConfig(opt, 30.0),
                                [tracks = g.neighbours](int, double, const std::vector<Plan>&) {
                                  StepContext ctx;
                                  ctx.neighbours = tracks;
                                  return ctx;
                                });
  const Eigen::Vector2d p0 = g.slot(0.0) + slot_offset_m * (g.slot(0.0) - g.center).normalized();
  WheeledModel::State x0;
  x0 << p0.x(), p0.y(), -0.2 + std::numbers::pi / 2, 13.0, 17.0;
  loop.AddVehicle(
      WheeledModel(PerturbWithinBounds(WheeledParams{}, opt.seed), Friction::kDiscontinuous),
      WheeledModel(), cfg, x0);
  out.result.log = loop.Run();
  Label(&out.result.log, {"x", "y", "theta", "omega_l", "omega_r"}, {"U_l", "U_r"});
  return out;
}

}  // namespace drhc
