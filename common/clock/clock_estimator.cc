#include "common/clock/clock_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace drhc {
namespace {

// The timestamps are whole µs: each of the four is off by up to 0.5 µs, so
// a sample's offset by up to 1 µs beyond its ±δ/2.
constexpr double kStampUs = 1.0;

}  // namespace

ClockEstimator::ClockEstimator(ClockEstimatorConfig cfg) : cfg_(cfg) {}

bool ClockEstimator::AddSample(const SyncSample& s) {
  if (s.delay_us() < 0.0) return false;  // impossible: clocks or timestamps are wrong
  const double t = s.local_mid_us();
  if (fitted_) {
    // How far the sample's interval lies outside the offsets the estimate
    // admits at its time (≤ 0: they overlap).
    const Range r = RangeAt(t);
    const double mid = s.offset_us() - base_us_, half = 0.5 * s.delay_us() + kStampUs;
    const double gap = std::max(mid - half - r.hi, r.lo - (mid + half));
    const double since = std::max(0.0, t - last_sample_us_);
    if (gap > cfg_.consistency_margin_us + cfg_.holdover_drift_ppm * 1e-6 * since) {
      contradicting_.push_back(s);
      if (static_cast<int>(contradicting_.size()) < cfg_.step_samples) return false;
      // Several samples in a row disagree with the estimate: the master
      // stepped. Start over from them.
      window_.assign(contradicting_.begin(), contradicting_.end());
      contradicting_.clear();
      ++steps_;
      last_sample_us_ = t;
      Rebuild();
      return true;
    }
  }
  contradicting_.clear();
  window_.push_back(s);
  last_sample_us_ = t;
  while (!window_.empty() && t - window_.front().local_mid_us() > cfg_.window_s * 1e6) {
    window_.pop_front();
  }
  Rebuild();
  return true;
}

namespace {

// Clips a convex polygon of lines (a, b) to sign·(a + b·k − c) ≤ 0
// (Sutherland–Hodgman against one half-plane).
template <typename Line>
std::vector<Line> Clip(const std::vector<Line>& poly, double k, double c, double sign) {
  std::vector<Line> out;
  const int n = static_cast<int>(poly.size());
  const auto f = [&](const Line& v) { return sign * (v.a + v.b * k - c); };
  for (int i = 0; i < n; ++i) {
    const Line& p = poly[i];
    const Line& q = poly[(i + 1) % n];
    const double fp = f(p), fq = f(q);
    if (fp <= 0.0) out.push_back(p);
    if ((fp < 0.0 && fq > 0.0) || (fp > 0.0 && fq < 0.0)) {
      const double u = fp / (fp - fq);
      out.push_back({p.a + u * (q.a - p.a), p.b + u * (q.b - p.b)});
    }
  }
  return out;
}

}  // namespace

void ClockEstimator::Rebuild() {
  const int n = static_cast<int>(window_.size());
  // The first estimate waits for min_samples; after a step the window
  // restarts from the step's samples and the estimate continues from them.
  if (n == 0 || (!fitted_ && n < cfg_.min_samples)) return;
  // Relative to the newest sample, so the numbers stay small (a in µs,
  // b in ppm, k = t − t_ref in s).
  const SyncSample& newest = window_.back();
  ref_us_ = newest.local_mid_us();
  base_us_ = newest.offset_us();
  const double h0 = 0.5 * newest.delay_us() + kStampUs, B = cfg_.max_drift_ppm;
  polygon_ = {{-h0, -B}, {h0, -B}, {h0, B}, {-h0, B}};
  // Newest first: a sample that no line through the newer ones can meet
  // (the drift changed more than assumed, or a step under the margin) is
  // left out rather than emptying the set.
  for (int i = n - 2; i >= 0; --i) {
    const SyncSample& s = window_[i];
    const double k = (s.local_mid_us() - ref_us_) * 1e-6;
    const double c = s.offset_us() - base_us_;
    const double h =
        0.5 * s.delay_us() + kStampUs + cfg_.drift_change_ppm * std::abs(k);  // ppm · s = µs
    const Range r = RangeAt(s.local_mid_us());
    if (r.lo >= c - h && r.hi <= c + h) continue;  // the interval cuts nothing
    auto clipped = Clip(polygon_, k, c + h, 1.0);
    clipped = Clip(clipped, k, c - h, -1.0);
    if (clipped.size() >= 3) polygon_ = std::move(clipped);
  }
  fitted_ = true;
}

ClockEstimator::Range ClockEstimator::RangeAt(double local_us) const {
  const double k = (local_us - ref_us_) * 1e-6;
  Range r{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const Line& v : polygon_) {
    const double o = v.a + v.b * k;
    r.lo = std::min(r.lo, o);
    r.hi = std::max(r.hi, o);
  }
  return r;
}

std::optional<std::int64_t> ClockEstimator::ToGlobal(std::int64_t local_us) const {
  if (!fitted_) return std::nullopt;
  const Range r = RangeAt(static_cast<double>(local_us));
  return local_us + static_cast<std::int64_t>(std::llround(base_us_ + 0.5 * (r.lo + r.hi)));
}

double ClockEstimator::ErrorBound(std::int64_t local_us) const {
  if (!fitted_) return std::numeric_limits<double>::infinity();
  const Range r = RangeAt(static_cast<double>(local_us));
  const double since = std::max(0.0, static_cast<double>(local_us) - last_sample_us_);
  return 0.5 * (r.hi - r.lo) + cfg_.holdover_drift_ppm * 1e-6 * since;
}

ClockEstimator::Range ClockEstimator::DriftRange() const {
  if (polygon_.empty()) return {-cfg_.max_drift_ppm, cfg_.max_drift_ppm};
  const auto [lo, hi] = std::minmax_element(
      polygon_.begin(), polygon_.end(), [](const Line& x, const Line& y) { return x.b < y.b; });
  return {lo->b, hi->b};
}

double ClockEstimator::drift_ppm() const {
  const Range r = DriftRange();
  return 0.5 * (r.lo + r.hi);
}

double ClockEstimator::drift_halfwidth_ppm() const {
  const Range r = DriftRange();
  return 0.5 * (r.hi - r.lo);
}

SyncStatus ClockEstimator::Status(std::int64_t local_us) const {
  if (!fitted_ ||
      static_cast<int>(window_.size()) < std::min(cfg_.min_samples, cfg_.step_samples)) {
    return SyncStatus::kUnsynced;
  }
  return ErrorBound(local_us) <= cfg_.max_error_us ? SyncStatus::kSynced : SyncStatus::kUnsynced;
}

}  // namespace drhc
