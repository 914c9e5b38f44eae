// The thesis's first DRHC approach (24)-(27), fleet.mode neighbourhood: node
// i solves the joint problem of its neighbourhood {i} ∪ A_i, its own inputs
// u_{i,i} and estimates u_{j,i} of each neighbour's as variables, and
// applies only its own (Fig.8). The joint problem is the centralized one
// (common/rhc/centralized.h) restricted to the neighbourhood: every member's
// own terms (a leader's tracking of its reference, effort, …) with the
// weights its own node has, and every formation edge whose two ends are
// members; edges to vehicles outside it are dropped (node i hears only its
// neighbours). What the node needs of a neighbour is its current state
// x_j(t): its last StatePlan's state, predicted to t with the inputs it
// planned (the plan carries them in this mode).
//
// The mismatch (25), measured each step for the previous step's estimate
// against the neighbour's own plan over the same window [t, t + T]:
//   ε_ij = Σ_k δt (2‖p_{j,j}(τ_k) − p_{j,i}(τ_k)‖² + ‖u_{j,j}(τ_k) − u_{j,i}(τ_k)‖²)
// with p = 2, Q the identity on the planned positions (m; a plan shares
// positions, not the full state) and R the identity on the inputs (V). The
// check (27), as this project reads it (the thesis's is for regulation to
// the origin): ε_ij ≤ ‖e_i(t)‖² + ‖e_j(t)‖² + e_ij(t)² + ‖u_{i,i}(t)‖² +
// ‖u_{j,i}(t)‖², where e_i is a vehicle's position error from its reference
// (zero without one), e_ij the edge's formation error (|‖p_i − p_j‖ − r_ij|,
// or θ_i − θ_j + θ_ij for the angle example), all at the window's start.
//
// Beyond the thesis: the joint solve is Gauss-Newton whatever this node's
// hessian setting (see the constructor); a neighbour's learned input offset
// is not known, so only this vehicle's own part is offset-free.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <type_traits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/models/integrate.h"
#include "common/node/neighbours.h"
#include "common/node/node_config.h"
#include "common/rhc/centralized.h"
#include "common/rhc/reference.h"

namespace drhc {

// One ε_ij of (25) and the right-hand side of (27) it is checked against.
struct MismatchSample {
  int neighbour = 0;
  double epsilon = 0.0, bound = 0.0;
  double epsilon_positions = 0.0;  // ε's state part, ∫ 2‖p_{j,j} − p_{j,i}‖² (m² s)
  bool held() const { return epsilon <= bound; }
};

template <class Model>
class NeighbourhoodSolver {
 public:
  using State = typename Model::State;
  using Input = typename Model::Input;
  static constexpr PositionIndex kPos = ModelLayout<Model>::kPos;

  // me and its neighbours (NodeConfig::neighbourhood, in me.neighbours'
  // order). Throws std::invalid_argument if they cannot share a joint
  // problem (LoadScenario refuses those scenarios first).
  // prior_weight > 0 (beyond the thesis; RhcSettings::neighbourhood_prior_weight):
  // each neighbour without a reference of its own (a follower) also tracks
  // its last shared plan's positions with this weight (m⁻², stage and
  // terminal), so that its estimate carries what its plan knows of vehicles
  // beyond this neighbourhood.
  NeighbourhoodSolver(const FleetVehicle& me, const std::vector<FleetVehicle>& neighbours,
                      double prior_weight = 0.0)
      : prior_weight_(prior_weight) {
    if (neighbours.size() != me.neighbours.size()) {
      throw std::invalid_argument("neighbourhood of vehicle " + std::to_string(me.id) + ": " +
                                  std::to_string(neighbours.size()) + " vehicles for " +
                                  std::to_string(me.neighbours.size()) + " neighbours");
    }
    ids_.push_back(me.id);
    for (const FleetVehicle& v : neighbours) ids_.push_back(v.id);
    std::vector<CentralizedMember<Model>> members;
    members.push_back(Member(me, false));
    for (const FleetVehicle& v : neighbours) members.push_back(Member(v, true));
    // The joint solve takes this node's solver settings (member 0's) but
    // always Gauss-Newton's Hessian: one from gradient differences costs a
    // gradient per variable of the whole neighbourhood (24 for three
    // wheeled members: 6 ms an iteration in a node process, against
    // 0.4-0.7 ms).
    members[0].controller.solver.hessian = HessianMode::kGaussNewton;
    controller_ = std::make_unique<CentralizedController<Model>>(std::move(members));
    states_.assign(ids_.size(), State::Zero());
    heard_.assign(ids_.size(), 1);  // the problem starts with every edge on
    bounds_.assign(ids_.size(), 0.0);
  }

  // The step at t_plan_s from this vehicle's state x: each neighbour's state
  // from the table (active[k]: neighbour k is FRESH or STALE; a neighbour not
  // heard has its edges switched off), the joint solve, this vehicle's
  // result into *out. The ε of the previous step's estimates are appended to
  // *mismatch (not null).
  void Step(double t_plan_s, const State& x, const NeighbourTable& table,
            const std::vector<bool>& active, StepResult* out,
            std::vector<MismatchSample>* mismatch) {
    states_[0] = x;
    table_ = &table;
    for (std::size_t m = 1; m < ids_.size(); ++m) {
      const NeighbourTable::Shared* s = table.Latest(ids_[m]);
      const bool heard = m - 1 < active.size() && active[m - 1] && s &&
                         s->state.size() == Model::kNx;
      if (heard) {
        MeasureMismatch(static_cast<int>(m), *s, mismatch);
        states_[m] = PredictedState(m, *s, t_plan_s);
      } else if (!estimate(static_cast<int>(m)).empty()) {  // our own estimate of it, as a guess
        states_[m] = estimate(static_cast<int>(m)).StateAt(t_plan_s);
      }
      if (heard_[m] != heard) controller_->SetEdgesOf(static_cast<int>(m), heard);
      heard_[m] = heard;
    }
    controller_->Step(t_plan_s, states_, &results_);
    *out = results_[0];
    // (27)'s right side at the start of each new estimate x_{j,i}, u_{j,i}.
    for (std::size_t m = 1; m < ids_.size(); ++m) {
      bounds_[m] = heard_[m] ? Bound(static_cast<int>(m)) : 0.0;
    }
  }

  // This vehicle's learned input disturbance (offset-free control), as its
  // own controller would take it; the neighbours' are not known.
  void set_input_offset(const Input& d) { controller_->SetInputOffset(0, d); }

  int size() const { return static_cast<int>(ids_.size()); }
  // The last step's estimate of member m's plan (m ≥ 1: a neighbour;
  // empty before the first step).
  const Plan& estimate(int m) const {
    static const Plan kNone;
    return m < static_cast<int>(results_.size()) ? results_[m].plan : kNone;
  }

 private:
  // A member of the joint problem: the vehicle's own controller, with only
  // the edges between members (and, for the angle example, (33)'s tracking
  // of the neighbour's angle as an edge).
  CentralizedMember<Model> Member(const FleetVehicle& v, bool neighbour) {
    CentralizedMember<Model> m{NominalModel<Model>(v), v.controller, {}, {}, 1.0};
    const bool prior = neighbour && !v.reference && prior_weight_ > 0 &&
                       !std::is_same_v<Model, AngleModel>;
    if (prior) {  // its shared plan's positions as its reference (its own node's view of it)
      const int index = MemberOf(v.id);
      m.reference = PositionStateReference(
          [this, id = v.id, index](double t) -> Eigen::Vector2d {  // only ever within Step
            if (const auto p = table_->PositionAt(id, std::llround(t * 1e6))) return *p;
            return Eigen::Vector2d(states_[index][kPos.x], states_[index][kPos.y]);
          },
          Model::kNx, kPos.x, kPos.y);
      Eigen::VectorXd q = Eigen::VectorXd::Zero(Model::kNx);
      q[kPos.x] = q[kPos.y] = prior_weight_;
      m.controller.cost.tracking_q = q;
      m.controller.cost.tracking_r = q;
      references_.push_back({});  // (27) measures no reference error for it
    } else if (v.reference) {
      m.reference = PositionStateReference(MakeReference(*v.reference), Model::kNx, kPos.x, kPos.y);
      references_.push_back(m.reference);
    } else {
      references_.push_back({});
    }
    CostConfig& cost = m.controller.cost;
    std::vector<FormationEdgeConfig> kept;
    const bool angle = std::is_same_v<Model, AngleModel>;
    for (std::size_t e = 0; e < v.neighbours.size(); ++e) {
      const int j = MemberOf(v.neighbours[e].neighbour);
      if (j < 0) continue;
      if (angle) {  // (33): θ_i tracks θ_j − θ_ij with (32)'s weights
        const double w = v.neighbours[e].weight;
        kept.push_back({v.neighbours[e].r_ij_m, w * cost.tracking_q[kPos.x],
                        w * cost.tracking_r[kPos.x]});
      } else {
        kept.push_back(cost.formation.at(e));
      }
      m.neighbours.push_back(j);
    }
    if (angle && !v.reference) {
      cost.tracking_q.resize(0);
      cost.tracking_r.resize(0);
      cost.formation_terminal_at_end = true;  // as the node's reference: θ_j at t + T
    }
    cost.formation = std::move(kept);
    return m;
  }

  int MemberOf(int id) const {
    for (std::size_t m = 0; m < ids_.size(); ++m) {
      if (ids_[m] == id) return static_cast<int>(m);
    }
    return -1;
  }

  // A neighbour's state at t: its shared state, moved on from its stamp with
  // the inputs it planned (held past their end; none shared: held still).
  State PredictedState(std::size_t m, const NeighbourTable::Shared& s, double t) const {
    const Model& model = NominalModelOf(m);
    State xs = Eigen::Map<const State>(s.state.data());
    const Plan& p = s.path;
    double at = s.state_time_us * 1e-6;
    if (p.inputs.cols() != Model::kNu || p.inputs.rows() == 0 || p.dt_s <= 0) return xs;
    while (at < t - 1e-9) {
      const double h = std::min(p.dt_s, t - at);
      const Input u = p.InputAt(at + 0.5 * h);
      xs = Rk4Step(model, xs, u, h);
      at += h;
    }
    return xs;
  }

  const Model& NominalModelOf(std::size_t m) const { return controller_->model(static_cast<int>(m)); }

  // ε_{i,j} (25) of member m's last estimate against its own plan s, when
  // that plan starts where the estimate does.
  void MeasureMismatch(int m, const NeighbourTable::Shared& s,
                       std::vector<MismatchSample>* out) const {
    const Plan& est = estimate(m);
    const Plan& own = s.path;
    if (est.empty() || own.inputs.cols() != Model::kNu ||
        std::abs(own.start_time_s - est.start_time_s) > 1e-6) {
      return;
    }
    const Eigen::Index n = std::min({est.inputs.rows(), own.inputs.rows(), own.states.rows()});
    double positions = 0.0, inputs = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) {
      positions += est.dt_s * 2.0 *
                   PositionError2(own.states(k, 0), own.states(k, 1), est.states(k, kPos.x),
                                  est.states(k, kPos.y));
      inputs += est.dt_s * (own.inputs.row(k) - est.inputs.row(k)).squaredNorm();
    }
    out->push_back({ids_[m], positions + inputs, bounds_[m], positions});
  }

  // ‖a − b‖² of two positions (the angle model's "position" is (θ, θ): once).
  static double PositionError2(double ax, double ay, double bx, double by) {
    if constexpr (kPos.x == kPos.y) return (ax - bx) * (ax - bx);
    return (ax - bx) * (ax - bx) + (ay - by) * (ay - by);
  }

  // (27)'s right side for member m's new estimate, at its start: the
  // errors from the references, the edges' from this vehicle to m, and both
  // first inputs.
  double Bound(int m) const {
    const double t = results_[0].plan.start_time_s;
    const auto own_error = [&](int v) {
      if (!references_[v]) return 0.0;
      const Eigen::VectorXd ref = references_[v](t);
      return PositionError2(states_[v][kPos.x], states_[v][kPos.y], ref[kPos.x], ref[kPos.y]);
    };
    double pair = 0.0;
    const JointRhcProblem& joint = controller_->problem();
    for (int k = 0; k < joint.num_edges(); ++k) {
      const JointEdge& e = joint.edge(k);
      if (e.i != 0 || e.j != m) continue;
      const double d = JointRhcProblem::EdgeError(e, states_[0], states_[m], kPos, 0.0);
      pair += d * d;
    }
    const double u_own = results_[0].plan.inputs.row(0).squaredNorm();
    const double u_est = results_[m].plan.inputs.row(0).squaredNorm();
    return own_error(0) + own_error(m) + pair + u_own + u_est;
  }

  double prior_weight_ = 0.0;
  const NeighbourTable* table_ = nullptr;  // the current step's (the priors read it)
  std::vector<int> ids_;  // member m's vehicle id; 0 is this node's
  std::vector<std::function<ReferenceState(double)>> references_;  // per member, empty for none
  std::unique_ptr<CentralizedController<Model>> controller_;
  std::vector<State> states_;
  std::vector<char> heard_;  // per member: its edges are on
  // The last joint step's results: this vehicle's, and the estimates
  // x_{j,i}, u_{j,i} of its neighbours (read before the next step replaces them).
  std::vector<StepResult> results_;
  std::vector<double> bounds_;  // (27)'s right side for each estimate
};

}  // namespace drhc
