// What a node knows of its neighbours: their latest StatePlan, and their
// predicted positions from it (NeighbourPrediction). FRESH while plans keep coming, STALE after
// 3 periods without one (the last plan keeps being used), LOST after 500 ms
// (its cost term is dropped; counted).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>

#include "common/rhc/plan.h"
#include "common/wire/messages.h"

namespace drhc {

enum class NeighbourState { kUnknown, kFresh, kStale, kLost };

inline const char* ToString(NeighbourState s) {
  constexpr const char* kNames[] = {"unknown", "fresh", "stale", "lost"};
  return kNames[static_cast<int>(s)];
}

// How a neighbour is predicted over the horizon from its last StatePlan:
//  - shared plan: the plan in global time, shifted by its age (read off at t;
//    before its start its first sample, after its end its last);
//  - constant velocity: its state moved on at the plan's initial velocity
//    (the first planned segment), ignoring the rest of the plan;
//  - σ shift, the thesis's (88): the plan read in global time by its own
//    stamp, as a shared plan; the follower's formation and effort terms
//    run over [t + (i−1)σ, t + T + (i−1)σ], its horizon extended by (i−1)σ
//    (common/config/scenario.cc).
enum class NeighbourPrediction { kSharedPlan, kConstantVelocity, kSigmaShift };

class NeighbourTable {
 public:
  NeighbourTable(double period_s, double lost_after_s = 0.5)
      : stale_us_(static_cast<std::int64_t>(3 * period_s * 1e6)),
        lost_us_(static_cast<std::int64_t>(lost_after_s * 1e6)) {}

  void OnStatePlan(const wire::StatePlan& p, std::int64_t now_us) {
    if (p.positions.empty() || p.plan_dt_us == 0) return;  // nothing to predict from
    const auto [it, first] = table_.try_emplace(p.vehicle);
    Entry& e = it->second;
    if (!first && p.state_time_us <= e.shared.state_time_us) return;  // older than ours
    Shared& s = e.shared;
    s.state_time_us = p.state_time_us;
    s.state = Eigen::Map<const Eigen::VectorXd>(p.state.data(),
                                                static_cast<Eigen::Index>(p.state.size()));
    Plan& path = s.path;
    path.start_time_s = p.plan_start_us * 1e-6;
    path.dt_s = p.plan_dt_us * 1e-6;
    path.states.resize(static_cast<Eigen::Index>(p.positions.size()), 2);
    for (std::size_t k = 0; k < p.positions.size(); ++k) {
      path.states.row(static_cast<Eigen::Index>(k)) << p.positions[k][0], p.positions[k][1];
    }
    const int nu = p.num_inputs;
    path.inputs.resize(nu ? static_cast<Eigen::Index>(p.inputs.size()) / nu : 0, nu);
    for (Eigen::Index k = 0; k < path.inputs.rows(); ++k) {
      for (int i = 0; i < nu; ++i) path.inputs(k, i) = p.inputs[k * nu + i];
    }
    e.received_us = now_us;
    e.counted_lost = false;
  }
  NeighbourState State(int id, std::int64_t now_us) {
    const auto it = table_.find(id);
    if (it == table_.end()) return NeighbourState::kUnknown;
    const std::int64_t age = now_us - it->second.received_us;
    if (age > lost_us_) {
      if (!it->second.counted_lost) ++lost_events_, it->second.counted_lost = true;
      return NeighbourState::kLost;
    }
    return age > stale_us_ ? NeighbourState::kStale : NeighbourState::kFresh;
  }
  // Predicted position at global time t_us (needs a plan).
  std::optional<Eigen::Vector2d> PositionAt(
      int id, std::int64_t t_us, NeighbourPrediction mode = NeighbourPrediction::kSharedPlan) const {
    const auto it = table_.find(id);
    if (it == table_.end()) return std::nullopt;
    const Plan& path = it->second.shared.path;
    const double t = t_us * 1e-6;
    switch (mode) {
      case NeighbourPrediction::kSharedPlan:
      case NeighbourPrediction::kSigmaShift: {
        // Past the plan's end (a plan as old as its age ends that much before
        // t + T; a STALE one much earlier) it goes on at its last velocity
        // rather than stopping there.
        return path.PositionAt(t, 0, 1);
      }
      case NeighbourPrediction::kConstantVelocity: {
        const Eigen::Vector2d p0 = path.states.row(0).transpose();
        if (path.states.rows() < 2) return p0;
        const Eigen::Vector2d v = (path.states.row(1).transpose() - p0) / path.dt_s;
        return Eigen::Vector2d(p0 + v * (t - path.start_time_s));
      }
    }
    return std::nullopt;
  }
  // The state time of id's last plan (global µs; its plan start), or nullopt.
  std::optional<std::int64_t> plan_time_us(int id) const {
    const auto it = table_.find(id);
    if (it == table_.end()) return std::nullopt;
    return it->second.shared.state_time_us;
  }
  // What id last shared, or nullptr if it was never heard.
  struct Shared {
    std::int64_t state_time_us = 0;  // global µs, its plan start
    Eigen::VectorXd state;           // its full state then, as sent
    // Its planned positions (x, y) in global time, and its planned inputs
    // (empty unless it shares them: fleet.mode neighbourhood).
    Plan path;
  };
  const Shared* Latest(int id) const {
    const auto it = table_.find(id);
    return it == table_.end() ? nullptr : &it->second.shared;
  }
  std::int64_t age_us(int id, std::int64_t now_us) const {
    const auto it = table_.find(id);
    return it == table_.end() ? -1 : now_us - it->second.received_us;
  }
  int lost_events() const { return lost_events_; }
  // Every vehicle a plan was heard from, neighbour or not.
  template <class F>
  void ForEachKnown(F&& f) const {
    for (const auto& entry : table_) f(entry.first);
  }

 private:
  struct Entry {
    Shared shared;
    std::int64_t received_us = 0;  // global µs
    bool counted_lost = false;
  };
  std::int64_t stale_us_, lost_us_;
  std::map<int, Entry> table_;
  int lost_events_ = 0;
};

}  // namespace drhc
