// Builds a vehicle's cost terms from its plain CostConfig and refreshes their
// per-solve data (references, neighbour predictions) from a StepContext.
// Leader (87) = tracking + desired angle + effort + obstacles; follower
// (57)/(88) = formation per neighbour + effort; any mix is allowed.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "common/cost/terms.h"
#include "common/rhc/reference.h"

namespace drhc {

struct ObstacleConfig {
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  double radius_m = 0.4;
  double weight = 1.0;  // P of (85)/(86)
};

struct FormationEdgeConfig {
  double r_ij_m = 0.1;
  double stage_weight = 1.0;     // P of (57), K of (88)
  double terminal_weight = 1.0;  // K of (57); 0 for (88), which has none
  // Beyond the thesis: the displacement form, p_i − p_j = d_ij (m, in the
  // camera's frame) in place of the distance ‖p_i − p_j‖ = r_ij (FormationTerm).
  std::optional<Eigen::Vector2d> offset_m = std::nullopt;
};

struct CostConfig {
  // Tracking (56)/(82): diagonal Q (stage) and R (terminal) over the state;
  // empty for none.
  Eigen::VectorXd tracking_q, tracking_r;
  // Desired angle (66) on θ: weights (stage, terminal) and the form used.
  DesiredAngleMode angle_mode = DesiredAngleMode::kLateral;
  double angle_weight = 0.0, angle_terminal_weight = 0.0;
  // Length scale of the lateral form (m): 1 m makes its residual the lateral
  // error itself, d·sin(θ_D − θ), weighted by the thesis's θ weight.
  double lateral_scale_m = 1.0;
  // Input effort C (82)/(88), diagonal over the inputs; empty for none.
  Eigen::VectorXd effort_c;
  // Beyond the thesis: input-rate weight (V⁻² s), see InputRateTerm; 0: off.
  double input_rate_weight = 0.0;
  std::vector<ObstacleConfig> obstacles;
  std::vector<FormationEdgeConfig> formation;  // one per neighbour, in order
  // (57)'s terminal term compares x_i(t + T) with the neighbour at t (false,
  // as written) or, beyond the thesis, with its prediction at t + T (true).
  // Against a moving neighbour the literal form pulls the end of the plan
  // back to where the neighbour is now.
  bool formation_terminal_at_end = false;
  // Beyond the thesis: FacingTerm's weight (1/m²); 0: off.
  double facing_weight = 0.0;
  // Beyond the thesis: tracking's position part measured round the
  // obstacles (PathTrackingTerm, with Q and R's x weight, which must equal
  // their y weight), and the leader's pull to face along that path
  // (PathFacingTerm, 1/m²; 0: off).
  bool path_around_obstacles = false;
  double path_facing_weight = 0.0;
  double path_margin_m = 0.1;  // the path keeps this far outside each obstacle's radius
  // Beyond the thesis: heading alignment with each neighbour's motion
  // (s/m², see HeadingAlignmentTerm); 0: off.
  double heading_weight = 0.0;
  // (88): the follower's window starts (i−1)σ into the horizon, in samples.
  int shift_stages = 0;
  // Beyond the thesis: separation from any other vehicle (SeparationTerm)
  // within separation_slots of the nearest; safety distance 0: off.
  double separation_m = 0.0;
  double separation_weight = 1e4;
  int separation_slots = 4;
  SeparationForm separation_form = SeparationForm::kHalfPlane;
  double separation_horizon_s = 0.2;  // the plan's first seconds it keeps apart over (0: all)
  // The seconds of a horizon_s plan the separation term acts over.
  double SeparationWindowS(double horizon_s) const {
    return separation_horizon_s > 0 ? separation_horizon_s : horizon_s;
  }
};

// What a controller needs to know at one step besides its own state.
struct StepContext {
  // Full-state reference x_D(t) at absolute time t (tracking and desired angle).
  std::function<ReferenceState(double)> reference;
  // Terminal reference; defaults to reference(t + T). The angle example (33)
  // uses the neighbour's state at t, as (57) does.
  std::optional<Eigen::VectorXd> terminal_reference;
  // Predicted neighbour positions in absolute time, one per formation edge.
  std::vector<std::function<Eigen::Vector2d(double)>> neighbours;
  // Per edge: false drops that edge's term (a LOST neighbour). Empty: all on.
  std::vector<bool> neighbour_active;
  // Other vehicles to keep apart from (the separation term's slots, nearest
  // first; fewer than its slots leaves the rest empty), predicted in
  // absolute time.
  std::vector<std::function<Eigen::Vector2d(double)>> others;
  // SeparationForm::kHalfPlane: this vehicle's own last plan (as it shared
  // it), in absolute time, and per slot of others whether this vehicle comes
  // before that one (the lower id, or the centralized controller's earlier
  // member): the side it takes where the two plans coincide. Without a last
  // plan the half-plane form keeps the whole distance.
  std::function<Eigen::Vector2d(double)> self_last_plan;
  std::vector<bool> others_first;
};

class CostTermSet {
 public:
  CostTermSet(const CostConfig& cfg, int num_states, int num_inputs, PositionIndex pos,
              int theta_index);

  // Refreshes every term for a horizon of N samples starting at t0.
  void Update(double t0_s, double dt_s, int num_stages, const StepContext& ctx);
  const std::vector<const CostTerm*>& terms() const { return views_; }
  // The formation terms off until the next Update (zero rows): the
  // centralized problem evaluates the edges itself, as pair terms.
  void SwitchOffFormation() {
    for (auto& f : formation_) f->set_active(false);
  }

 private:
  std::unique_ptr<TrackingTerm> tracking_;
  std::unique_ptr<DesiredAngleTerm> angle_;
  std::unique_ptr<InputEffortTerm> effort_;
  std::unique_ptr<InputRateTerm> rate_;
  std::vector<std::unique_ptr<ObstacleTerm>> obstacles_;
  std::vector<std::unique_ptr<FormationTerm>> formation_;
  std::vector<std::unique_ptr<HeadingAlignmentTerm>> heading_;  // one per edge, or none
  std::unique_ptr<FacingTerm> facing_;
  std::unique_ptr<PathTrackingTerm> path_;
  std::unique_ptr<PathFacingTerm> path_facing_;
  std::unique_ptr<SeparationTerm> separation_;
  std::vector<std::vector<Eigen::Vector2d>> others_;  // its slots' samples
  std::vector<Eigen::Vector2d> self_;  // kHalfPlane: own last plan's samples
  std::vector<const CostTerm*> views_;
  PositionIndex pos_;
  bool formation_terminal_at_end_;
  // Update's buffers, reused every step (the terms copy from them).
  std::vector<Eigen::VectorXd> ref_;
  Eigen::VectorXd terminal_;
  std::vector<Eigen::Vector2d> positions_, velocities_, at_end_, ref_positions_;
  std::vector<bool> active_edges_;
};

}  // namespace drhc
