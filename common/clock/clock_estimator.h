// Estimates global time (the clock_master's) from local time, from 4-timestamp
// exchanges: T1 local send, T2 master receive, T3 master send, T4 local receive,
//   offset θ = ((T2 − T1) + (T3 − T4)) / 2   (global − local, at (T1 + T4)/2)
//   delay  δ = (T4 − T1) − (T3 − T2)
// Whatever the path asymmetry, the true offset lies in [T3 − T4, T2 − T1]
// = θ ± δ/2: the request cannot arrive before it was sent, nor the reply
// before it left. The estimator keeps a window of samples and the set of
// lines offset(t) = a + b (t − t_ref), |b| ≤ max_drift_ppm, that pass
// through every sample's interval (a convex polygon in (a, b)). At a local
// time t the offset can be anything over that set: the estimate is the middle
// of that range and the error bound its half-width, plus an assumed drift
// error × time since the last sample. The bound holds for symmetric and
// one-sided delays alike: no delay distribution is assumed, only that delays
// are not negative and the drift changes little over the window.
//
// A sample whose interval misses the range by more than a margin contradicts
// the estimate and is dropped; three in a row are a master clock step, and
// the estimator starts over from them.
//
// Status: SYNCED once min_samples were taken and while the error bound stays
// under the configured limit; UNSYNCED otherwise (holdover ran out, or never
// synced). All times are µs; local time is passed in, never read here.
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

namespace drhc {

struct SyncSample {
  std::int64_t t1_us, t2_us, t3_us, t4_us;
  double offset_us() const { return 0.5 * static_cast<double>((t2_us - t1_us) + (t3_us - t4_us)); }
  double delay_us() const { return static_cast<double>((t4_us - t1_us) - (t3_us - t2_us)); }
  double local_mid_us() const { return 0.5 * static_cast<double>(t1_us + t4_us); }
};

struct ClockEstimatorConfig {
  double window_s = 120.0;               // samples older than this are forgotten
  int min_samples = 4;                   // before the first estimate
  double max_drift_ppm = 500.0;          // |drift| of global against local time, at most
  double drift_change_ppm = 1.0;         // how far the drift may wander across the window
  double consistency_margin_us = 500.0;  // slack before a sample contradicts the estimate
  int step_samples = 3;                  // contradicting samples in a row = master step
  double holdover_drift_ppm = 10.0;      // assumed drift error once samples stop
  double max_error_us = 2000.0;          // UNSYNCED above this error bound
  // A process takes sync only once the bound would stay under max_error_us
  // this long with no new sample (GlobalTime), so a wide fan of drifts early
  // on does not take sync and lose it again.
  double take_hold_s = 5.0;
};

enum class SyncStatus { kUnsynced, kSynced };

class ClockEstimator {
 public:
  explicit ClockEstimator(ClockEstimatorConfig cfg = {});

  // Adds an exchange. Returns false if it was dropped (negative delay, or it
  // contradicts the current estimate without being part of a step).
  bool AddSample(const SyncSample& s);

  // Global time for a local time (µs); nullopt before the first estimate.
  std::optional<std::int64_t> ToGlobal(std::int64_t local_us) const;
  SyncStatus Status(std::int64_t local_us) const;
  // Bound on |estimate − truth| at local_us (µs); infinite before an estimate.
  double ErrorBound(std::int64_t local_us) const;
  // The middle and the half-width of the drifts the samples admit (ppm).
  double drift_ppm() const;
  double drift_halfwidth_ppm() const;
  int steps_detected() const { return steps_; }
  int samples() const { return static_cast<int>(window_.size()); }
  // Local mid-time of the last sample taken into the estimate (µs).
  std::int64_t last_sample_local_us() const { return static_cast<std::int64_t>(last_sample_us_); }

 private:
  // A line offset(t) = base_ + a + b·1e-6·(t − ref_us_): a in µs, b in ppm.
  struct Line {
    double a, b;
  };
  // The lowest and highest offset − base_ over the feasible lines at t.
  struct Range {
    double lo, hi;
  };
  void Rebuild();
  Range RangeAt(double local_us) const;
  Range DriftRange() const;  // of b, ppm

  ClockEstimatorConfig cfg_;
  std::deque<SyncSample> window_;
  std::deque<SyncSample> contradicting_;
  bool fitted_ = false;
  double ref_us_ = 0.0, base_us_ = 0.0;  // the newest sample's local time and offset
  std::vector<Line> polygon_;            // the feasible set's vertices, in order
  double last_sample_us_ = 0.0;
  int steps_ = 0;
};

// Global time for control: never runs backwards, even when the estimate is
// corrected downwards (it holds until the estimate catches up).
class MonotonicGlobalClock {
 public:
  std::int64_t Now(std::int64_t estimate_us) {
    last_ = std::max(last_, estimate_us);
    return last_;
  }

 private:
  std::int64_t last_ = INT64_MIN;
};

}  // namespace drhc
