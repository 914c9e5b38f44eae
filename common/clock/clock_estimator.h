// Estimates global time (the clock_master's) from local time, from 4-timestamp
// exchanges: T1 local send, T2 master receive, T3 master send, T4 local receive,
//   offset θ = ((T2 − T1) + (T3 − T4)) / 2   (global − local, at (T1 + T4)/2)
//   delay  δ = (T4 − T1) − (T3 − T2)
// The true offset lies within θ ± δ/2 whatever the path asymmetry, so a sample
// is as good as its delay is small. The estimator keeps a window of samples,
// fits offset + drift (a line in local time) to the lowest-delay ones, drops
// samples whose interval contradicts the fit, and takes three contradicting
// samples in a row as a master clock step: it then starts over from them.
//
// Status: SYNCED once the fit has enough samples and while the error bound
// (3 standard errors of the fit + assumed drift error × time since the last
// sample) stays under
// the configured limit; UNSYNCED otherwise (holdover ran out, or never synced).
// All times are µs; local time is passed in, never read here.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>

namespace drhc {

struct SyncSample {
  std::int64_t t1_us, t2_us, t3_us, t4_us;
  double offset_us() const { return 0.5 * static_cast<double>((t2_us - t1_us) + (t3_us - t4_us)); }
  double delay_us() const { return static_cast<double>((t4_us - t1_us) - (t3_us - t2_us)); }
  double local_mid_us() const { return 0.5 * static_cast<double>(t1_us + t4_us); }
};

struct ClockEstimatorConfig {
  double window_s = 120.0;               // samples older than this are forgotten
  int min_samples = 4;                   // before the first fit
  double best_fraction = 0.3;            // of the window, by delay, used in the fit
  double consistency_margin_us = 500.0;  // slack on a sample's ±δ/2 interval
  int step_samples = 3;                  // contradicting samples in a row = master step
  double holdover_drift_ppm = 10.0;      // assumed drift error once samples stop
  double max_error_us = 2000.0;          // UNSYNCED above this error bound
};

enum class SyncStatus { kUnsynced, kSynced };

class ClockEstimator {
 public:
  explicit ClockEstimator(ClockEstimatorConfig cfg = {});

  // Adds an exchange. Returns false if it was dropped (negative delay, or it
  // contradicts the current fit without being part of a step).
  bool AddSample(const SyncSample& s);

  // Global time for a local time (µs), from the current fit; nullopt before
  // the first fit.
  std::optional<std::int64_t> ToGlobal(std::int64_t local_us) const;
  SyncStatus Status(std::int64_t local_us) const;
  // Bound on |estimate − truth| at local_us (µs); infinite before a fit.
  double ErrorBound(std::int64_t local_us) const;
  double drift_ppm() const { return drift_ * 1e6; }
  int steps_detected() const { return steps_; }
  int samples() const { return static_cast<int>(window_.size()); }
  // Local mid-time of the last sample taken into the fit (µs).
  std::int64_t last_sample_local_us() const { return static_cast<std::int64_t>(last_sample_us_); }

 private:
  void Refit();
  double Predict(double local_us) const { return offset_ + drift_ * (local_us - ref_us_); }

  ClockEstimatorConfig cfg_;
  std::deque<SyncSample> window_;
  std::deque<SyncSample> contradicting_;
  bool fitted_ = false;
  double ref_us_ = 0.0, offset_ = 0.0, drift_ = 0.0;  // offset(t) = offset_ + drift_ (t − ref)
  double fit_error_us_ = 0.0;                         // standard error of the fitted offset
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
