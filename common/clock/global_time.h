// Global time as a process uses it, socket-free: a ClockEstimator fed with
// the sync exchanges, read through a clock that never runs backwards, with
// the failsafe rules of a process that loses its time source.
//
//   Synced(local)   global µs while the estimate is trusted (taken when the
//                   error bound is under half its limit, kept while under the
//                   limit); nullopt before the first fit, while the error
//                   bound exceeds its limit
//                   (holdover ran out), and for good once the master's time
//                   stepped by more than max_step_us (a restarted or stepped
//                   clock_master: every stamp of the old timeline would be
//                   wrong against the new one).
//   Holdover(local) for the parts that must never stop (the plant's
//                   physics): the synced time while there is one, otherwise
//                   local time plus the last trusted offset; nullopt only
//                   before the first sync.
//
// Every change between synced and unsynced is recorded in SyncHealth, with
// the reason a person can read; a process that lost sync at any time, or
// never had it, ends with a non-zero exit code (ProcessDriver).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "common/clock/clock_estimator.h"

namespace drhc {

struct SyncHealth {
  bool ever_synced = false;
  bool synced = false;  // at the last read
  int losses = 0;       // synced → unsynced transitions
  bool master_stepped = false;  // the last loss is for good
  std::optional<std::int64_t> last_loss_local_us;
  std::string last_loss;  // why, for a person
};

class GlobalTime {
 public:
  // max_step_us: a detected master step larger than this and than the
  // estimate's error bound at that moment ends sync for good (default: the
  // estimator's own error limit); a smaller correction is absorbed by
  // holding global time until the estimate catches up.
  explicit GlobalTime(ClockEstimatorConfig cfg = {}, std::optional<double> max_step_us = {});

  void AddSample(const SyncSample& s);
  std::optional<std::int64_t> Synced(std::int64_t local_us);
  std::optional<std::int64_t> Holdover(std::int64_t local_us);

  const SyncHealth& health() const { return health_; }
  const ClockEstimator& estimator() const { return estimator_; }

 private:
  void Lose(std::int64_t local_us, std::string why);

  ClockEstimator estimator_;
  double max_error_us_, max_step_us_, take_hold_s_;
  MonotonicGlobalClock monotonic_;
  std::optional<std::int64_t> offset_us_;  // global − local at the last synced read
  SyncHealth health_;
};

}  // namespace drhc
