// The centralized receding-horizon controller of a fleet (the baseline of
// every DRHC comparison): one solve of the joint problem (joint_problem.h)
// over every vehicle's inputs each δ, with the same terms, weights and
// horizon each vehicle's own controller has. Step(t_s, states) -> one plan
// per vehicle. Like RhcController it never reads a clock or a socket.
//
// A formation edge is a pair term on both vehicles' predicted trajectories,
// so nothing is exchanged and nothing is predicted for a neighbour. The two
// terms that read a neighbour's motion as data rather than as a variable
// (the heading alignment's velocity, the hovercraft's facing term) read it
// from the fleet's previous joint plan, as a decentralized node reads its
// neighbour's shared plan; so does the separation term (cost.separation_m),
// against the nearest others of that plan. Warm start: the previous joint solution shifted by
// δ, member by member. An unusable solve keeps every vehicle's previous plan;
// failures_before_neutral of them in a row (member 0's setting) put every
// vehicle to neutral.
#pragma once

#include <algorithm>
#include <functional>
#include <limits>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/rhc/controller.h"
#include "common/rhc/joint_problem.h"

namespace drhc {

template <class Model>
struct CentralizedMember {
  Model nominal;
  ControllerConfig controller;  // its horizon and cost; the joint solve takes member 0's solver
  std::function<ReferenceState(double)> reference;  // empty for none (a follower)
  std::vector<int> neighbours;  // member index of each formation edge, in cost.formation's order
  // With cost.separation_m > 0: the others whose last joint plan comes this
  // close over the horizon are kept apart from (the nearest
  // cost.separation_slots of them).
  double separation_radius_m = 1.0;
};

template <class Model>
class CentralizedController {
 public:
  using State = typename Model::State;
  using Param = ShootingParameterization<Model>;
  static constexpr PositionIndex kPos = ModelLayout<Model>::kPos;

  explicit CentralizedController(std::vector<CentralizedMember<Model>> members) {
    if (members.empty()) throw std::invalid_argument("centralized controller: no vehicles");
    std::vector<const RhcProblem*> problems;
    std::vector<JointEdge> edges;
    for (std::size_t m = 0; m < members.size(); ++m) {
      slots_.push_back(std::make_unique<Slot>(std::move(members[m])));
      problems.push_back(&slots_.back()->problem);
    }
    for (std::size_t m = 0; m < slots_.size(); ++m) {
      Slot& s = *slots_[m];
      const CostConfig& cost = s.member.controller.cost;
      if (s.member.neighbours.size() != cost.formation.size()) {
        throw std::invalid_argument("centralized controller: vehicle " + std::to_string(m) +
                                    " has " + std::to_string(cost.formation.size()) +
                                    " formation edges and " +
                                    std::to_string(s.member.neighbours.size()) + " neighbours");
      }
      for (std::size_t e = 0; e < cost.formation.size(); ++e) {
        const int j = s.member.neighbours[e];
        if (j < 0 || j >= static_cast<int>(slots_.size()) || j == static_cast<int>(m)) {
          throw std::invalid_argument("centralized controller: vehicle " + std::to_string(m) +
                                      "'s neighbour " + std::to_string(j) + " is not in the fleet");
        }
        const FormationEdgeConfig& f = cost.formation[e];
        // The angle model's edges are (33)'s angle differences.
        edges.push_back({static_cast<int>(m), j, f.r_ij_m, f.stage_weight, f.terminal_weight,
                         1 + cost.shift_stages, cost.formation_terminal_at_end,
                         std::is_same_v<Model, AngleModel>, f.offset_m});
        // The data-only terms' view of the neighbour: its last joint plan,
        // or where it is now before the first plan.
        const Slot* n = slots_[j].get();
        s.ctx.neighbours.push_back([n](double t) -> Eigen::Vector2d {
          if (n->last_plan.empty()) return Eigen::Vector2d(n->x[kPos.x], n->x[kPos.y]);
          const Eigen::VectorXd x = n->last_plan.StateAt(t);
          return Eigen::Vector2d(x[kPos.x], x[kPos.y]);
        });
      }
      s.ctx.reference = s.member.reference;
    }
    problem_ = std::make_unique<JointRhcProblem>(std::move(problems), std::move(edges), kPos);
    const ControllerConfig& c0 = slots_.front()->member.controller;
    solver_ = std::make_unique<Solver>(c0.solver);
    failures_before_neutral_ = c0.failures_before_neutral;
  }
  // The problem and the contexts point into this object.
  CentralizedController(const CentralizedController&) = delete;
  CentralizedController& operator=(const CentralizedController&) = delete;

  int size() const { return static_cast<int>(slots_.size()); }
  const JointRhcProblem& problem() const { return *problem_; }
  // Member m's nominal model (the one its part of the joint problem predicts with).
  const Model& model(int m) const { return slots_[m]->param.model(); }
  // Member m's learned input disturbance d (offset-free control): its part
  // of the horizon is predicted with f(x, u + d), for models that take one.
  template <class Input>
  void SetInputOffset(int m, const Input& d) {
    if constexpr (requires(Model mod, Param p) {
                    mod.set_input_offset(d);
                    p.set_model(mod);
                  }) {
      Model mod = slots_[m]->param.model();
      mod.set_input_offset(d);
      slots_[m]->param.set_model(mod);
    }
  }
  // Every edge of member m on or off (off: a vehicle nobody hears; its own
  // terms stay, decoupled from the rest).
  void SetEdgesOf(int m, bool on) {
    for (int k = 0; k < problem_->num_edges(); ++k) {
      const JointEdge& e = problem_->edge(k);
      if (e.i == m || e.j == m) problem_->set_edge_active(k, on);
    }
  }

  // The joint problem of a step at t_s solved ahead, from the states the
  // vehicles hold while they wait for it (before the run starts, when they
  // are at rest under neutral): its solution becomes the warm start of that
  // step, and its plans the data-only terms' view of the fleet. The first
  // joint solve from a cold start takes many iterations (217 ms at 48
  // vehicles, over two periods); solved ahead, the step itself re-solves from
  // there. Nothing is sent and no failure is counted (an unusable prime
  // leaves no plan, as an unusable first step does). No step waits for it,
  // so it runs with kPrimeBudgetS in place of the solver's time budget
  // (the iteration limit still holds). True if it was usable.
  static constexpr double kPrimeBudgetS = 1.0;
  bool Prime(double t_s, const std::vector<State>& x) {
    const double budget = solver_->options().time_budget_s;
    if (budget > 0.0) solver_->set_time_budget_s(std::max(budget, kPrimeBudgetS));
    Step(t_s, x, &primed_);
    if (budget > 0.0) solver_->set_time_budget_s(budget);
    consecutive_failures_ = 0;
    return IsUsable(primed_.front().solve.status);
  }
  // The last Prime's joint solve (status, iterations, wall time), or null.
  const SolveResult* primed_solve() const {
    return primed_.empty() ? nullptr : &primed_.front().solve;
  }

  // One joint step from the vehicles' states at t_s (in member order) into
  // out (one StepResult per vehicle; each carries the joint solve's status,
  // iterations, wall time and cost).
  void Step(double t_s, const std::vector<State>& x, std::vector<StepResult>* out) {
    if (static_cast<int>(x.size()) != size()) {
      throw std::invalid_argument("centralized controller: " + std::to_string(x.size()) +
                                  " states for " + std::to_string(size()) + " vehicles");
    }
    out->resize(slots_.size());
    for (std::size_t m = 0; m < slots_.size(); ++m) {
      slots_[m]->x = x[m];
      slots_[m]->param.set_initial_state(x[m], t_s);
    }
    for (int m = 0; m < size(); ++m) {
      if (slots_[m]->member.controller.cost.separation_m > 0) ChooseOthers(m, t_s);
    }
    for (auto& s : slots_) {
      const HorizonConfig& h = s->member.controller.horizon;
      s->costs.Update(t_s, h.horizon_s / h.interpolation_points, h.interpolation_points, s->ctx);
      s->costs.SwitchOffFormation();
    }
    WarmStart& start = start_;
    start.p.resize(problem_->num_variables());
    if (last_ws_.p.size() == start.p.size()) {
      for (int m = 0; m < size(); ++m) {
        Slot& s = *slots_[m];
        s.param.Shift(last_ws_.p.segment(problem_->offset(m), problem_->size(m)),
                      t_s - last_start_s_, &s.shifted);
        s.param.ClampToBounds(&s.shifted);
        start.p.segment(problem_->offset(m), problem_->size(m)) = s.shifted;
      }
      start.z_lower = last_ws_.z_lower;
      start.z_upper = last_ws_.z_upper;
      start.lambda = last_ws_.lambda;
      start.cold = false;
    } else {
      Eigen::VectorXd lo, hi;
      problem_->VariableBounds(&lo, &hi);
      start.p = Eigen::VectorXd::Zero(start.p.size()).cwiseMax(lo).cwiseMin(hi);
      start.z_lower.resize(0);
      start.z_upper.resize(0);
      start.lambda.resize(0);
      start.cold = true;  // a guess: dense_lm starts its damping afresh, stops tighter
    }
    solver_->Solve(*problem_, start, &solve_);
    // A solve cut short whose last iterate costs less than its start (the
    // previous joint plan shifted, or the cold guess of zero inputs) is
    // applied, as RhcController does.
    const bool usable = IsUsable(solve_.status) ||
                        DescendedFromStart(*problem_, start.p, solve_, &start_residuals_);
    if (usable) {
      consecutive_failures_ = 0;
      last_ws_ = solve_.solution;
      last_start_s_ = t_s;
    } else {
      ++consecutive_failures_;
    }
    const bool neutral =
        !usable && (consecutive_failures_ >= failures_before_neutral_ || slots_[0]->last_plan.empty());
    if (neutral) last_ws_ = {};  // re-start cold once it recovers
    for (int m = 0; m < size(); ++m) {
      Slot& s = *slots_[m];
      StepResult& r = (*out)[m];
      r.solve.status = solve_.status;
      r.solve.iterations = solve_.iterations;
      r.solve.solve_time_s = solve_.solve_time_s;
      r.solve.cost = solve_.cost;
      r.fallback = !usable && !neutral;
      r.neutral = neutral;
      if (usable) {
        MakePlan(s, solve_.solution.p.segment(problem_->offset(m), problem_->size(m)), &r.plan);
        s.last_plan = r.plan;
      } else if (neutral) {
        r.plan = NeutralPlan(s, t_s);
        s.last_plan = {};
      } else {
        r.plan = s.last_plan;
      }
    }
  }

 private:
  struct Slot {
    explicit Slot(CentralizedMember<Model> m)
        : member(std::move(m)),
          param(member.nominal, member.controller.horizon),
          costs(member.controller.cost, Model::kNx, Model::kNu, kPos, ModelLayout<Model>::kTheta),
          problem(&param, costs.terms()),
          x(State::Zero()) {}
    CentralizedMember<Model> member;
    Param param;
    CostTermSet costs;
    RhcProblem problem;  // the vehicle's own terms; its edges are the joint problem's
    StepContext ctx;
    State x;  // at the current step's start
    Plan last_plan;
    Eigen::VectorXd shifted;  // warm-start buffer
    TrajectorySamples samples;
  };

  // Where member n is at t: its last joint plan, or where it is now.
  static Eigen::Vector2d PositionOf(const Slot& n, double t) {
    if (n.last_plan.empty()) return Eigen::Vector2d(n.x[kPos.x], n.x[kPos.y]);
    const Eigen::VectorXd x = n.last_plan.StateAt(t);
    return Eigen::Vector2d(x[kPos.x], x[kPos.y]);
  }

  // Member m's separation slots this step, as a node chooses them (the
  // closest the two last plans come over the term's window), from the
  // fleet's last joint plan: data, not variables (a pair term per pair
  // within reach would change the problem's structure every step).
  void ChooseOthers(int m, double t_s) {
    Slot& s = *slots_[m];
    const ControllerConfig& c = s.member.controller;
    const double window = c.cost.SeparationWindowS(c.horizon.horizon_s);
    std::vector<std::pair<double, int>>& near = near_;  // (distance, member), reused
    near.clear();
    for (int j = 0; j < size(); ++j) {
      if (j == m) continue;
      double closest = std::numeric_limits<double>::infinity();
      for (int k = 0; k <= 10; ++k) {
        const double t = t_s + k * window / 10;
        closest = std::min(closest, (PositionOf(*slots_[j], t) - PositionOf(s, t)).norm());
      }
      if (closest <= s.member.separation_radius_m) near.push_back({closest, j});
    }
    std::sort(near.begin(), near.end());
    s.ctx.others.clear();
    s.ctx.others_first.clear();
    for (std::size_t k = 0;
         k < near.size() && static_cast<int>(k) < s.member.controller.cost.separation_slots; ++k) {
      const Slot* n = slots_[near[k].second].get();
      s.ctx.others.push_back([n](double t) { return PositionOf(*n, t); });
      s.ctx.others_first.push_back(m < near[k].second);
    }
    const Slot* self = &s;  // the half-planes' own side: its own last joint plan
    s.ctx.self_last_plan = [self](double t) { return PositionOf(*self, t); };
  }

  static void MakePlan(Slot& s, const Eigen::VectorXd& p, Plan* out) {
    s.param.Evaluate(p, false, &s.samples);
    PlanOfSamples(s.param.model(), s.samples, out);
  }

  static Plan NeutralPlan(const Slot& s, double t_s) {
    const HorizonConfig& h = s.member.controller.horizon;
    return NeutralPlanOf(s.param.model(), t_s, s.x, h.horizon_s / h.interpolation_points,
                         h.interpolation_points);
  }

  std::vector<std::unique_ptr<Slot>> slots_;
  std::vector<std::pair<double, int>> near_;  // ChooseOthers' candidates, reused every step
  std::unique_ptr<JointRhcProblem> problem_;
  std::unique_ptr<Solver> solver_;
  Eigen::VectorXd start_residuals_;  // DescendedFromStart's buffer
  WarmStart last_ws_, start_;
  SolveResult solve_;
  std::vector<StepResult> primed_;  // Prime's plans, not sent
  double last_start_s_ = 0.0;
  int consecutive_failures_ = 0, failures_before_neutral_ = 3;
};

}  // namespace drhc
