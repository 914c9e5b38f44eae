// Cost terms of the local RHC problems, each a named block of weighted
// residuals; the cost is Σ residual², so a term with weight w contributes
// √(w·dt)·e per stage for an integral ∫ w e² dτ (rectangle rule over the N_i
// samples) and √w·e for a terminal w·e².
//
// A term sees one stage at a time: stage k = 1..N uses the predicted state
// x_k = x(t_k) and the input u_{k-1} applied just before it; the terminal
// stage sees x_N = x(t + T). Rows per stage are fixed (structure never
// changes during a run); a term that is inactive at some stage (the shifted
// follower form (88)) writes zero rows there.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "common/cost/path_around.h"

namespace drhc {

struct Stage {
  int k = 0;  // 1..N, or N for the terminal stage
  bool terminal = false;
  double t_s = 0.0;                         // absolute (global) time of x_k
  double dt_s = 0.0;                        // sample spacing
  const Eigen::VectorXd* x = nullptr;       // x_k
  const Eigen::VectorXd* u = nullptr;       // u_{k-1} (stage) / u_{N-1} (terminal)
  const Eigen::VectorXd* u_prev = nullptr;  // u_{k-2}; null at k = 1
  const Eigen::VectorXd* x0 = nullptr;      // the initial state of the horizon
};

class CostTerm {
 public:
  explicit CostTerm(std::string name) : name_(std::move(name)) {}
  virtual ~CostTerm() = default;
  const std::string& name() const { return name_; }

  virtual int stage_rows() const = 0;
  virtual int terminal_rows() const = 0;
  // Writes rows() residuals and their Jacobians w.r.t. x_k, u_{k-1} and
  // u_{k-2} (the last only for terms whose uses_previous_input() is true; it
  // arrives zeroed for them); r, dr_dx and dr_du arrive zeroed.
  virtual void Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r,
                        Eigen::Ref<Eigen::MatrixXd> dr_dx, Eigen::Ref<Eigen::MatrixXd> dr_du,
                        Eigen::Ref<Eigen::MatrixXd> dr_du_prev) const = 0;
  // Whether the residuals depend on u_{k-2} (dr_du_prev is used).
  virtual bool uses_previous_input() const { return false; }

 private:
  std::string name_;
};

// Positions of x and y inside a model's state vector.
struct PositionIndex {
  int x = 0;
  int y = 1;
};

// Tracking (56)/(82): ∫ ‖x − x_D‖²_Q dτ + ‖x(t+T) − x_D(t+T)‖²_R with diagonal
// Q and R. The reference per stage is set before each solve; it can also be a
// neighbour's predicted state (the angle example (33)).
class TrackingTerm : public CostTerm {
 public:
  TrackingTerm(std::string name, Eigen::VectorXd stage_weights, Eigen::VectorXd terminal_weights);
  // reference[k] for k = 0..N (index 0 unused); terminal_reference for x_N.
  void SetReference(const std::vector<Eigen::VectorXd>& reference,
                    const Eigen::VectorXd& terminal_reference);

  int stage_rows() const override { return static_cast<int>(stage_idx_.size()); }
  int terminal_rows() const override { return static_cast<int>(terminal_idx_.size()); }
  void Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::MatrixXd> dr_dx,
                Eigen::Ref<Eigen::MatrixXd> dr_du,
                Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const override;

 private:
  Eigen::VectorXd q_, r_;
  std::vector<int> stage_idx_, terminal_idx_;
  std::vector<Eigen::VectorXd> reference_;
  Eigen::VectorXd terminal_reference_;
};

// Beyond the thesis: tracking (87) with the distance measured round the
// obstacles (path_around.h), ∫ w L(p, p_D)² dτ + w_T L(p(t+T), p_D(t+T))²,
// equal to (87)'s position part wherever the reference is in sight. A 1 s
// horizon with (87)'s straight-line distance and the potential (85) is a local
// method: behind the obstacle the two balance and the leader stops. The
// residual is the 2-vector L·u, u = ∂L/∂p, so its gradient Jᵀr = L·∂L/∂p is
// exact; J = u uᵀ + (L/‖p − W‖)(I − u uᵀ), W the path's first waypoint (the
// identity, and r = p − p_D, in sight).
class PathTrackingTerm : public CostTerm {
 public:
  PathTrackingTerm(std::string name, PositionIndex pos, std::vector<Disk> obstacles,
                   double stage_weight, double terminal_weight);
  // Reference positions per stage k = 0..N, and the terminal one.
  void SetReference(const std::vector<Eigen::Vector2d>& reference,
                    const Eigen::Vector2d& terminal_reference);

  int stage_rows() const override { return stage_weight_ > 0 ? 2 : 0; }
  int terminal_rows() const override { return terminal_weight_ > 0 ? 2 : 0; }
  void Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::MatrixXd> dr_dx,
                Eigen::Ref<Eigen::MatrixXd> dr_du,
                Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const override;

 private:
  PositionIndex pos_;
  std::vector<Disk> obstacles_;
  double stage_weight_, terminal_weight_;
  std::vector<Eigen::Vector2d> reference_;
  Eigen::Vector2d terminal_reference_ = Eigen::Vector2d::Zero();
};

// Beyond the thesis: the leader's terminal pull to face along its path
// (PathTrackingTerm's first leg from the horizon's start p0 towards the
// terminal reference): √w·‖W − p0‖·sin((θ(t+T) − ψ)/2), ψ the direction of
// W − p0. The hovercraft's main fans only push forward and a half turn takes
// longer than the 1 s horizon, so a leader at rest facing away from its path
// otherwise sees no gain in any input and stays there (w in 1/m², as
// FacingTerm's).
class PathFacingTerm : public CostTerm {
 public:
  PathFacingTerm(std::string name, PositionIndex pos, int theta_index, std::vector<Disk> obstacles,
                 double weight);
  void SetTerminalReference(const Eigen::Vector2d& p) { terminal_reference_ = p; }

  int stage_rows() const override { return 0; }
  int terminal_rows() const override { return 1; }
  void Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::MatrixXd> dr_dx,
                Eigen::Ref<Eigen::MatrixXd> dr_du,
                Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const override;

 private:
  PositionIndex pos_;
  int theta_;
  std::vector<Disk> obstacles_;
  double weight_;
  Eigen::Vector2d terminal_reference_ = Eigen::Vector2d::Zero();
};

// How the desired angle θ_D of (66) enters the cost.
enum class DesiredAngleMode {
  // (66) literally: θ_D = atan2(y_D − y, x_D − x) on the predicted positions,
  // residual wrap(θ − θ_D). Singular where tracking is good (d → 0).
  kLiteral,
  // θ_D from the sampled position x(t) held over the horizon: smooth, but it
  // points the vehicle at where the reference was.
  kFrozen,
  // The default: the body-frame lateral error cos θ (y_D − y) − sin θ (x_D − x)
  // = d sin(θ_D − θ), divided by a length scale. Smooth everywhere.
  kLateral,
};

class DesiredAngleTerm : public CostTerm {
 public:
  DesiredAngleTerm(std::string name, DesiredAngleMode mode, double stage_weight,
                   double terminal_weight, PositionIndex pos, int theta_index,
                   double lateral_scale_m = 0.1);
  // Reference positions (x_D, y_D) per stage k = 0..N, and the terminal one.
  void SetReference(const std::vector<Eigen::Vector2d>& reference,
                    const Eigen::Vector2d& terminal_reference);

  int stage_rows() const override { return stage_weight_ > 0 ? 1 : 0; }
  int terminal_rows() const override { return terminal_weight_ > 0 ? 1 : 0; }
  void Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::MatrixXd> dr_dx,
                Eigen::Ref<Eigen::MatrixXd> dr_du,
                Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const override;

 private:
  DesiredAngleMode mode_;
  double stage_weight_, terminal_weight_;
  PositionIndex pos_;
  int theta_;
  double lateral_scale_m_;
  std::vector<Eigen::Vector2d> reference_;
  Eigen::Vector2d terminal_reference_;
};

// Input effort (82) ∫ ‖u‖²_C dτ with diagonal C; with first_stage > 1 it
// starts later in the horizon, as the σ-shifted follower form (88).
class InputEffortTerm : public CostTerm {
 public:
  InputEffortTerm(std::string name, Eigen::VectorXd weights, int first_stage = 1);
  int stage_rows() const override { return static_cast<int>(c_.size()); }
  int terminal_rows() const override { return 0; }
  void Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::MatrixXd> dr_dx,
                Eigen::Ref<Eigen::MatrixXd> dr_du,
                Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const override;
  void set_first_stage(int k) { first_stage_ = k; }

 private:
  Eigen::VectorXd c_;
  int first_stage_;
};

// Beyond the thesis: input rate ∫ w ‖du/dτ‖² dτ, as √(w dt)(u_{k-1} − u_{k-2})/dt
// inside the horizon. Without any input cost the inputs late in the horizon
// barely move the cost, the optimum goes bang-bang there, and Ipopt needs
// ~10 iterations per step; a rate cost keeps them smooth and, unlike effort
// (82), costs nothing for the constant inputs of a steady motion.
class InputRateTerm : public CostTerm {
 public:
  InputRateTerm(std::string name, Eigen::VectorXd weights);
  int stage_rows() const override { return static_cast<int>(w_.size()); }
  int terminal_rows() const override { return 0; }
  void Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::MatrixXd> dr_dx,
                Eigen::Ref<Eigen::MatrixXd> dr_du,
                Eigen::Ref<Eigen::MatrixXd> dr_du_prev) const override;
  bool uses_previous_input() const override { return true; }

 private:
  Eigen::VectorXd w_;
};

// Formation (57) with one neighbour j:
//   ∫ P (‖p_i − p_j‖ − r_ij)² dτ + K (‖p_i(t+T) − p_j(t)‖ − r_ij)²
// The terminal term compares with the neighbour's position at t, as (57) is
// written. ‖·‖ is smoothed as √(‖·‖² + ε²): (57)'s √ has no gradient at zero
// distance, exactly where (77)/(78) start three vehicles. The σ-shifted
// follower form (88) compares both trajectories at τ + (i−1)σ; over a finite
// horizon that is the same integrand starting (i−1)σ into the horizon
// (first_stage = 1 + round((i−1)σ/dt)), with the neighbour sampled by the
// caller at those times.
//
// Beyond the thesis: the displacement form (Oh, Park & Ahn, "A survey of
// multi-agent formation control", Automatica 53, 2015): with an offset d_ij
// the residual is the vector p_i − p_j − d_ij (two rows a sample) instead of
// ‖p_i − p_j‖ − r_ij. Distances alone leave a lattice free to fold (a vehicle
// with two neighbours meets both distances mirrored across their line, on top
// of a third vehicle); the offsets fix the shape, and each vehicle's cost is
// then convex in its positions. It needs every vehicle's positions in one
// frame, which the overhead camera gives.
class FormationTerm : public CostTerm {
 public:
  FormationTerm(std::string name, PositionIndex pos, double r_ij_m, double stage_weight,
                double terminal_weight, int first_stage = 1, double smoothing_m = 1e-3,
                std::optional<Eigen::Vector2d> offset_m = std::nullopt);
  // Neighbour positions at the stage times k = 0..N, and p_j(t) for the terminal.
  void SetNeighbour(const std::vector<Eigen::Vector2d>& positions,
                    const Eigen::Vector2d& terminal_position);

  int stage_rows() const override { return stage_weight_ > 0 ? rows() : 0; }
  int terminal_rows() const override { return terminal_weight_ > 0 ? rows() : 0; }
  void Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::MatrixXd> dr_dx,
                Eigen::Ref<Eigen::MatrixXd> dr_du,
                Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const override;
  void set_first_stage(int k) { first_stage_ = k; }
  // A LOST neighbour's term is switched off (zero rows: the structure stays).
  void set_active(bool active) { active_ = active; }

 private:
  int rows() const { return offset_ ? 2 : 1; }

  PositionIndex pos_;
  double r_ij_, stage_weight_, terminal_weight_;
  int first_stage_;
  double eps_;
  std::optional<Eigen::Vector2d> offset_;
  bool active_ = true;
  std::vector<Eigen::Vector2d> neighbour_;
  Eigen::Vector2d terminal_neighbour_;
};

// Beyond the thesis: heading alignment of a wheeled follower with the motion
// of neighbour j, ∫ w (h_i × ṗ_j)² dτ with h_i = (cos θ_i, sin θ_i), i.e.
// the residual √(w dt)·|ṗ_j| sin(ψ_j − θ_i) for the neighbour's direction of
// motion ψ_j (predicted velocities ṗ_j in m/s, so w is in s/m²). The
// distance-only cost (57) cannot tell driving forwards from backwards; a
// follower lagging behind a moving leader then sometimes turns round on the
// spot, and the gap opens by tens of cm while it does. This term is zero
// for both directions of travel and largest sideways, so it leaves the
// choice of direction to (57) but charges for switching it. At rest (ṗ_j = 0)
// it costs nothing.
class HeadingAlignmentTerm : public CostTerm {
 public:
  HeadingAlignmentTerm(std::string name, int theta_index, double weight, int first_stage = 1);
  // The neighbour's velocity at the stage times k = 0..N.
  void SetNeighbourVelocity(const std::vector<Eigen::Vector2d>& velocities);

  int stage_rows() const override { return 1; }
  int terminal_rows() const override { return 0; }
  void Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::MatrixXd> dr_dx,
                Eigen::Ref<Eigen::MatrixXd> dr_du,
                Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const override;
  void set_active(bool active) { active_ = active; }

 private:
  int theta_;
  double weight_;
  int first_stage_;
  bool active_ = true;
  std::vector<Eigen::Vector2d> velocity_;
};

// Beyond the thesis: a terminal term that turns a vehicle which can only push
// forwards (the hovercraft's main fans) towards where its formation error
// says to go. With the formation gradient g = Σ_j e_j (p0 − p_j)/‖p0 − p_j‖,
// e_j = ‖p0 − p_j‖ − r_ij, at the horizon's start position p0 against the
// neighbours' predicted positions at t + T, and ψ = atan2(−g), the residual
// is √w·‖g‖·sin((θ(t+T) − ψ)/2): zero facing −g, largest facing away, and
// zero once the formation holds. Without it a follower at rest facing away
// from its place stays there: a half turn takes longer than the 1 s horizon,
// so no input shows a gain within it (w in 1/m² of ‖g‖², like K).
class FacingTerm : public CostTerm {
 public:
  // One r_ij (m) per formation edge, in order.
  FacingTerm(std::string name, PositionIndex pos, int theta_index, double weight,
             std::vector<double> r_ij_m);
  // Per edge: the neighbour's predicted position at t + T, and whether its
  // term is on (false: a LOST neighbour).
  void SetNeighbours(const std::vector<Eigen::Vector2d>& positions,
                     const std::vector<bool>& active);

  int stage_rows() const override { return 0; }
  int terminal_rows() const override { return 1; }
  void Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::MatrixXd> dr_dx,
                Eigen::Ref<Eigen::MatrixXd> dr_du,
                Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const override;

 private:
  PositionIndex pos_;
  int theta_;
  double weight_;
  std::vector<Eigen::Vector2d> neighbour_;
  std::vector<double> r_ij_;
  std::vector<bool> active_;
};

// Beyond the thesis: separation from other vehicles, whoever they are (not
// only graph neighbours): for each of a fixed number of slots, each holding
// another vehicle's predicted positions q or nothing, a squared hinge that is
// zero while the two stay apart, so a formation at r_ij > d_act never feels
// it; with w large (1e4 m⁻² s⁻¹ by default) a plan through the safety
// distance costs more than any formation or tracking error it could save.
// Rows per stage: one per slot (fixed; an empty slot writes zeros). Two forms:
//  - kDistance: ∫ w max(0, d_act − ‖p − q‖_ε)² dτ, d_act = activation ×
//    safety. Each vehicle keeps the whole distance from the other's last
//    plan, so two that both dodge can swing into each other (docs/scale.md).
//  - kHalfPlane (buffered Voronoi cells along the plans; Zhou, Wang,
//    Bandyopadhyay & Schwager, "Fast, on-line collision avoidance for dynamic
//    vehicles using buffered Voronoi cells", RA-L 2017): at each stage the
//    plane halfway between this vehicle's own last plan p̄ and q, normal
//    n = (p̄ − q)/‖p̄ − q‖, and ∫ w max(0, d_act/2 − n·(p − (p̄ + q)/2))² dτ.
//    Each keeps half the distance on its own side of one plane the two share
//    (they hold the same two plans), so what both keep adds up to the whole
//    and neither has to dodge for the other. Linear in p: no swing of the
//    gradient as p moves. Coincident plans (a common start) take n = ±x̂,
//    the sign from the pair's order, so the two go opposite ways.
// Either form only over the first horizon_s of the plan (≤ 0: all of it):
// plans' ends are the least certain part, replanned nine more times before
// they come, and a lattice whose plan ends meet dodges conflicts that never
// happen (docs/scale.md).
enum class SeparationForm { kDistance, kHalfPlane };

class SeparationTerm : public CostTerm {
 public:
  SeparationTerm(std::string name, PositionIndex pos, int slots, double safety_m, double weight,
                 SeparationForm form = SeparationForm::kDistance, double horizon_s = 0.0,
                 double activation = 1.5, double smoothing_m = 1e-3);
  // Slot k: another vehicle's positions at the stage times 0..N, or an
  // empty vector for none.
  void SetOthers(const std::vector<std::vector<Eigen::Vector2d>>& others);
  // kHalfPlane: this vehicle's own last plan at the stage times 0..N (empty:
  // none, and the whole distance is kept), and per slot, from the first,
  // whether this vehicle comes before the other in the pair's order (the
  // side it takes when the two plans coincide; a slot not given: after).
  void SetSelf(const std::vector<Eigen::Vector2d>& self, const std::vector<bool>& first);
  int slots() const { return static_cast<int>(others_.size()); }
  SeparationForm form() const { return form_; }

  int stage_rows() const override { return slots(); }
  int terminal_rows() const override { return 0; }
  void Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::MatrixXd> dr_dx,
                Eigen::Ref<Eigen::MatrixXd> dr_du,
                Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const override;

 private:
  PositionIndex pos_;
  SeparationForm form_;
  double horizon_s_, activation_m_, weight_, eps_;
  std::vector<std::vector<Eigen::Vector2d>> others_;
  std::vector<Eigen::Vector2d> self_;
  std::vector<bool> first_;
};

// Obstacle potential (85): ∫ P (‖p − z_o‖ − R_o)⁻² dτ, as the residual
// √(P dt)·φ(d − R_o) with φ(s) = 1/s. (85) is symmetric about the boundary, so
// a path that tunnels through the obstacle would see a finite, even falling
// cost; below the clearance s₀ φ continues along its tangent instead
// (φ = 2/s₀ − s/s₀²), so the cost keeps growing all the way to the centre.
class ObstacleTerm : public CostTerm {
 public:
  ObstacleTerm(std::string name, PositionIndex pos, Eigen::Vector2d center, double radius_m,
               double weight, double barrier_switch_m = 0.05);
  int stage_rows() const override { return 1; }
  int terminal_rows() const override { return 0; }
  void Evaluate(const Stage& s, Eigen::Ref<Eigen::VectorXd> r, Eigen::Ref<Eigen::MatrixXd> dr_dx,
                Eigen::Ref<Eigen::MatrixXd> dr_du,
                Eigen::Ref<Eigen::MatrixXd> /*dr_du_prev*/) const override;

 private:
  PositionIndex pos_;
  Eigen::Vector2d center_;
  double radius_, weight_, s0_;
};

}  // namespace drhc
