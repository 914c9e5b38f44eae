// What a node knows of its neighbours: their latest StatePlan, and their
// predicted positions from it (NeighbourPrediction). FRESH while plans keep coming, STALE after
// 3 periods without one (the last plan keeps being used), LOST after 500 ms
// (its cost term is dropped; counted).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>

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
//  - σ shift, the thesis's (88) without synchronized stamps: the plan taken to
//    start σ before it arrived, whatever its stamp says (the controller also
//    evaluates the formation term (i−1)σ into its horizon).
enum class NeighbourPrediction { kSharedPlan, kConstantVelocity, kSigmaShift };

class NeighbourTable {
 public:
  NeighbourTable(double period_s, double lost_after_s = 0.5)
      : stale_us_(static_cast<std::int64_t>(3 * period_s * 1e6)),
        lost_us_(static_cast<std::int64_t>(lost_after_s * 1e6)) {}

  void OnStatePlan(const wire::StatePlan& p, std::int64_t now_us) {
    Entry& e = table_[p.vehicle];
    if (e.plan && p.state_time_us <= e.plan->state_time_us) return;  // older than what we have
    e.plan = p;
    e.received_us = now_us;
    e.counted_lost = false;
  }
  NeighbourState State(int id, std::int64_t now_us) {
    const auto it = table_.find(id);
    if (it == table_.end() || !it->second.plan) return NeighbourState::kUnknown;
    const std::int64_t age = now_us - it->second.received_us;
    if (age > lost_us_) {
      if (!it->second.counted_lost) ++lost_events_, it->second.counted_lost = true;
      return NeighbourState::kLost;
    }
    return age > stale_us_ ? NeighbourState::kStale : NeighbourState::kFresh;
  }
  // Predicted position at global time t_us (needs a plan); sigma_us is σ
  // for kSigmaShift.
  std::optional<Eigen::Vector2d> PositionAt(
      int id, std::int64_t t_us, NeighbourPrediction mode = NeighbourPrediction::kSharedPlan,
      std::int64_t sigma_us = 0) const {
    const auto it = table_.find(id);
    if (it == table_.end() || !it->second.plan) return std::nullopt;
    const wire::StatePlan& p = *it->second.plan;
    if (p.positions.empty() || p.plan_dt_us == 0) return std::nullopt;
    const int n = static_cast<int>(p.positions.size());
    if (mode == NeighbourPrediction::kConstantVelocity) {
      const Eigen::Vector2d p0(p.positions[0][0], p.positions[0][1]);
      if (n < 2) return p0;
      const Eigen::Vector2d v =
          (Eigen::Vector2d(p.positions[1][0], p.positions[1][1]) - p0) / (p.plan_dt_us * 1e-6);
      return p0 + v * ((t_us - p.plan_start_us) * 1e-6);
    }
    const std::int64_t start_us = mode == NeighbourPrediction::kSigmaShift
                                      ? it->second.received_us - sigma_us
                                      : p.plan_start_us;
    const double s = static_cast<double>(t_us - start_us) / p.plan_dt_us;
    if (s <= 0) return Eigen::Vector2d(p.positions[0][0], p.positions[0][1]);
    if (s >= n - 1) return Eigen::Vector2d(p.positions[n - 1][0], p.positions[n - 1][1]);
    const int k = static_cast<int>(s);
    const double a = s - k;
    return Eigen::Vector2d((1 - a) * p.positions[k][0] + a * p.positions[k + 1][0],
                           (1 - a) * p.positions[k][1] + a * p.positions[k + 1][1]);
  }
  std::int64_t age_us(int id, std::int64_t now_us) const {
    const auto it = table_.find(id);
    return it == table_.end() || !it->second.plan ? -1 : now_us - it->second.received_us;
  }
  int lost_events() const { return lost_events_; }

 private:
  struct Entry {
    std::optional<wire::StatePlan> plan;
    std::int64_t received_us = 0;
    bool counted_lost = false;
  };
  std::int64_t stale_us_, lost_us_;
  std::map<int, Entry> table_;
  int lost_events_ = 0;
};

}  // namespace drhc
