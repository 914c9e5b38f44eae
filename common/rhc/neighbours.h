// What a node knows of its neighbours: their latest StatePlan, predicted as
// the shared plan shifted by its age (the plan is in global time, so its
// position at time t is read off directly; before it starts, its first
// sample; after it ends, its last). FRESH while plans keep coming, STALE after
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
  // Predicted position at global time t_us (needs a plan).
  std::optional<Eigen::Vector2d> PositionAt(int id, std::int64_t t_us) const {
    const auto it = table_.find(id);
    if (it == table_.end() || !it->second.plan) return std::nullopt;
    const wire::StatePlan& p = *it->second.plan;
    if (p.positions.empty() || p.plan_dt_us == 0) return std::nullopt;
    const double s = static_cast<double>(t_us - p.plan_start_us) / p.plan_dt_us;
    const int n = static_cast<int>(p.positions.size());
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
