#include "common/clock/clock_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace drhc {

ClockEstimator::ClockEstimator(ClockEstimatorConfig cfg) : cfg_(cfg) {}

bool ClockEstimator::AddSample(const SyncSample& s) {
  if (s.delay_us() < 0.0) return false;  // impossible: clocks or timestamps are wrong
  const double t = s.local_mid_us();
  if (fitted_) {
    const double residual = s.offset_us() - Predict(t);
    const double allowed = 0.5 * s.delay_us() + 3.0 * fit_error_us_ + cfg_.consistency_margin_us;
    if (std::abs(residual) > allowed) {
      contradicting_.push_back(s);
      if (static_cast<int>(contradicting_.size()) < cfg_.step_samples) return false;
      // Several samples in a row disagree with the fit: the master stepped.
      // Start over from them.
      window_.assign(contradicting_.begin(), contradicting_.end());
      contradicting_.clear();
      ++steps_;
      last_sample_us_ = t;
      Refit();
      return true;
    }
  }
  contradicting_.clear();
  window_.push_back(s);
  last_sample_us_ = t;
  while (!window_.empty() && t - window_.front().local_mid_us() > cfg_.window_s * 1e6) {
    window_.pop_front();
  }
  Refit();
  return true;
}

void ClockEstimator::Refit() {
  const int n = static_cast<int>(window_.size());
  // The first fit waits for min_samples; after a step the window restarts
  // from the step's samples and the fit continues from them.
  if (n == 0 || (!fitted_ && n < cfg_.min_samples)) return;
  // The lowest-delay samples carry the least asymmetry error.
  std::vector<const SyncSample*> best;
  for (const SyncSample& s : window_) best.push_back(&s);
  const int keep =
      std::max(std::min(n, cfg_.min_samples), static_cast<int>(std::ceil(cfg_.best_fraction * n)));
  std::nth_element(
      best.begin(), best.begin() + (keep - 1), best.end(),
      [](const SyncSample* a, const SyncSample* b) { return a->delay_us() < b->delay_us(); });
  best.resize(keep);
  // Least squares line offset = a + b (t − t̄), weighted by 1/(δ/2 + 50 µs)².
  double sw = 0, st = 0, so = 0;
  std::vector<double> w(keep);
  for (int i = 0; i < keep; ++i) {
    const double sigma = 0.5 * best[i]->delay_us() + 50.0;
    w[i] = 1.0 / (sigma * sigma);
    sw += w[i];
    st += w[i] * best[i]->local_mid_us();
    so += w[i] * best[i]->offset_us();
  }
  const double t_mean = st / sw, o_mean = so / sw;
  double stt = 0, sto = 0;
  for (int i = 0; i < keep; ++i) {
    const double dt = best[i]->local_mid_us() - t_mean;
    stt += w[i] * dt * dt;
    sto += w[i] * dt * (best[i]->offset_us() - o_mean);
  }
  // Drift needs the samples to span some time: until their weighted spread
  // of local times exceeds 0.5 s, assume none.
  const double span = std::sqrt(stt / sw);
  drift_ = span > 1e6 * 0.5 ? sto / stt : 0.0;
  ref_us_ = t_mean;
  offset_ = o_mean;
  double rss = 0;
  for (int i = 0; i < keep; ++i) {
    const double r = best[i]->offset_us() - Predict(best[i]->local_mid_us());
    rss += r * r;
  }
  // Standard error of the fitted offset: the spread over √(samples used).
  fit_error_us_ = std::sqrt(rss / keep) / std::sqrt(static_cast<double>(keep));
  fitted_ = true;
}

std::optional<std::int64_t> ClockEstimator::ToGlobal(std::int64_t local_us) const {
  if (!fitted_) return std::nullopt;
  return local_us + static_cast<std::int64_t>(std::llround(Predict(static_cast<double>(local_us))));
}

double ClockEstimator::ErrorBound(std::int64_t local_us) const {
  if (!fitted_) return std::numeric_limits<double>::infinity();
  const double since = std::max(0.0, static_cast<double>(local_us) - last_sample_us_);
  return 3.0 * fit_error_us_ + cfg_.holdover_drift_ppm * 1e-6 * since;
}

SyncStatus ClockEstimator::Status(std::int64_t local_us) const {
  if (!fitted_ ||
      static_cast<int>(window_.size()) < std::min(cfg_.min_samples, cfg_.step_samples)) {
    return SyncStatus::kUnsynced;
  }
  return ErrorBound(local_us) <= cfg_.max_error_us ? SyncStatus::kSynced : SyncStatus::kUnsynced;
}

}  // namespace drhc
