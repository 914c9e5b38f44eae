// What one node needs to know, built once by the scenario loader
// (common/config/scenario.h: NodeConfigOf): its vehicle (model, role,
// reference, neighbours, controller), the fleet's RHC settings, what lies
// between its commands and the motors, how its camera filter is tuned, and
// which nodes use its plan. The node application takes this, never the
// whole scenario.
#pragma once

#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "common/models/actuators.h"
#include "common/models/kind.h"
#include "common/node/neighbours.h"
#include "common/node/state_estimate.h"
#include "common/rhc/controller.h"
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
const char* ToString(Role r);

struct FormationEdge {
  int neighbour = 0;
  double r_ij_m = 0.1;
  double weight = 1.0;  // scales this edge's P and K (beyond the thesis: (61) weighs all alike)
  // `offset: [dx, dy]`: the displacement form p_i − p_j = d_ij (m, camera
  // frame; FormationTerm) instead of (57)'s distance; r_ij is then ‖d_ij‖.
  std::optional<Eigen::Vector2d> offset_m = std::nullopt;
};

struct FleetVehicle {
  int id = 0;
  int index = 1;                          // i of (88): 1-based position in fleet.vehicles
  ModelKind model = ModelKind::kWheeled;  // from plant_sim.vehicles
  Role role = Role::kLeader;
  std::optional<ReferenceSpec> reference;  // leaders
  std::vector<FormationEdge> neighbours;   // followers
  bool simulated = false;                  // mixed reality: exact state, inputs applied directly
  // `state_filter: kalman | offset_free | none`: the node's own state from
  // Kalman-filtered camera poses (CameraFilter, common/node/state_estimate.h),
  // the same with an input disturbance estimated and predicted with
  // (offset-free), or each measurement as it is (the thesis's finite
  // differences). Default: the model kind's (ModelFacts::default_filter).
  StateFilter state_filter = StateFilter::kNone;
  std::optional<InputSchedule> schedule;  // open_loop
  bool validation_run = false;            // open_loop: held out of identification (sysid)
  // The controller's (and state estimator's) model parameters where they
  // differ from the nominal ones: from `nominal_params: FILE`, a file
  // build/bin/sysid writes (identified_MODEL.yaml). Empty: nominal.
  ParamSet nominal_params;
  std::string nominal_params_file;
  // `actuator_model: fan_maps` (hovercraft): the controller plans in the
  // fans' effective volts (common/models/actuators.h), bounded at what they
  // give (1.6 V main, ±1.2 V tail), and the node commands the FM voltage of
  // the fans' nominal maps (Tables 4/5) that gives each. `linear` (the
  // default): (54) on the FM volts, as the thesis.
  bool fan_maps = false;
  ControllerConfig controller;
};

inline constexpr double kSigmaZetaEstimateS = 0.001;  // ζ of (81), stated estimate
inline constexpr double kSigmaPhiEstimateS = 0.005;   // φ of (81), stated estimate

struct RhcSettings {
  HorizonConfig horizon;  // T, N_c, N_i
  double period_s = 0.1;  // δ
  Actuation actuation = Actuation::kOnTheFly;
  // Beyond the thesis, on the fly: each plan starts this long after its step
  // (s; 0 is (16) as written), planned from the state predicted to then, so
  // a Command that is late by less than the lead (minus the solve) still
  // starts on time; the radio holds it until its start, as it holds a
  // retarded one. Retarded actuation (17) is the lead of a whole period.
  double command_lead_s = 0.0;
  NeighbourPrediction prediction = NeighbourPrediction::kSharedPlan;
  // σ = ζ + φ + T_SD (81) for sigma_shift: by default ζ ≈ 1 ms transmission
  // (Fig.101), φ ≈ 5 ms computation (Fig.102) and the camera's delay bound
  // (41), 60 ms unless the scenario's camera says otherwise.
  double sigma_s = kSigmaZetaEstimateS + kSigmaPhiEstimateS + 0.06;
  bool delay_compensation = true;
  // A closed-loop node whose latest measurement is older than this at a step
  // plans nothing: it commands neutral and shares no plan until frames
  // return (the camera's 40 ms frames with their ≤ 60 ms delay are ~0.1 s
  // old at most; 0.5 s rides out a few lost frames).
  double max_measurement_age_s = 0.5;
  // Beyond the thesis, for lossy links: each step's Command and StatePlans
  // go out a second time a quarter period after the first (new datagrams,
  // the same messages). The radio's T_cmd (2.5 δ) puts a vehicle to neutral
  // when two Commands in a row are lost: with 20 % independent loss one step
  // in 25, with the repeat one in 625 (a repeat half a period late would
  // come as T_cmd runs out); and a neighbour whose plan was lost gets it
  // before its next step. The radio plays a repeated Command, and a node
  // takes a repeated plan, only when the first copy never came, so on a
  // clean link it changes nothing but the traffic; off by default
  // (docs/faults.md).
  bool repeat_sends = false;
  // Beyond the average: a radio-driven vehicle's estimator plays its
  // Commands through the radio's frames as they fall on global time
  // (radio_bridge.frame_hz and frame_phase_s): each frame holds the sample at
  // its time, moves at most a frame's rate limit, and reaches the vehicle a
  // latency later. Off: a latency and half a frame late, ramped evenly.
  bool model_radio_frames = false;
  // Beyond the thesis, for lossy links: the last step's Command is sent
  // again when the vehicle's word on what it plays (a simulated vehicle's
  // truth; a radio's report with radio_bridge.report_played) shows it never
  // played, at each watchdog tick that finds it so, at most
  // kMaxResendsPerStep times a step: the vehicle's truth as the
  // acknowledgement. With the repeat, a vehicle went neutral when a step's
  // two copies and the next step's were all lost (T_cmd ran out); a resend
  // 10-30 ms after the evidence needs more losses in a row. Where no such
  // word comes it sends nothing; off by default (docs/faults.md).
  bool resend_unplayed = false;
  // Beyond the thesis: keep separation_m (centre to centre; 0: off) from
  // every other vehicle, not only graph neighbours (SeparationTerm). A node
  // then shares its plan with every vehicle (all-to-all) and keeps apart
  // from the separation_slots nearest of those whose latest plan comes
  // within separation_radius_m of it over the horizon.
  double separation_m = 0.0;
  double separation_radius_m = 1.0;
  double separation_weight = 1e4;
  int separation_slots = 4;
  // `separation_priority: fleet_order` (beyond the thesis): a vehicle keeps
  // apart only from the vehicles listed before it in fleet.vehicles, and
  // shares its plan only with those after it; the first yields to nobody.
  // The priority order of sequential DMPC (Richards & How, "Decentralized
  // model predictive control of cooperating UAVs", CDC 2004). `mutual` (the
  // default): everyone from everyone, and two vehicles that both dodge the
  // other's last plan can swing into each other (docs/scale.md).
  bool separation_in_fleet_order = false;
  // `separation_form`: `halfplane` (the default) keeps half the distance on
  // this vehicle's side of the plane halfway between its own last plan and
  // the other's (SeparationForm; buffered Voronoi cells along the plans);
  // `distance` keeps the whole distance from the other's last plan.
  SeparationForm separation_form = SeparationForm::kHalfPlane;
  // Over the plan's first separation_horizon_s only (0: the whole horizon).
  // The default, two periods, is what plays before two more replans; over
  // longer horizons a lattice dodges its plans' ends, which never come to
  // pass, and folds (docs/scale.md).
  double separation_horizon_s = 0.2;
  // Beyond the thesis: a reference governor on every leader (0: off, the
  // thesis's leader, which keeps no formation term). The leader's reference
  // runs at the rate 1 / (1 + E / leader_governor_m) of real time, E the mean
  // error |‖p_leader − p_j‖ − r_ij| of the edges its followers have to it
  // (from their shared states), so it waits for a formation that falls
  // behind and runs at full speed once it holds; its followers then share
  // their plans with it.
  double leader_governor_m = 0.0;
  // Beyond the thesis: a leader whose first step comes more than 0.5 s
  // after t = 0 (its controller restarted mid-run, or synced late), farther
  // than 0.1 m from its reference then, rejoins the
  // reference from where it stands, speeding up from rest over
  // rejoin_ramp_s (ReferenceRejoin), rather than chase a reference that ran
  // on while it stood (NodeCore::RejoinIfLate). 0: chase it.
  double rejoin_ramp_s = 2.0;
  // Beyond the thesis, fleet.mode neighbourhood only (0: off, the first
  // approach as written): each neighbour that is a follower also tracks its
  // last shared plan's positions with this weight (m⁻²) in the node's joint
  // problem (NeighbourhoodSolver), so that what the neighbour knows of
  // vehicles beyond this node's neighbourhood reaches its estimate.
  double neighbourhood_prior_weight = 0.0;
};

struct NodeConfig {
  FleetVehicle me;
  RhcSettings rhc;
  // The radio's latency and half a playout frame, at its rate limit, armed
  // by its K-th Command; none for a simulated vehicle (its inputs apply
  // directly, from the first). Both time out to neutral after T_cmd. T_cmd
  // is one for every channel, so it is also how long after its last Command
  // another vehicle whose node fell silent comes to rest: the separation
  // term holds such a vehicle where its last plan put it then.
  ActuatorLink actuator;
  CameraFilter filter;
  std::vector<int> plan_recipients;  // the vehicles whose cost uses this node's StatePlan
  // separation_in_fleet_order: the vehicles listed before this one (the
  // only ones it keeps apart from).
  std::vector<int> separation_ahead;
  // The edges other vehicles have to this one (their id and r_ij): what a
  // leader's governor measures.
  std::vector<FormationEdge> followers;
  // The scenario has a viewer: each step's StatePlan and NodeStatus go to it.
  bool to_viewer = false;
  // T_SD of (81): the camera's delay bound (0 for a simulated vehicle, whose
  // exact state arrives directly).
  double sensor_delay_bound_s = 0.0;
  // fleet.mode neighbourhood (the first approach (24)-(27)): each
  // neighbour's vehicle (model, reference, edges, controller) in
  // me.neighbours' order, for the joint problem the node solves; and this
  // node's StatePlans carry its planned inputs (for ε (25) at its
  // followers). Empty and false otherwise.
  std::vector<FleetVehicle> neighbourhood;
  bool share_inputs = false;
};

// The model a vehicle's controller and estimator use: nominal, with the
// parameters of its nominal_params file in their place.
template <class Model>
Model NominalModel(const FleetVehicle& v) {
  if constexpr (std::is_same_v<Model, WheeledModel>) {
    return WheeledModel(WithIdentified(WheeledParams{}, v.nominal_params));
  } else if constexpr (std::is_same_v<Model, HovercraftModel>) {
    HovercraftParams p = WithIdentified(HovercraftParams{}, v.nominal_params);
    if (v.fan_maps) {  // inputs in the fans' effective volts, to what they give
      p.main_max_v = Actuators::kMainStepV;
      p.tail_limit_v = Actuators::kTailStepV;
    }
    return HovercraftModel(p);
  } else {
    return Model();
  }
}

// Calls f(std::type_identity<M>{}) with the model M the node of a kind runs:
// wheeled and hovercraft their own; the angle-only hovercraft and the test
// stands the angle-only one (its [r θ] carries a rig's cross bar angle; a
// bench fan is not seen).
template <class F>
decltype(auto) VisitNodeModel(ModelKind kind, F&& f) {
  switch (kind) {
    case ModelKind::kWheeled:
      return f(std::type_identity<WheeledModel>{});
    case ModelKind::kHovercraft:
      return f(std::type_identity<HovercraftModel>{});
    case ModelKind::kAngle:
    case ModelKind::kMotor:
    case ModelKind::kFan:
      break;
  }
  return f(std::type_identity<AngleModel>{});
}

}  // namespace drhc
