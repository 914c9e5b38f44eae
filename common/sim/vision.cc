#include "common/sim/vision.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace drhc {
namespace {

double Wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

Pose Lerp(const Pose& a, const Pose& b, double s) {
  return {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), a.theta + s * Wrap(b.theta - a.theta)};
}

}  // namespace

VisionEmulator::VisionEmulator(VisionConfig cfg)
    : cfg_(cfg),
      period_us_(static_cast<std::int64_t>(std::llround(1e6 / cfg.rate_hz))),
      rng_(cfg.seed) {
  if (!(cfg.rate_hz > 0) || cfg.delay_min_s < 0 || cfg.delay_max_s < cfg.delay_min_s ||
      cfg.drop_probability < 0 || cfg.drop_probability > 1 || cfg.sigma_position_m < 0 ||
      cfg.sigma_angle_rad < 0) {
    throw std::invalid_argument(
        "vision config: need rate > 0, 0 ≤ d_min ≤ T_SD, σ ≥ 0, "
        "0 ≤ drop ≤ 1");
  }
}

void VisionEmulator::AddTruth(std::int64_t time_us, const Pose& pose) {
  if (!truth_.empty() && time_us <= truth_.back().first) return;  // out of order: ignore
  if (!truth_.empty() && time_us - truth_.back().first > kMaxTruthGapUs) {
    // The scene was not seen in between (the plant or the link stopped, or the
    // truth's time jumped): no frames are made up across the gap, and the
    // velocity differences start over. Filling it would also cost a frame per
    // 40 ms of however long the gap claims to be.
    ++truth_gaps_;
    truth_.clear();
    noisy_.clear();
    next_capture_us_.reset();
  }
  truth_.emplace_back(time_us, pose);
  if (!next_capture_us_) next_capture_us_ = (time_us / period_us_ + 1) * period_us_;
  CaptureDue();
}

void VisionEmulator::CaptureDue() {
  // A frame instant can be captured once truth brackets it.
  while (truth_.size() >= 2 && truth_.back().first >= *next_capture_us_) {
    const std::int64_t tc = *next_capture_us_;
    while (truth_.size() > 2 && truth_[1].first <= tc) truth_.pop_front();
    const auto& [t0, p0] = truth_[0];
    const auto& [t1, p1] = truth_[1];
    const double s = t1 > t0 ? static_cast<double>(tc - t0) / static_cast<double>(t1 - t0) : 0.0;
    Pose p = Lerp(p0, p1, std::clamp(s, 0.0, 1.0));
    std::normal_distribution<double> n_pos(0.0, cfg_.sigma_position_m),
        n_ang(0.0, cfg_.sigma_angle_rad);
    if (cfg_.sigma_position_m > 0) p.x += n_pos(rng_), p.y += n_pos(rng_);
    if (cfg_.sigma_angle_rad > 0) p.theta = Wrap(p.theta + n_ang(rng_));
    ++captured_;
    noisy_.emplace_back(tc, p);
    if (noisy_.size() > 3) noisy_.erase(noisy_.begin());
    const double dt = period_us_ * 1e-6;
    if (cfg_.differencing == Differencing::kBackward && noisy_.size() >= 2) {
      const Pose& a = noisy_[noisy_.size() - 2].second;
      Emit(tc, p, {(p.x - a.x) / dt, (p.y - a.y) / dt, Wrap(p.theta - a.theta) / dt}, tc);
    } else if (cfg_.differencing == Differencing::kCentral && noisy_.size() == 3) {
      // The middle frame gets (next − previous) / 2dt once the next exists.
      const Pose& a = noisy_[0].second;
      const Pose& b = noisy_[2].second;
      Emit(noisy_[1].first, noisy_[1].second,
           {(b.x - a.x) / (2 * dt), (b.y - a.y) / (2 * dt), Wrap(b.theta - a.theta) / (2 * dt)},
           tc);
    }
    *next_capture_us_ += period_us_;
  }
}

void VisionEmulator::Emit(std::int64_t capture_us, const Pose& pose, const Pose& velocity,
                          std::int64_t ready_us) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double delay = cfg_.delay_min_s + (cfg_.delay_max_s - cfg_.delay_min_s) * U(rng_);
  if (U(rng_) < cfg_.drop_probability) {
    ++dropped_;
    return;
  }
  VisionFrame f;
  f.capture_us = capture_us;
  // Frames leave in order: a frame never overtakes the one before it. The one
  // before was ready at least a period earlier and left within T_SD of that,
  // so holding this one back to it keeps its delay under T_SD too.
  f.release_us =
      std::max(ready_us + static_cast<std::int64_t>(std::llround(delay * 1e6)), last_release_us_);
  f.injected_delay_s = (f.release_us - ready_us) * 1e-6;
  f.pose = pose;
  f.velocity = velocity;
  last_release_us_ = f.release_us;
  pending_.push_back(f);
}

std::vector<VisionFrame> VisionEmulator::Poll(std::int64_t now_us) {
  std::vector<VisionFrame> out;
  while (!pending_.empty() && pending_.front().release_us <= now_us) {
    out.push_back(pending_.front());
    pending_.pop_front();
  }
  return out;
}

}  // namespace drhc
