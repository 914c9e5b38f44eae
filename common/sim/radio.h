// One channel of the radio link (D/A board + FM transmitter), socket-free:
// it plays out the latest valid Command (an input trajectory over global
// time) at the radio frame rate, saturates, rate-limits, quantizes to the D/A
// resolution, and fails safe.
//
// Fail-safe rules: the output is the configured neutral at start until K valid
// fresh commands have arrived; after the last valid command it is neutral no
// later than T_cmd plus one frame, whatever the cause (silence, stale
// timestamps, bad signatures, garbage: anything that is not a valid command
// simply does not count). A valid command that starts in the future waits
// for its start while the current one keeps playing; one that starts no
// later than the newest so far (overtaken on the link) is not valid. Neutral bypasses the rate limit. NaN/Inf never
// leave: a command with any non-finite sample is invalid.
//
// Two clocks: a command's start and age are in global time (the node's
// stamps), the timeout T_cmd runs on the local monotonic clock, so a global
// time that holds still (corrected backwards, or lost) cannot keep a
// command fresh.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "common/wire/messages.h"

namespace drhc {

struct RadioConfig {
  double frame_hz = 50.0;  // RC PPM frames
  int dac_bits = 12;
  double range_min_v = -10.0;  // D/A output range
  double range_max_v = 10.0;
  double rate_limit_v_per_s = 200.0;  // per channel
  Eigen::VectorXd neutral_v;          // the safe command (not necessarily 0 V)
  int valid_commands_to_arm = 3;      // K
  // T_cmd. Commands come once per RHC period δ (0.1 s), each when its solve
  // ends, so T_cmd = δ would go neutral whenever a solve ends later than the
  // previous one; 2.5 δ rides out one late or lost command.
  double command_timeout_s = 0.25;
  double max_command_age_s = 0.25;  // a command starting longer ago than this is stale
};

// The channel of a simulated vehicle (mixed reality): inputs apply as
// commanded (24-bit D/A, no rate limit, armed by the first command) within
// the given range, with the radio's timeout to neutral (zero).
RadioConfig DirectChannel(const RadioConfig& radio, int num_inputs);

class RadioChannel {
 public:
  explicit RadioChannel(RadioConfig cfg);

  // A decoded command received at now_us (global time), local_us (local
  // monotonic). Returns whether it was valid (right size, finite, in time);
  // invalid ones change nothing.
  bool OnCommand(const wire::Command& cmd, std::int64_t now_us, std::int64_t local_us);
  // The output for the radio frame at now_us (global), local_us (local), in
  // V. Call once per frame.
  Eigen::VectorXd Frame(std::int64_t now_us, std::int64_t local_us);
  // One exact clock (lockstep, tests): local time is global time.
  bool OnCommand(const wire::Command& cmd, std::int64_t now_us) {
    return OnCommand(cmd, now_us, now_us);
  }
  Eigen::VectorXd Frame(std::int64_t now_us) { return Frame(now_us, now_us); }
  // Back to neutral at once, forgetting every command: re-arms only after K
  // fresh ones (the radio's process lost global time).
  void Disarm();

  bool armed() const { return armed_; }
  bool neutral() const { return neutral_; }
  // The start (global µs) of the newest valid Command, playing or waiting
  // for its start; none before the first (or after Disarm).
  std::optional<std::int64_t> newest_start_us() const {
    if (pending_) return pending_->start_us;
    if (command_) return command_->start_us;
    return std::nullopt;
  }
  // The start (global µs) of the Command the last Frame played; none while
  // neutral.
  std::optional<std::int64_t> playing_start_us() const {
    if (neutral_ || !command_) return std::nullopt;
    return command_->start_us;
  }
  // The value the D/A produces for v (after saturation).
  double Quantize(double v) const;
  double Lsb() const;  // one D/A step, V

 private:
  void Promote(std::int64_t now_us);  // a pending command whose start has come

  RadioConfig cfg_;
  int nu_;
  std::optional<wire::Command> command_;
  std::optional<wire::Command> pending_;  // valid, starts in the future
  std::int64_t last_valid_local_us_ = INT64_MIN;  // local monotonic µs
  int valid_count_ = 0;
  bool armed_ = false;
  bool neutral_ = true;
  Eigen::VectorXd output_;
};

}  // namespace drhc
