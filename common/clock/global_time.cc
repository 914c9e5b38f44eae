#include "common/clock/global_time.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace drhc {

GlobalTime::GlobalTime(ClockEstimatorConfig cfg, std::optional<double> max_step_us)
    : estimator_(cfg),
      max_error_us_(cfg.max_error_us),
      max_step_us_(max_step_us.value_or(cfg.max_error_us)),
      take_hold_s_(cfg.take_hold_s) {}

void GlobalTime::AddSample(const SyncSample& s) {
  const int steps = estimator_.steps_detected();
  const std::int64_t mid = std::llround(s.local_mid_us());
  const auto predicted = estimator_.ToGlobal(mid);
  // A jump within what the estimate could be off by (after a long holdover
  // the drift error grows) is a correction, not a new timeline.
  const double tolerated_us = std::max(max_step_us_, estimator_.ErrorBound(mid));
  estimator_.AddSample(s);
  if (estimator_.steps_detected() == steps || !predicted || health_.master_stepped) return;
  // The estimator started over from samples that contradict the old fit:
  // how far the master's time moved against it.
  const double jump_us = s.local_mid_us() + s.offset_us() - static_cast<double>(*predicted);
  if (std::abs(jump_us) <= tolerated_us) return;
  health_.master_stepped = true;
  std::ostringstream why;
  why << "clock_master's time stepped by " << jump_us * 1e-6
      << " s (restarted or stepped): global time is lost for good";
  Lose(s.t4_us, why.str());
}

std::optional<std::int64_t> GlobalTime::Synced(std::int64_t local_us) {
  if (health_.master_stepped) return std::nullopt;
  // Hysteresis: sync is taken once the error bound is under half its limit
  // and kept while it stays under the limit, so a bound hovering at the
  // limit (few samples over a jittery link) does not flap in and out.
  const bool in_bound =
      estimator_.Status(local_us) == SyncStatus::kSynced &&
      (health_.synced ||
       (estimator_.ErrorBound(local_us) <= 0.5 * max_error_us_ &&
        estimator_.ErrorBound(local_us + static_cast<std::int64_t>(take_hold_s_ * 1e6)) <=
            max_error_us_));
  if (!in_bound) {
    if (health_.synced) {
      std::ostringstream why;
      why << "holdover ran out: error bound " << estimator_.ErrorBound(local_us) << " µs over the "
          << max_error_us_ << " µs limit, "
          << (local_us - estimator_.last_sample_local_us()) * 1e-6 << " s after the last sync sample";
      Lose(local_us, why.str());
    }
    return std::nullopt;
  }
  const std::int64_t g = monotonic_.Now(*estimator_.ToGlobal(local_us));
  offset_us_ = g - local_us;
  health_.ever_synced = health_.synced = true;
  return g;
}

std::optional<std::int64_t> GlobalTime::Holdover(std::int64_t local_us) {
  if (const auto g = Synced(local_us)) return g;
  if (!offset_us_) return std::nullopt;
  return monotonic_.Now(local_us + *offset_us_);
}

void GlobalTime::Lose(std::int64_t local_us, std::string why) {
  if (health_.synced) ++health_.losses;
  health_.synced = false;
  health_.last_loss_local_us = local_us;
  health_.last_loss = std::move(why);
}

}  // namespace drhc
