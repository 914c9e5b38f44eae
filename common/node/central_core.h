// The centralized controller application, socket-free: one core for the
// whole fleet in place of one NodeCore per vehicle (scenario fleet.mode:
// centralized). It hears every vehicle's camera frames (or plant truth) and
// sends every vehicle's Command, from one joint solve per δ
// (common/rhc/centralized.h). Each vehicle keeps its NodeCore for what is the
// vehicle's own: its state estimate from its delayed frames, the Command it
// is sent, its node_ID.csv row and summary; only the solve is shared, so the
// logs and metrics of a centralized run read as a decentralized one's. No
// StatePlans are sent: nobody needs them. Every vehicle's row carries the
// joint solve's time, iterations and status.
#pragma once

#include <limits>
#include <memory>
#include <vector>

#include "common/node/node_core.h"
#include "common/rhc/centralized.h"

namespace drhc {

template <class Model>
class CentralCore {
 public:
  using State = typename Model::State;
  using SendTime = typename NodeCore<Model>::SendTime;

  // One NodeConfig per vehicle (NodeConfigOf), and each vehicle's log and
  // plan log (LOG_plan.csv; either may be null, plan_logs empty). Throws
  // std::invalid_argument if a vehicle cannot be in the joint problem (an
  // open-loop vehicle, the flat form, a neighbour outside it).
  CentralCore(const std::vector<NodeConfig>& vehicles, const std::vector<std::ostream*>& logs,
              const std::vector<std::ostream*>& plan_logs = {}) {
    std::vector<CentralizedMember<Model>> members;
    for (std::size_t m = 0; m < vehicles.size(); ++m) {
      const FleetVehicle& v = vehicles[m].me;
      if (v.schedule) {
        throw std::invalid_argument("centralized fleet: vehicle " + std::to_string(v.id) +
                                    " is open-loop (role open_loop has no place in a joint solve)");
      }
      // The vehicle's own node, without neighbours (the joint problem has
      // its edges) and without plan recipients (no StatePlans).
      NodeConfig own = vehicles[m];
      own.me.neighbours.clear();
      own.me.controller.cost.formation.clear();
      own.plan_recipients.clear();
      own.separation_ahead.clear();  // the joint plan has every vehicle: none to wait for
      nodes_.push_back(std::make_unique<NodeCore<Model>>(
          own, logs[m], nullptr, m < plan_logs.size() ? plan_logs[m] : nullptr));
      nodes_.back()->LogComputeTimeAsSolveTime();  // the joint step's time, as the fleet saw it
      CentralizedMember<Model> member{NominalModel<Model>(v), v.controller, {}, {},
                                      vehicles[m].rhc.separation_radius_m};
      if (nodes_.back()->has_reference()) {
        // The reference as the vehicle's node reads it (and logs it): with a
        // rejoin, from where the vehicle stood (NodeCore::RejoinIfLate).
        member.reference = [node = nodes_.back().get()](double t) { return node->ReferenceAt(t); };
      }
      for (const FormationEdge& e : v.neighbours) {
        int j = -1;
        for (std::size_t n = 0; n < vehicles.size(); ++n) {
          if (vehicles[n].me.id == e.neighbour) j = static_cast<int>(n);
        }
        if (j < 0) {
          throw std::invalid_argument("centralized fleet: vehicle " + std::to_string(v.id) +
                                      "'s neighbour " + std::to_string(e.neighbour) +
                                      " is not in the fleet");
        }
        member.neighbours.push_back(j);
      }
      members.push_back(std::move(member));
    }
    controller_ = std::make_unique<CentralizedController<Model>>(std::move(members));
    states_.resize(nodes_.size());
    results_.resize(nodes_.size());
  }

  int size() const { return static_cast<int>(nodes_.size()); }
  const NodeCore<Model>& node(int m) const { return *nodes_[m]; }
  NodeCore<Model>& node(int m) { return *nodes_[m]; }
  std::int64_t period_us() const { return nodes_.front()->period_us(); }

  // Any message: each vehicle's node takes its own frames and truth.
  void OnMessage(const Arrival& a) {
    for (auto& n : nodes_) n->OnMessage(a);
  }

  // Step t_s's joint problem solved ahead (CentralizedController::Prime),
  // once, before the core's first step, from the states the vehicles hold
  // now: for a driver to call while the vehicles wait, before the run starts
  // or when a restarted controller takes over (every vehicle neutral since
  // its commands stopped). A leader then rejoins its reference from where
  // it stands (NodeCore::RejoinIfLate) before the solve. False while a
  // vehicle has no state yet, or once it is done or the core has stepped.
  bool Prime(std::int64_t t_s) {
    if (primed_ || stepped_ || !GatherStates(t_s)) return false;
    primed_ = true;
    for (int m = 0; m < size(); ++m) nodes_[m]->RejoinIfLate(t_s, states_[m]);
    controller_->Prime(nodes_.front()->PlanStart(t_s) * 1e-6, states_);
    return true;
  }
  // Steps before t_s send nothing and are not logged: for a driver whose
  // prime ended after the steps it overran (the vehicles stay neutral).
  void SkipStepsBefore(std::int64_t t_s) { first_step_us_ = t_s; }
  // The prime's joint solve, or null before it.
  const SolveResult* primed_solve() const { return controller_->primed_solve(); }
  bool stepped() const { return stepped_; }

  // The joint step of t_s, started at started_us: every vehicle's Command,
  // sent when the joint solve ends (send_time of the joint result). Empty
  // until every vehicle has a state: the joint problem needs them all.
  Outbox Step(std::int64_t t_s, std::int64_t started_us, const SendTime& send_time) {
    if (t_s < first_step_us_ || !GatherStates(t_s)) return {};
    stepped_ = true;
    for (int m = 0; m < size(); ++m) nodes_[m]->RejoinIfLate(t_s, states_[m]);  // unless primed
    controller_->Step(nodes_.front()->PlanStart(t_s) * 1e-6, states_, &results_);
    const std::int64_t sent_us = send_time(results_.front());
    const auto at_sent = [sent_us](const StepResult&) { return sent_us; };
    Outbox box;
    for (int m = 0; m < size(); ++m) {
      const auto out = nodes_[m]->Step(
          t_s, started_us, at_sent,
          [this, m](double, const State&, StepResult* r) { *r = results_[m]; });
      if (!out) continue;
      for (Envelope& e : nodes_[m]->Route(*out)) box.push_back(std::move(e));
    }
    return box;
  }

 private:
  // Every vehicle's state at step t_s's plan start into states_; false
  // while one has none yet.
  bool GatherStates(std::int64_t t_s) {
    for (int m = 0; m < size(); ++m) {
      const auto x = nodes_[m]->PlanStartState(t_s);
      if (!x) return false;
      states_[m] = *x;
    }
    return true;
  }

  std::vector<std::unique_ptr<NodeCore<Model>>> nodes_;
  std::unique_ptr<CentralizedController<Model>> controller_;
  std::vector<State> states_;
  std::vector<StepResult> results_;
  bool primed_ = false;
  bool stepped_ = false;  // a joint step has run
  std::int64_t first_step_us_ = std::numeric_limits<std::int64_t>::min();
};

}  // namespace drhc
