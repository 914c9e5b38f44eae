// The overhead camera system, socket-free (section 3.1.3): frames at 25 Hz,
// the pose interpolated to the frame instant from the truth stream, seeded
// Gaussian noise on x, y, θ, velocities by finite differences of the noisy
// poses as the thesis does (central, which costs one frame of latency, or
// backward), a random delay in [d_min, T_SD] per frame with T_SD = 60 ms (41)
// that never reorders frames, and seeded drops. Times are global µs.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <vector>

namespace drhc {

enum class Differencing { kCentral, kBackward };

struct VisionConfig {
  double rate_hz = 25.0;
  double sigma_position_m = 0.002;  // overhead cameras over 5 m: a few mm
  double sigma_angle_rad = 0.01;
  Differencing differencing = Differencing::kCentral;
  double delay_min_s = 0.02;
  double delay_max_s = 0.06;  // T_SD (41)
  double drop_probability = 0.0;
  std::uint64_t seed = 1;
};

struct Pose {
  double x = 0, y = 0, theta = 0;
};

struct VisionFrame {
  std::int64_t capture_us = 0;  // the frame instant (what the node is told)
  std::int64_t release_us = 0;  // when it leaves the camera system
  double injected_delay_s = 0;  // release − ready, ≤ T_SD
  Pose pose;                    // noisy
  Pose velocity;                // finite differences of noisy poses
};

class VisionEmulator {
 public:
  explicit VisionEmulator(VisionConfig cfg);

  // Truth samples of one vehicle in time order (any rate above 25 Hz). Two
  // samples more than kMaxTruthGapUs apart are not interpolated between: the
  // frames restart after the later one (counted in truth_gaps()).
  static constexpr std::int64_t kMaxTruthGapUs = 500'000;
  void AddTruth(std::int64_t time_us, const Pose& pose);
  // Frames released up to now_us, in capture order, each exactly once.
  std::vector<VisionFrame> Poll(std::int64_t now_us);
  std::uint64_t frames_dropped() const { return dropped_; }
  std::uint64_t frames_captured() const { return captured_; }
  std::uint64_t truth_gaps() const { return truth_gaps_; }

 private:
  void CaptureDue();
  void Emit(std::int64_t capture_us, const Pose& pose, const Pose& velocity, std::int64_t ready_us);

  VisionConfig cfg_;
  std::int64_t period_us_;
  std::mt19937_64 rng_;
  std::deque<std::pair<std::int64_t, Pose>> truth_;
  std::optional<std::int64_t> next_capture_us_;
  std::vector<std::pair<std::int64_t, Pose>> noisy_;  // last two noisy captures
  std::deque<VisionFrame> pending_;
  std::int64_t last_release_us_ = INT64_MIN;
  std::uint64_t dropped_ = 0, captured_ = 0, truth_gaps_ = 0;
};

}  // namespace drhc
