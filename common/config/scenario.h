// A scenario: one YAML file for every process of a run. The testbed sections
// (clock_master, plant_sim, vision_emulator, radio_bridge; testbed_config.h)
// plus the fleet's controllers:
//
//   duration_s: 30
//   seed: 1                      # recorded with the run; seeds the processes
//   obstacles: [{center: [1.5, 1.25], radius: 0.4}]          # (90), world
//   fleet:
//     rhc: {horizon_s: 1.0, period_s: 0.1, control_points: 4,   # (80)
//           interpolation_points: 50,
//           actuation: on_the_fly,     # (18) | retarded (17)
//           prediction: shared_plan,   # | constant_velocity | sigma_shift (88)
//           sigma_s: 0.066,            # σ of (81), for sigma_shift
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
//              compute_base_s: 0.003, compute_per_iteration_s: 0.0028}
//
// Each vehicle's model and initial state are its plant_sim.vehicles entry.
// A vehicle's controller starts from the preset of its model and role (the
// thesis's weights; see ControllerPreset) and may override any weight:
//       weights: {tracking_q: [..], tracking_r: [..], effort_c: [..],
//                 angle_weight: .., formation_weight: .., obstacle_weight: ..,
//                 input_rate_weight: .., heading_weight: ..}   # the last two beyond the thesis
//       solver: {hessian: gauss_newton | gradient_differences, time_budget_s: ..}
//
// LoadScenario validates everything once, including the cross references
// (every fleet vehicle is a plant vehicle with a camera or simulated link and
// a radio channel; every neighbour is a fleet vehicle), and throws
// ConfigError naming the file, the key and the bad value.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/config/testbed_config.h"
#include "common/rhc/controller.h"
#include "common/rhc/neighbours.h"
#include "common/rhc/reference.h"
#include "common/sysid/identify.h"
#include "common/sysid/schedule.h"

namespace drhc {

// open_loop: no controller; the node sends an input schedule (step tests).
enum class Role { kLeader, kFollower, kOpenLoop };
// When a solved plan takes effect: on the fly (18), as soon as the solve ends
// (the previous plan runs until then); retarded (17), one period later (the
// problem starts from the state predicted at t_s + δ).
enum class Actuation { kOnTheFly, kRetarded };
const char* ToString(Actuation a);
const char* ToString(NeighbourPrediction p);

struct ReferenceSpec {
  // circle76 (76), line63 (63), line91 (91), line91_hold ((91) held at its
  // 20 s point), circle92 (92), circle (center, radius_m, rate_rad_s),
  // constant (position).
  std::string type = "circle76";
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double radius_m = 1.0, rate_rad_s = 0.0;
};
PositionReference MakeReference(const ReferenceSpec& spec);

struct FormationEdge {
  int neighbour = 0;
  double r_ij_m = 0.1;
  double weight = 1.0;  // scales this edge's P and K (beyond the thesis: (61) weighs all alike)
};

enum class StateFilter { kNone, kKalman, kOffsetFree };

struct FleetVehicle {
  int id = 0;
  int index = 1;      // i of (88): 1-based position in fleet.vehicles
  std::string model;  // wheeled | hovercraft (from plant_sim.vehicles)
  Role role = Role::kLeader;
  std::optional<ReferenceSpec> reference;  // leaders
  std::vector<FormationEdge> neighbours;   // followers
  bool simulated = false;                  // mixed reality: exact state, inputs applied directly
  // `state_filter: kalman | offset_free | none`: the node's own state from
  // Kalman-filtered camera poses (CameraFilter, common/rhc/state_estimate.h),
  // the same with an input disturbance estimated and predicted with
  // (offset-free), or each measurement as it is (the thesis's finite
  // differences). Default: kalman for hovercraft, offset_free for wheeled
  // vehicles, none for the angle model (the README says why).
  StateFilter state_filter = StateFilter::kNone;
  std::optional<InputSchedule> schedule;  // open_loop
  bool validation_run = false;            // open_loop: held out of identification (sysid)
  // The controller's (and state estimator's) model parameters where they
  // differ from the nominal ones: from `nominal_params: FILE`, a file
  // build/bin/sysid writes (identified_MODEL.yaml). Empty: nominal.
  ParamSet nominal_params;
  std::string nominal_params_file;
  ControllerConfig controller;
};

struct RhcSettings {
  HorizonConfig horizon;  // T, N_c, N_i
  double period_s = 0.1;  // δ
  Actuation actuation = Actuation::kOnTheFly;
  NeighbourPrediction prediction = NeighbourPrediction::kSharedPlan;
  // σ = ζ + φ + T_SD (81): ≈ 1 ms transmission, ≈ 5 ms computation and the
  // camera's 60 ms delay bound (41).
  double sigma_s = 0.066;
  bool delay_compensation = true;
};

// What the lockstep run (one process, virtual time) models that a process
// run measures: the one-way delay of every datagram (uniform, seeded; FIFO
// per link, as loopback UDP) and each step's compute time, t_c = base +
// per_iteration × Ipopt iterations, deterministic so a seed fixes the run.
// Defaults: a least-squares fit of solve_ms on iterations over the nodes of
// 12 s process runs of wheeled_formation_3 and hovercraft_formation_3 on a
// 2-core machine (base 1.9–3.7 ms, 2.3–3.6 ms per iteration; all together
// 3.1 and 2.7 ms: scripts/fit_compute_model.py).
struct LockstepSettings {
  double network_delay_min_s = 50e-6;
  double network_delay_max_s = 300e-6;
  double compute_base_s = 3.0e-3;
  double compute_per_iteration_s = 2.8e-3;
  double start_s = -0.5;  // the testbed runs from here; steps from t = 0
};

struct Scenario {
  TestbedConfig testbed;
  LockstepSettings lockstep;
  double duration_s = 20.0;
  std::uint64_t seed = 1;
  RhcSettings rhc;
  std::vector<ObstacleConfig> obstacles;  // the world's (clearance is measured to these)
  std::vector<FleetVehicle> vehicles;

  const FleetVehicle* Find(int id) const;
};

// The thesis's controller of a model and role, before overrides: wheeled
// leader (75) with (66), wheeled follower (57)/(61), hovercraft leader (87)
// with (84)/(86), hovercraft follower (88)/(89), angle-only leader (32) and
// follower (33) (section 2.5; r_ij is θ_ij, its reference a constant whose
// position holds θ_r). horizon and δ from rhc. An open-loop vehicle gets the
// follower's (without edges), which its node never solves.
ControllerConfig ControllerPreset(const std::string& model, Role role, const RhcSettings& rhc,
                                  const std::vector<FormationEdge>& edges,
                                  const std::vector<ObstacleConfig>& obstacles);

Scenario LoadScenario(const std::string& path);

}  // namespace drhc
