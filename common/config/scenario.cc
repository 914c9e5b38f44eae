#include "common/config/scenario.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "common/config/scenario_yaml.h"
#include "common/config/testbed_config.h"
#include "common/config/yaml_config.h"
#include "common/rhc/presets.h"

namespace drhc {
namespace {

Eigen::Vector2d Point(const ConfigNode& n, const std::string& key) {
  const std::vector<double> v = n.Numbers(key);
  if (v.size() != 2) n.Fail(key, "expected [x, y], got " + std::to_string(v.size()) + " numbers");
  return {v[0], v[1]};
}

// size numbers of any sign.
Eigen::VectorXd Signed(const ConfigNode& n, const std::string& key, int size) {
  const std::vector<double> v = n.Numbers(key);
  if (static_cast<int>(v.size()) != size) {
    n.Fail(key, "expected " + std::to_string(size) + " numbers, got " + std::to_string(v.size()));
  }
  return Eigen::Map<const Eigen::VectorXd>(v.data(), size);
}

// size weights, each ≥ 0.
Eigen::VectorXd Diagonal(const ConfigNode& n, const std::string& key, int size) {
  const Eigen::VectorXd v = Signed(n, key, size);
  for (double w : v) {
    if (w < 0) n.Fail(key, "weights must be ≥ 0, got " + std::to_string(w));
  }
  return v;
}

template <class E>
E Choice(const ConfigNode& n, const std::string& key, E fallback,
         const std::vector<std::pair<std::string, E>>& options) {
  if (!n.Has(key)) return fallback;
  const std::string s = n.String(key);
  std::string names;
  for (const auto& [name, value] : options) {
    if (name == s) return value;
    names += (names.empty() ? "" : ", ") + name;
  }
  n.Fail(key, "expected one of " + names + ", got '" + s + "'");
}

ReferenceSpec LoadReference(const ConfigNode& n) {
  ReferenceSpec r;
  r.type = n.String("type");
  if (r.type == "circle") {
    r.center_m = Point(n, "center");
    r.radius_m = n.Number("radius_m", 1.0, 0.0, 100.0);
    r.rate_rad_s = n.Number("rate_rad_s", 0.1, -100.0, 100.0);
  } else if (r.type == "constant") {
    r.position_m = Point(n, "position");
  } else if (r.type != "circle76" && r.type != "line63" && r.type != "line91" &&
             r.type != "line91_hold" && r.type != "circle92") {
    n.Fail("type",
           "expected circle76, line63, line91, line91_hold, circle92, circle or constant, got '" +
               r.type + "'");
  }
  r.ramp_s = n.Number("ramp_s", 0.0, 0.0, 600.0);
  return r;
}

// An open-loop schedule: segments in time order, each with num_inputs volts
// and optionally a sine (sine_v, omega_rad_s) on top.
InputSchedule LoadSchedule(const ConfigNode& vehicle, int num_inputs) {
  InputSchedule s;
  s.num_inputs = num_inputs;
  const ConfigNode n = vehicle["schedule"];
  if (n.size() == 0) vehicle.Fail("schedule", "a schedule needs at least one segment");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const ConfigNode seg = n[i];
    ScheduleSegment g;
    g.from_s = seg.Number("from_s", 0.0, -1e6, 1e6);
    if (!s.segments.empty() && g.from_s < s.segments.back().from_s) {
      seg.Fail("from_s", "segments must be in time order");
    }
    g.volts = Signed(seg, "volts", num_inputs);
    if (seg.Has("sine_v")) {
      g.sine_v = Signed(seg, "sine_v", num_inputs);
      g.omega_rad_s = seg.Number("omega_rad_s", 1.0, 0.0, 1e4);
    }
    s.segments.push_back(g);
  }
  return s;
}

// A parameter file (build/bin/sysid's identified_MODEL.yaml): `model` and
// named parameters; a path relative to the scenario file's folder.
ParamSet LoadNominalParams(const ConfigNode& vehicle, const std::string& file,
                           const std::string& scenario_path, ModelKind kind) {
  const std::string model = ToString(kind);
  std::filesystem::path p(file);
  if (p.is_relative()) p = std::filesystem::path(scenario_path).parent_path() / p;
  if (!std::filesystem::exists(p)) {
    vehicle.Fail("nominal_params", "no such file '" + p.string() + "'");
  }
  const ConfigNode root = ConfigNode::Load(p.string());
  if (root.String("model") != model) {
    root.Fail("model", "is '" + root.String("model") + "', the vehicle is " + model);
  }
  const std::vector<std::string> names = IdentifiedNames(kind);
  if (kind != ModelKind::kWheeled && kind != ModelKind::kHovercraft) {
    vehicle.Fail("nominal_params", "only wheeled and hovercraft models take a parameter file");
  }
  ParamSet out;
  for (const std::string& n : names) {
    // Any sign: least squares on noisy data can give one (sysid.md shows it).
    if (root.Has(n)) out[n] = {root.Number(n, 0.0, -1e6, 1e6), 0.0};
  }
  return out;
}

// The backend of a scenario's controllers unless its fleet.solver or a
// vehicle's solver names one: the dense backend for the nodes (no problem a
// scenario can set has general constraints), Ipopt for a centralized
// controller, whose joint problem of 48 wheeled vehicles (384 variables)
// Ipopt solves in 14.5 ms and dense_lm's Cholesky in 27 (docs/scale.md). The
// C++ presets keep Ipopt, the reference the other backends are checked
// against.
SolverBackend ScenarioBackend(FleetMode mode) {
  return mode == FleetMode::kCentralized ? SolverBackend::kIpopt : SolverBackend::kDenseLm;
}

// A `solver` section (a vehicle's, or fleet.solver for every vehicle): the
// keys it gives replace the controller's.
void ApplySolver(const ConfigNode& s, ControllerConfig* c) {
  c->solver.backend = Choice(s, "backend", c->solver.backend,
                             {{"ipopt", SolverBackend::kIpopt}, {"dense_lm", SolverBackend::kDenseLm}});
  c->solver.ipopt_linear_solver =
      Choice(s, "ipopt_linear_solver", c->solver.ipopt_linear_solver,
             {{"dense", IpoptLinearSolver::kDense}, {"mumps", IpoptLinearSolver::kMumps}});
  c->solver.ipopt_mu_oracle =
      Choice(s, "ipopt_mu_oracle", c->solver.ipopt_mu_oracle,
             {{"probing", IpoptMuOracle::kProbing},
              {"quality_function", IpoptMuOracle::kQualityFunction}});
  c->solver.hessian = Choice(s, "hessian", c->solver.hessian,
                             {{"gauss_newton", HessianMode::kGaussNewton},
                              {"gradient_differences", HessianMode::kGradientDifferences}});
  c->solver.time_budget_s = s.Number("time_budget_s", c->solver.time_budget_s, 1e-3, 10.0);
  c->solver.max_iterations =
      static_cast<int>(s.Integer("max_iterations", c->solver.max_iterations, 1, 3000));
  c->solver.lm_max_iterations =
      static_cast<int>(s.Integer("lm_max_iterations", c->solver.lm_max_iterations, 1, 100000));
  c->solver.lm_relative_decrease =
      s.Number("lm_relative_decrease", c->solver.lm_relative_decrease, 0.0, 1.0);
  c->solver.lm_cold_relative_decrease =
      s.Number("lm_cold_relative_decrease", c->solver.lm_cold_relative_decrease, 0.0, 1.0);
  c->solver.lm_gradient_tolerance =
      s.Number("lm_gradient_tolerance", c->solver.lm_gradient_tolerance, 0.0, 1e3);
  c->solver.tolerance = s.Number("tolerance", c->solver.tolerance, 1e-12, 1.0);
  c->solver.acceptable_tolerance =
      s.Number("acceptable_tolerance", c->solver.acceptable_tolerance, 1e-12, 1e3);
  c->cold_starts = static_cast<int>(s.Integer("cold_starts", c->cold_starts, 0, 64));
}

// Per-vehicle overrides of the preset's weights and solver.
void ApplyOverrides(const ConfigNode& v, ModelKind model, ControllerConfig* c) {
  // The sizes of the model the node runs (a test stand's is the angle-only one).
  const auto [nx, nu] = VisitNodeModel(model, []<class M>(std::type_identity<M>) {
    return std::pair<int, int>(M::kNx, M::kNu);
  });
  if (v.Has("weights")) {
    const ConfigNode w = v["weights"];
    if (w.Has("tracking_q")) c->cost.tracking_q = Diagonal(w, "tracking_q", nx);
    if (w.Has("tracking_r")) c->cost.tracking_r = Diagonal(w, "tracking_r", nx);
    if (w.Has("effort_c")) c->cost.effort_c = Diagonal(w, "effort_c", nu);
    c->cost.angle_weight = w.Number("angle_weight", c->cost.angle_weight, 0.0, 1e6);
    c->cost.angle_terminal_weight =
        w.Number("angle_terminal_weight", c->cost.angle_terminal_weight, 0.0, 1e6);
    c->cost.input_rate_weight = w.Number("input_rate_weight", c->cost.input_rate_weight, 0.0, 1e6);
    c->cost.heading_weight = w.Number("heading_weight", c->cost.heading_weight, 0.0, 1e6);
    c->cost.facing_weight = w.Number("facing_weight", c->cost.facing_weight, 0.0, 1e6);
    c->cost.path_around_obstacles =
        w.Bool("path_around_obstacles", c->cost.path_around_obstacles);
    c->cost.path_facing_weight =
        w.Number("path_facing_weight", c->cost.path_facing_weight, 0.0, 1e6);
    c->cost.path_margin_m = w.Number("path_margin_m", c->cost.path_margin_m, 0.0, 10.0);
    c->cost.formation_terminal_at_end =
        Choice(w, "formation_terminal", c->cost.formation_terminal_at_end,
               {{"neighbour_now", false}, {"neighbour_at_end", true}});
    c->cost.angle_mode = Choice(w, "angle_mode", c->cost.angle_mode,
                                {{"lateral", DesiredAngleMode::kLateral},
                                 {"literal", DesiredAngleMode::kLiteral},
                                 {"frozen", DesiredAngleMode::kFrozen}});
    if (w.Has("formation_weight") || w.Has("formation_terminal_weight")) {
      for (FormationEdgeConfig& e : c->cost.formation) {
        e.stage_weight = w.Number("formation_weight", e.stage_weight, 0.0, 1e6);
        e.terminal_weight = w.Number("formation_terminal_weight", e.terminal_weight, 0.0, 1e6);
      }
    }
    if (w.Has("obstacle_weight")) {
      for (ObstacleConfig& o : c->cost.obstacles) {
        o.weight = w.Number("obstacle_weight", o.weight, 0.0, 1e6);
      }
    }
  }
  if (v.Has("solver")) ApplySolver(v["solver"], c);
}

}  // namespace

std::string ToString(FleetMode m) {
  switch (m) {
    case FleetMode::kDecentralized:
      return "decentralized";
    case FleetMode::kNeighbourhood:
      return "neighbourhood";
    case FleetMode::kCentralized:
      return "centralized";
  }
  return "?";
}

std::string ToString(FaultEvent::Action a) {
  switch (a) {
    case FaultEvent::Action::kKill:
      return "kill";
    case FaultEvent::Action::kStart:
      return "start";
    case FaultEvent::Action::kRestart:
      return "restart";
    case FaultEvent::Action::kStop:
      return "stop";
    case FaultEvent::Action::kStepClock:
      return "step_clock";
  }
  return "?";
}

namespace {

// `faults:` — a list of {at_s, <action>: <process>[, for_s]}, one action
// per event, each naming a process of this scenario.
std::vector<FaultEvent> LoadFaults(const ConfigNode& fs, const Scenario& s) {
  std::set<std::string> processes = {"plant_sim", "vision_emulator", "radio_bridge"};
  // With clock: leader there is no clock_master: the leader's node is the clock.
  if (!s.testbed.clock_from_leader()) processes.insert("clock_master");
  if (s.mode == FleetMode::kCentralized) {
    processes.insert("central");  // the one controller process (node --central)
  } else {
    for (const FleetVehicle& v : s.vehicles) processes.insert("node_" + std::to_string(v.id));
  }
  // The viewer (with --view, or a scenario's viewer.address): killing or
  // stopping it must not disturb the fleet.
  if (s.testbed.viewer.on()) processes.insert("viewer");
  std::string known;
  for (const std::string& p : processes) known += (known.empty() ? "" : ", ") + p;
  std::vector<FaultEvent> out;
  for (std::size_t i = 0; i < fs.size(); ++i) {
    const ConfigNode f = fs[i];
    FaultEvent e;
    e.at_s = f.Number("at_s", 0.0, -2.0, s.duration_s);
    int actions = 0;
    for (const FaultEvent::Action a :
         {FaultEvent::Action::kKill, FaultEvent::Action::kStart, FaultEvent::Action::kRestart,
          FaultEvent::Action::kStop, FaultEvent::Action::kStepClock}) {
      if (!f.Has(ToString(a))) continue;
      ++actions;
      e.action = a;
      e.process = f.String(ToString(a));
      if (!processes.count(e.process)) {
        f.Fail(ToString(a), "no process '" + e.process + "' in this scenario (" + known + ")");
      }
    }
    if (actions != 1) {
      f.Fail("at_s",
             "a fault needs exactly one of kill, start, restart, stop, step_clock (it has " +
                 std::to_string(actions) + ")");
    }
    if (e.action == FaultEvent::Action::kStop) e.for_s = f.Number("for_s", 1.0, 0.001, 86400.0);
    if (e.action == FaultEvent::Action::kStepClock) {
      if (e.process != "clock_master") {
        f.Fail("step_clock", "only clock_master's time can step ('" + e.process +
                                 "' runs on its host's monotonic clock)");
      }
      if (!f.Has("by_s")) f.Fail("step_clock", "needs by_s, the step of global time (s)");
      // Whole microseconds, as clock_master takes them.
      e.by_s = std::round(f.Number("by_s", 0.0, -3600.0, 3600.0) * 1e6) / 1e6;
      if (e.by_s == 0.0) f.Fail("by_s", "a clock step of 0 s (under 1 µs) is no step");
    }
    out.push_back(e);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const FaultEvent& a, const FaultEvent& b) { return a.at_s < b.at_s; });
  return out;
}

}  // namespace

namespace {

// Why vehicle v cannot be a member of a joint problem (the centralized one,
// or a neighbourhood node's), or empty.
std::string NotAJointMember(const FleetVehicle& v) {
  const std::string who = "vehicle " + std::to_string(v.id);
  if (v.role == Role::kOpenLoop) return who + " is open_loop (it has no place in a joint solve)";
  if (v.fan_maps) return who + " has actuator_model: fan_maps (only a node's own controller maps its fans)";
  return "";
}

// fleet.mode neighbourhood: each node's joint problem holds its own and its
// neighbours' shooting problems, so they share a model and each can be a
// member; the parts of the second approach that read other vehicles' plans
// as data (separation from everyone, the leader's governor, the (88) shift)
// are not built for it.
void ValidateNeighbourhoods(const ConfigNode& fleet, const Scenario& s) {
  const auto refuse = [&](const std::string& what) {
    fleet.Fail("mode", "neighbourhood (the first approach), but " + what);
  };
  if (s.rhc.separation_m > 0) refuse("rhc.separation_m is set (separation is built for decentralized and centralized)");
  if (s.rhc.leader_governor_m > 0) refuse("rhc.leader_governor_m is set (the governor reads shared plans)");
  if (s.rhc.prediction == NeighbourPrediction::kSigmaShift) {
    refuse("rhc.prediction is sigma_shift (each node's window would differ from its estimates')");
  }
  for (const FleetVehicle& v : s.vehicles) {
    if (v.fan_maps) refuse(NotAJointMember(v));
    for (const FormationEdge& e : v.neighbours) {
      const FleetVehicle* n = s.Find(e.neighbour);
      if (!n) continue;  // reported by the graph check
      if (const std::string why = NotAJointMember(*n); !why.empty()) refuse(why);
      if (n->model != v.model) {
        refuse("vehicle " + std::to_string(v.id) + " (" + ToString(v.model) + ") and its neighbour " +
               std::to_string(n->id) + " (" + ToString(n->model) + ") differ in model");
      }
    }
  }
}

}  // namespace

const FleetVehicle* Scenario::Find(int id) const {
  for (const FleetVehicle& v : vehicles) {
    if (v.id == id) return &v;
  }
  return nullptr;
}

namespace {
// Everything of a resolved document but the unread-key check.
Scenario LoadFleet(const ConfigNode& root, const std::string& path);
}  // namespace

NodeConfig NodeConfigOf(const Scenario& sc, int id) {
  const FleetVehicle* me = sc.Find(id);
  if (!me) {
    throw std::invalid_argument(sc.testbed.file + ": fleet.vehicles has no vehicle " +
                                std::to_string(id));
  }
  NodeConfig c;
  c.me = *me;
  c.rhc = sc.rhc;
  const TestbedConfig& tb = sc.testbed;
  // The radio delivers commands a latency and half a playout frame late, at
  // its rate limit, once armed; a simulated vehicle's apply directly from
  // the first (DirectChannel). Both go neutral T_cmd after the last.
  c.actuator.command_timeout_s = tb.radio.channel.command_timeout_s;
  if (!me->simulated) {
    c.actuator.delay_s = tb.radio.latency_s + 0.5 / tb.radio.channel.frame_hz;
    if (c.rhc.model_radio_frames) {
      c.actuator.delay_s = tb.radio.latency_s;
      c.actuator.frame_period_s = 1.0 / tb.radio.channel.frame_hz;
      c.actuator.frame_phase_s = tb.radio.frame_phase_s;
    }
    c.actuator.rate_limit_v_per_s = tb.radio.channel.rate_limit_v_per_s;
    c.actuator.commands_to_arm = tb.radio.channel.valid_commands_to_arm;
  }
  // A simulated vehicle's exact state is not filtered; offset-free it still
  // has d estimated.
  c.filter = {(me->state_filter == StateFilter::kKalman && !me->simulated) ||
                  me->state_filter == StateFilter::kOffsetFree,
              tb.vision.camera.sigma_position_m, tb.vision.camera.sigma_angle_rad,
              me->state_filter == StateFilter::kOffsetFree};
  for (const FleetVehicle& v : sc.vehicles) {
    // With separation on every vehicle keeps apart from every other (all-to-all),
    // or in fleet order from those listed before it.
    const bool separates = sc.rhc.separation_m > 0 && v.id != id && v.role != Role::kOpenLoop;
    const bool yields_to_v = sc.rhc.separation_in_fleet_order && v.index < me->index;
    if (separates && yields_to_v) c.separation_ahead.push_back(v.id);
    bool uses = separates && !yields_to_v;
    for (const FormationEdge& e : v.neighbours) {
      if (e.neighbour != id) continue;
      uses = true;
      c.followers.push_back({v.id, e.r_ij_m, e.weight, e.offset_m});
    }
    // A governed leader hears the followers that keep an edge to it.
    if (sc.rhc.leader_governor_m > 0 && v.role == Role::kLeader) {
      for (const FormationEdge& e : me->neighbours) uses = uses || e.neighbour == v.id;
    }
    if (uses) c.plan_recipients.push_back(v.id);
  }
  c.to_viewer = tb.viewer.on();
  c.sensor_delay_bound_s = me->simulated ? 0.0 : tb.vision.camera.delay_max_s;
  if (sc.mode == FleetMode::kNeighbourhood) {
    c.share_inputs = true;
    for (const FormationEdge& e : me->neighbours) c.neighbourhood.push_back(*sc.Find(e.neighbour));
  }
  return c;
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  const ConfigNode root = ConfigNode::Of(path, ResolveScenarioYaml(path, overrides));
  const auto keys = OverriddenKeys(overrides);
  // The option that set key (or a key around it), if any.
  const auto option_of = [&](const std::string& key) -> std::optional<std::string> {
    // A compact form's key (vehicles[2].rol) reads after the expansion as its
    // section's (fleet.vehicles[2].rol): compare without the section too.
    const auto dot = key.find('.');
    const std::string tail = dot == std::string::npos ? key : key.substr(dot + 1);
    for (const auto& [set_key, option] : keys) {
      if (key == set_key || tail == set_key || key.rfind(set_key + ".", 0) == 0 || key.rfind(set_key + "[", 0) == 0 ||
          set_key.rfind(key + ".", 0) == 0 || set_key.rfind(key + "[", 0) == 0) {
        return option;
      }
    }
    return std::nullopt;
  };
  Scenario s;
  try {
    s = LoadFleet(root, path);
  } catch (const ConfigError& e) {
    // A bad value an override put there: name the option too.
    const std::string what = e.what();
    const auto q = what.find("key '");
    if (q != std::string::npos) {
      const auto end = what.find('\'', q + 5);
      if (const auto option = option_of(what.substr(q + 5, end - q - 5))) {
        throw ConfigError("--set " + *option + ": " + what);
      }
    }
    throw;
  }
  const auto unread = root.UnreadKeys();
  if (!unread.empty()) {
    const auto& [key, value] = unread.front();
    const std::string more = unread.size() > 1 ? " (and " + std::to_string(unread.size() - 1) +
                                                     " more, the last '" + unread.back().first + "')"
                                               : std::string();
    if (const auto option = option_of(key)) {
      throw ConfigError("--set " + *option + ": unknown key '" + key + "' (value '" + value +
                        "'): no part of the scenario reads it");
    }
    throw ConfigError(path + ": unknown key '" + key + "' (value '" + value +
                      "'): no part of the scenario reads it here — mistyped, or not for this "
                      "vehicle's role or model?" + more);
  }
  return s;
}

std::string ResolvedScenarioYaml(const std::string& path,
                                 const std::vector<std::string>& overrides) {
  LoadScenario(path, overrides);  // validated first: nothing invalid is printed
  YAML::Emitter out;
  out << ResolveScenarioYaml(path, overrides);
  return out.c_str();
}

namespace {

Scenario LoadFleet(const ConfigNode& root, const std::string& path) {
  Scenario s;
  s.testbed = LoadTestbedConfig(root);
  s.duration_s = root.Number("duration_s", 20.0, 0.1, 86400.0);
  s.seed = static_cast<std::uint64_t>(root.Integer("seed", 1, 0, 1LL << 52));
  if (root.Has("obstacles")) {
    const ConfigNode os = root["obstacles"];
    for (std::size_t i = 0; i < os.size(); ++i) {
      ObstacleConfig o;
      o.center_m = Point(os[i], "center");
      o.radius_m = os[i].Number("radius", 0.4, 0.0, 100.0);
      o.weight = os[i].Number("P", 1.0, 0.0, 1e6);
      s.obstacles.push_back(o);
    }
  }
  if (root.Has("lockstep")) {
    const ConfigNode l = root["lockstep"];
    LockstepSettings& ls = s.lockstep;
    ls.network_delay_min_s = l.Number("network_delay_min_s", ls.network_delay_min_s, 0.0, 1.0);
    ls.network_delay_max_s =
        l.Number("network_delay_max_s", ls.network_delay_max_s, ls.network_delay_min_s, 1.0);
    ls.compute_base_s = l.Number("compute_base_s", ls.compute_base_s, 0.0, 10.0);
    ls.compute_per_iteration_s =
        l.Number("compute_per_iteration_s", ls.compute_per_iteration_s, 0.0, 10.0);
    ls.dense_compute_base_s = l.Number("dense_compute_base_s", ls.dense_compute_base_s, 0.0, 10.0);
    ls.dense_compute_per_iteration_s =
        l.Number("dense_compute_per_iteration_s", ls.dense_compute_per_iteration_s, 0.0, 10.0);
    ls.start_s = l.Number("start_s", ls.start_s, -10.0, 0.0);
  }
  const ConfigNode fleet = root["fleet"];
  bool sigma_given = false;
  if (fleet.Has("rhc")) {
    const ConfigNode r = fleet["rhc"];
    RhcSettings& rhc = s.rhc;
    rhc.horizon.horizon_s = r.Number("horizon_s", 1.0, 0.05, 60.0);
    rhc.period_s = r.Number("period_s", 0.1, 0.005, rhc.horizon.horizon_s);
    rhc.horizon.control_points = static_cast<int>(r.Integer("control_points", 4, 2, 40));
    rhc.horizon.interpolation_points =
        static_cast<int>(r.Integer("interpolation_points", 50, 2, wire::kMaxPlanSamples - 1));
    rhc.actuation =
        Choice(r, "actuation", Actuation::kOnTheFly,
               {{"on_the_fly", Actuation::kOnTheFly}, {"retarded", Actuation::kRetarded}});
    // At most a period, and at most the 1 s ahead a radio channel takes a
    // Command's start (common/sim/radio.cc).
    rhc.command_lead_s = r.Number("command_lead_s", 0.0, 0.0, std::min(rhc.period_s, 1.0));
    if (rhc.command_lead_s > 0 && rhc.actuation == Actuation::kRetarded) {
      r.Fail("command_lead_s", "is " + r.String("command_lead_s") +
                                   " with actuation: retarded, whose plans already start a "
                                   "period after their step (use one or the other)");
    }
    rhc.prediction = Choice(r, "prediction", NeighbourPrediction::kSharedPlan,
                            {{"shared_plan", NeighbourPrediction::kSharedPlan},
                             {"constant_velocity", NeighbourPrediction::kConstantVelocity},
                             {"sigma_shift", NeighbourPrediction::kSigmaShift}});
    // σ (81) = ζ + φ + T_SD: a number, or `auto` (the default): the thesis's
    // estimates of ζ (1 ms, Fig.101) and φ (5 ms, Fig.102) and this
    // scenario's camera delay bound T_SD. Each node reports the σ its run
    // measured (summary sigma_81).
    if (r.Has("sigma_s") && r.String("sigma_s") != "auto") {
      rhc.sigma_s = r.Number("sigma_s", rhc.sigma_s, 0.0, rhc.horizon.horizon_s);
      sigma_given = true;
    }
    rhc.delay_compensation = r.Bool("delay_compensation", true);
    rhc.repeat_sends = r.Bool("repeat_sends", rhc.repeat_sends);
    rhc.model_radio_frames = r.Bool("model_radio_frames", rhc.model_radio_frames);
    rhc.resend_unplayed = r.Bool("resend_unplayed", rhc.resend_unplayed);
    rhc.max_measurement_age_s =
        r.Number("max_measurement_age_s", rhc.max_measurement_age_s, 0.01, 60.0);
    rhc.separation_m = r.Number("separation_m", rhc.separation_m, 0.0, 10.0);
    rhc.separation_radius_m =
        r.Number("separation_radius_m", rhc.separation_radius_m, 0.0, 100.0);
    rhc.separation_weight = r.Number("separation_weight", rhc.separation_weight, 0.0, 1e9);
    rhc.separation_slots =
        static_cast<int>(r.Integer("separation_slots", rhc.separation_slots, 1, 64));
    rhc.separation_in_fleet_order = Choice(r, "separation_priority", rhc.separation_in_fleet_order,
                                           {{"mutual", false}, {"fleet_order", true}});
    // The half-planes are a mutual scheme (each of two keeps half); in fleet
    // order only the later vehicle keeps apart, so it keeps the whole
    // distance: the distance form, unless the scenario asks otherwise.
    const bool form_given = r.Has("separation_form");
    rhc.separation_form =
        Choice(r, "separation_form", rhc.separation_form,
               {{"distance", SeparationForm::kDistance}, {"halfplane", SeparationForm::kHalfPlane}});
    if (rhc.separation_in_fleet_order && rhc.separation_form == SeparationForm::kHalfPlane) {
      if (form_given) {
        r.Fail("separation_form", "halfplane keeps half the distance on each side, for "
                                  "separation_priority mutual; in fleet_order only the later "
                                  "vehicle keeps apart (use distance)");
      }
      rhc.separation_form = SeparationForm::kDistance;
    }
    rhc.separation_horizon_s =
        r.Number("separation_horizon_s", rhc.separation_horizon_s, 0.0, 100.0);
    rhc.leader_governor_m = r.Number("leader_governor_m", rhc.leader_governor_m, 0.0, 10.0);
    rhc.rejoin_ramp_s = r.Number("rejoin_ramp_s", rhc.rejoin_ramp_s, 0.0, 60.0);
    rhc.neighbourhood_prior_weight =
        r.Number("neighbourhood_prior_weight", rhc.neighbourhood_prior_weight, 0.0, 1e6);
  }
  if (!sigma_given) {
    s.rhc.sigma_s = kSigmaZetaEstimateS + kSigmaPhiEstimateS + s.testbed.vision.camera.delay_max_s;
  }
  // Each node sends one Command per period, when its solve ends: a T_cmd
  // under two periods puts vehicles to neutral on ordinary solve-time jitter.
  if (s.testbed.radio.channel.command_timeout_s < 2.0 * s.rhc.period_s - 1e-9) {
    root["radio_bridge"].Fail(
        "command_timeout_s",
        "T_cmd " + std::to_string(s.testbed.radio.channel.command_timeout_s) +
            " s is under two RHC periods (fleet.rhc.period_s " + std::to_string(s.rhc.period_s) +
            " s): a command that ends its solve later than the previous one would put the "
            "vehicle to neutral");
  }
  std::map<int, const VehicleConfig*> plant;
  for (const VehicleConfig& v : s.testbed.plant.vehicles) plant[v.id] = &v;
  std::set<int> channels;
  for (const auto& c : s.testbed.radio.channels) channels.insert(c.first);

  s.mode = Choice(fleet, "mode", FleetMode::kDecentralized,
                  {{"decentralized", FleetMode::kDecentralized},
                   {"neighbourhood", FleetMode::kNeighbourhood},
                   {"centralized", FleetMode::kCentralized}});
  const ConfigNode vs = fleet["vehicles"];
  if (vs.size() == 0) fleet.Fail("vehicles", "needs at least one vehicle");
  for (std::size_t i = 0; i < vs.size(); ++i) {
    const ConfigNode v = vs[i];
    FleetVehicle fv;
    fv.index = static_cast<int>(i) + 1;
    fv.id = static_cast<int>(v.Integer("id", 0, 0, 65534));
    if (s.Find(fv.id)) v.Fail("id", "vehicle " + std::to_string(fv.id) + " is listed twice");
    const auto p = plant.find(fv.id);
    if (p == plant.end()) {
      v.Fail("id", "vehicle " + std::to_string(fv.id) + " has no plant_sim.vehicles entry");
    }
    fv.model = p->second->model;
    fv.simulated = p->second->simulated;
    fv.state_filter = Choice(v, "state_filter", Facts(fv.model).default_filter,
                             {{"kalman", StateFilter::kKalman},
                              {"offset_free", StateFilter::kOffsetFree},
                              {"none", StateFilter::kNone}});
    if (fv.state_filter == StateFilter::kOffsetFree && fv.model != ModelKind::kWheeled) {
      v.Fail("state_filter", "offset_free takes an input offset, which only the wheeled model has");
    }
    if (!s.testbed.vision.nodes.count(fv.id)) {
      v.Fail("id", "vehicle " + std::to_string(fv.id) +
                       " has no vision_emulator.nodes entry (its node's address)");
    }
    if (!fv.simulated && !channels.count(fv.id)) {
      v.Fail("id", "vehicle " + std::to_string(fv.id) + " has no radio_bridge.channels entry");
    }
    fv.role = Choice(
        v, "role", Role::kLeader,
        {{"leader", Role::kLeader}, {"follower", Role::kFollower}, {"open_loop", Role::kOpenLoop}});
    if (Facts(fv.model).test_stand && fv.role != Role::kOpenLoop) {
      v.Fail("role", "a " + std::string(ToString(fv.model)) +
                         " on its test stand has no controller: its role must be open_loop");
    }
    if (fv.role == Role::kOpenLoop) {
      fv.schedule = LoadSchedule(v, Facts(fv.model).nu);
      fv.validation_run = Choice(v, "sysid", false, {{"identify", false}, {"validate", true}});
    } else if (fv.role == Role::kLeader) {
      fv.reference = LoadReference(v["reference"]);
    } else {
      const ConfigNode ns = v["neighbours"];
      if (ns.size() == 0) v.Fail("neighbours", "a follower needs at least one neighbour");
      for (std::size_t j = 0; j < ns.size(); ++j) {
        FormationEdge e;
        e.neighbour = static_cast<int>(ns[j].Integer("id", 0, 0, 65534));
        if (ns[j].Has("offset")) {
          if (fv.model != ModelKind::kWheeled && fv.model != ModelKind::kHovercraft) {
            ns[j].Fail("offset", "the displacement form is a wheeled or hovercraft vehicle's (this "
                                 "is a " + std::string(ToString(fv.model)) + ")");
          }
          e.offset_m = Point(ns[j], "offset");
          const double r = e.offset_m->norm();
          if (!(r <= 100.0)) ns[j].Fail("offset", "expected |offset| <= 100 m");
        }
        e.r_ij_m = ns[j].Number("r_ij", e.offset_m ? e.offset_m->norm() : 0.1, 0.0, 100.0);
        if (e.offset_m && std::abs(e.r_ij_m - e.offset_m->norm()) > 1e-9) {
          ns[j].Fail("r_ij", "differs from |offset| = " + std::to_string(e.offset_m->norm()) +
                                 " m (give one of them)");
        }
        e.weight = ns[j].Number("weight", 1.0, 0.0, 1e6);
        if (e.neighbour == fv.id) ns[j].Fail("id", "a vehicle cannot be its own neighbour");
        fv.neighbours.push_back(e);
      }
    }
    std::vector<double> r_ij;
    for (const FormationEdge& e : fv.neighbours) r_ij.push_back(e.r_ij_m);
    fv.controller = ControllerPreset(fv.model, fv.role == Role::kLeader, s.rhc.horizon,
                                     s.rhc.period_s, r_ij, s.obstacles);
    if (s.rhc.prediction == NeighbourPrediction::kSigmaShift && fv.role == Role::kFollower) {
      // (88): the formation and effort terms over [t + (i−1)σ, t + T + (i−1)σ],
      // i the 1-based position in fleet.vehicles, (i−1)σ in samples; the
      // horizon runs on to its end.
      HorizonConfig& h = fv.controller.horizon;
      const double dt = h.horizon_s / h.interpolation_points;
      const int shift = static_cast<int>(std::lround(i * s.rhc.sigma_s / dt));
      if (h.interpolation_points + shift > wire::kMaxPlanSamples - 1) {
        vs[i].Fail("id", "(i−1)σ = " + std::to_string(i * s.rhc.sigma_s) + " s extends vehicle " +
                             std::to_string(fv.id) + "'s horizon to " +
                             std::to_string(h.interpolation_points + shift) +
                             " samples, past the " + std::to_string(wire::kMaxPlanSamples - 1) +
                             " a plan carries");
      }
      fv.controller.cost.shift_stages = shift;
      h.interpolation_points += shift;
      h.horizon_s += shift * dt;
    }
    fv.fan_maps = Choice(v, "actuator_model", false, {{"linear", false}, {"fan_maps", true}});
    if (fv.fan_maps && (fv.model != ModelKind::kHovercraft || fv.role == Role::kOpenLoop)) {
      v.Fail("actuator_model", "fan_maps is a hovercraft controller's (this vehicle is a " +
                                   std::string(ToString(fv.model)) + ", " + ToString(fv.role) +
                                   ")");
    }
    if (v.Has("nominal_params")) {
      fv.nominal_params_file = v.String("nominal_params");
      fv.nominal_params = LoadNominalParams(v, fv.nominal_params_file, path, fv.model);
    }
    fv.controller.solver.backend = ScenarioBackend(s.mode);
    if (fleet.Has("solver")) ApplySolver(fleet["solver"], &fv.controller);
    ApplyOverrides(v, fv.model, &fv.controller);
    for (std::size_t j = 0; j < fv.controller.cost.formation.size() && j < fv.neighbours.size();
         ++j) {
      fv.controller.cost.formation[j].stage_weight *= fv.neighbours[j].weight;
      fv.controller.cost.formation[j].terminal_weight *= fv.neighbours[j].weight;
      fv.controller.cost.formation[j].offset_m = fv.neighbours[j].offset_m;
    }
    std::erase_if(fv.controller.cost.obstacles,
                  [](const ObstacleConfig& o) { return o.weight <= 0; });
    if (fv.role != Role::kOpenLoop) {
      fv.controller.cost.separation_m = s.rhc.separation_m;
      fv.controller.cost.separation_weight = s.rhc.separation_weight;
      fv.controller.cost.separation_slots = s.rhc.separation_slots;
      fv.controller.cost.separation_form = s.rhc.separation_form;
      fv.controller.cost.separation_horizon_s = s.rhc.separation_horizon_s;
    }
    s.vehicles.push_back(fv);
  }
  // The graph may only name fleet vehicles.
  for (std::size_t i = 0; i < vs.size(); ++i) {
    for (std::size_t j = 0; j < s.vehicles[i].neighbours.size(); ++j) {
      const int n = s.vehicles[i].neighbours[j].neighbour;
      if (!s.Find(n)) {
        vs[i]["neighbours"][j].Fail(
            "id", "unknown vehicle " + std::to_string(n) + " (not in fleet.vehicles)");
      }
    }
  }
  if (s.mode == FleetMode::kNeighbourhood) ValidateNeighbourhoods(fleet, s);
  if (s.mode != FleetMode::kNeighbourhood && s.rhc.neighbourhood_prior_weight > 0) {
    fleet["rhc"].Fail("neighbourhood_prior_weight",
                      "is for fleet.mode neighbourhood (this fleet is " + ToString(s.mode) + ")");
  }
  if (s.mode == FleetMode::kCentralized) {
    for (const FleetVehicle& v : s.vehicles) {
      if (const std::string why = NotAJointMember(v); !why.empty()) {
        fleet.Fail("mode", "centralized, but " + why);
      }
      if (v.model != s.vehicles.front().model ||
          (v.model != ModelKind::kWheeled && v.model != ModelKind::kHovercraft)) {
        fleet.Fail("mode", "centralized needs one model for the whole fleet, wheeled or "
                           "hovercraft; vehicle " + std::to_string(v.id) + " is " +
                               std::string(ToString(v.model)));
      }
    }
  }
  if (s.mode == FleetMode::kCentralized && s.rhc.separation_in_fleet_order) {
    fleet["rhc"].Fail("separation_priority",
                      "fleet_order is the nodes' order of who yields to whom; the centralized "
                      "controller plans every vehicle at once (use mutual)");
  }
  if (s.mode == FleetMode::kCentralized && s.rhc.prediction == NeighbourPrediction::kSigmaShift) {
    fleet["rhc"].Fail("prediction", "sigma_shift shifts each node's horizon by its (i−1)σ; the "
                                    "centralized controller has one horizon and exchanges no plans");
  }
  if (s.mode == FleetMode::kCentralized && s.testbed.clock_from_leader()) {
    root.Fail("clock", "leader needs a node per vehicle (fleet.mode decentralized): the "
                       "centralized controller is not a leader's node");
  }
  if (root.Has("faults")) s.faults = LoadFaults(root["faults"], s);
  return s;
}

}  // namespace

}  // namespace drhc
