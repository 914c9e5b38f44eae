// A scenario: one YAML file for every process of a run, in the long form
// below or the compact one (one entry per vehicle: scenario_yaml.h); every key
// is listed in docs/scenarios.md. The long form is the testbed sections
// (clock_master, plant_sim, vision_emulator, radio_bridge; testbed_config.h)
// plus the fleet's controllers:
//
//   duration_s: 30
//   seed: 1                      # recorded with the run; seeds the processes
//   obstacles: [{center: [1.5, 1.25], radius: 0.4}]          # (90), world
//   fleet:
//     mode: decentralized          # | neighbourhood (24)-(27) | centralized (one joint solve)
//     rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4,   # (80)
//           interpolation_points: 50,
//           actuation: on_the_fly,     # (18) | retarded (17)
//           prediction: shared_plan,   # | constant_velocity | sigma_shift (88)
//           sigma_s: auto,             # σ of (81) for sigma_shift (auto: 1 ms + 5 ms + T_SD)
//           delay_compensation: true}
//     vehicles:
//       - {id: 1, role: leader, reference: {type: line91}}
//       - {id: 2, role: follower, neighbours: [{id: 1, r_ij: 0.1}]}   # weight: scales an edge
//       - {id: 3, role: open_loop, schedule: [{from_s: 0, volts: [0, 0],
//                                              sine_v: [0.5, 0.5], omega_rad_s: 0.3},
//                                             {from_s: 5, volts: [0.4, 0.4]}],
//          sysid: validate}     # or identify (the default): what build/bin/sysid uses it for
//       - {id: 4, role: leader, reference: {type: line91},
//          nominal_params: params/hovercraft_seed1.yaml}   # relative to this file
//   lockstep: {network_delay_min_s: 5e-5, network_delay_max_s: 3e-4,  # optional
//              compute_base_s: 0.0012, compute_per_iteration_s: 0.0012}
//
// Each vehicle's model and initial state are its plant_sim.vehicles entry.
// A vehicle's controller starts from the preset of its model and role (the
// thesis's weights; common/rhc/presets.h) and may override any weight:
//       weights: {tracking_q: [..], tracking_r: [..], effort_c: [..],
//                 angle_weight: .., formation_weight: .., obstacle_weight: ..,
//                 input_rate_weight: .., heading_weight: ..}   # the last two beyond the thesis
//       solver: {hessian: gauss_newton | gradient_differences, time_budget_s: ..}
//
// LoadScenario validates everything once, including the cross references
// (every fleet vehicle is a plant vehicle with a camera or simulated link and
// a radio channel; every neighbour is a fleet vehicle) and that no key is
// left unread, and throws ConfigError naming the file (or the --set option),
// the key and the bad value.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/node/node_config.h"
#include "common/testbed/settings.h"

namespace drhc {

// What the lockstep run (one process, virtual time) models that a process
// run measures: the one-way delay of every datagram (uniform, seeded; FIFO
// per link, as loopback UDP) and each step's compute time, t_c = base +
// per_iteration × Ipopt iterations, deterministic so a seed fixes the run.
// Defaults: a least-squares fit of solve_ms on iterations over the nodes of
// 12 s process runs of wheeled_formation_3_camera and hovercraft_formation_3
// on a 2-core machine, with Ipopt's lean path (dense LDLᵀ, probing): base
// 0.3-1.7 ms, 0.8-1.7 ms per iteration; all together 1.2 and 1.2 ms
// (scripts/fit_compute_model.py; with MUMPS it was 3.1 and 2.7 ms).
struct LockstepSettings {
  double network_delay_min_s = 50e-6;
  double network_delay_max_s = 300e-6;
  double compute_base_s = 1.2e-3;
  double compute_per_iteration_s = 1.2e-3;
  // The same for a node on the dense backend (solver: {backend: dense_lm}):
  // a least-squares fit of solver_bench's dense_lm step times on their
  // iterations (0.12-0.65 ms at 1.3-11 iterations; docs/rhc.md), the
  // controller step alone, not yet measured in node processes.
  double dense_compute_base_s = 0.05e-3;
  double dense_compute_per_iteration_s = 0.055e-3;
  double start_s = -0.5;  // the testbed runs from here; steps from t = 0
};

// One event of the fault schedule (`faults:`), carried out on the processes
// of a run by the launcher (scripts/experiment) at experiment time at_s:
//   kill     SIGKILL the process
//   start    start it again, with the arguments it was first started with
//   restart  kill, then start (a restarted clock_master counts time from its
//            own start again: every process on the old timeline loses sync)
//   stop     SIGSTOP it, SIGCONT for_s later (a frozen camera)
//   step_clock  clock_master's time jumps by by_s (it keeps running); only
//            clock_master: every other process's time is its host's
//            monotonic clock, which cannot step
// A lockstep run has no processes: it ignores the schedule.
struct FaultEvent {
  enum class Action { kKill, kStart, kRestart, kStop, kStepClock };
  double at_s = 0.0;
  Action action = Action::kKill;
  std::string process;  // clock_master, plant_sim, vision_emulator, radio_bridge, node_<id>
  double for_s = 0.0;   // stop only
  double by_s = 0.0;    // step_clock only: the step of global time (s, nonzero)
};
std::string ToString(FaultEvent::Action a);

// Who solves (fleet.mode): a node per vehicle on its own problem with its
// neighbours' shared plans as data (decentralized: the thesis's second DRHC
// approach (28)-(30)); a node per vehicle on the joint problem of its
// neighbourhood, its neighbours' inputs estimated beside its own
// (neighbourhood: the first approach (24)-(27); common/node/neighbourhood.h);
// or one centralized controller on the fleet's joint problem (the baseline;
// common/node/central_core.h). Centralized needs one model for the fleet
// (wheeled or hovercraft) and no open-loop vehicle; neighbourhood one model
// per neighbourhood and no open-loop neighbour.
enum class FleetMode { kDecentralized, kNeighbourhood, kCentralized };
std::string ToString(FleetMode m);

struct Scenario {
  TestbedConfig testbed;
  FleetMode mode = FleetMode::kDecentralized;
  LockstepSettings lockstep;
  double duration_s = 20.0;
  std::uint64_t seed = 1;
  RhcSettings rhc;
  std::vector<ObstacleConfig> obstacles;  // the world's (clearance is measured to these)
  std::vector<FleetVehicle> vehicles;
  std::vector<FaultEvent> faults;  // in time order

  const FleetVehicle* Find(int id) const;
};

// What the node of vehicle id needs (NodeConfig): its vehicle, the RHC
// settings, its actuator link and camera filter from the testbed sections,
// and the vehicles that use its plan. Throws std::invalid_argument naming the
// id when the scenario has no such vehicle.
NodeConfig NodeConfigOf(const Scenario& sc, int id);

// Loads and validates a scenario file in its long or compact form
// (common/config/scenario_yaml.h) with KEY=VALUE overrides applied. A key
// no part of the loader reads is an error naming the file (or the option
// that set it), the key and its value.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});
// The scenario as the processes read it: validated, then printed in the long
// form (YAML) with the overrides applied, for the launcher and the report.
std::string ResolvedScenarioYaml(const std::string& path,
                                 const std::vector<std::string>& overrides = {});

}  // namespace drhc
