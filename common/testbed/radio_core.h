// radio_bridge's behaviour, socket-free: the D/A board and FM transmitter.
// One RadioChannel per configured vehicle (common/sim/radio.h: playout at
// the frame rate, saturation, rate limit, D/A quantization, fail-safe
// neutral), then the FM link: each frame is lost with the configured
// probability (seeded draws, one per frame and channel) or reaches the plant
// the link latency later.
//
// In: Command, accepted only from the node of the vehicle it commands (the
// arrival's sender; any other sender's is dropped and counted). Out: on every Tick (one radio frame), each channel's applied
// voltages as an Actuation to plant_sim, leaving at now + latency (with
// radio_bridge.report_played, the same to each radio-driven vehicle's node,
// at once, whether or not the FM link loses the frame); a
// radio.csv row per frame and channel and a radio_commands.csv row per
// Command. Times are global µs; the command timeout runs on local time.
// Once its process has lost sync (CoreTime::synced false) every channel is
// neutral and no Command counts until sync returns and K fresh ones re-arm.
#pragma once

#include <cstdint>
#include <map>
#include <ostream>
#include <random>
#include <set>

#include "common/link/envelope.h"
#include "common/sim/radio.h"
#include "common/testbed/settings.h"

namespace drhc {

class RadioCore {
 public:
  // frames: radio.csv, commands: radio_commands.csv (headers written here),
  // either may be null.
  RadioCore(const TestbedConfig& cfg, std::ostream* frames, std::ostream* commands);

  void OnMessage(const Arrival& a);
  // One radio frame at t; call every frame_period_us().
  void Tick(const CoreTime& t, Outbox* out);

  std::int64_t frame_period_us() const { return frame_us_; }
  // Frames fall at global k·frame_period_us() + frame_phase_us().
  std::int64_t frame_phase_us() const { return phase_us_; }
  std::size_t channels() const { return channels_.size(); }
  std::int64_t frames() const { return frames_; }
  std::int64_t frames_lost() const { return lost_; }
  std::int64_t commands_received() const { return commands_; }
  std::int64_t commands_invalid() const { return invalid_; }
  // Commands whose sender is not the node of the vehicle they command
  // (dropped before any channel sees them; counted in commands_invalid too).
  std::int64_t commands_wrong_sender() const { return wrong_sender_; }
  // Commands that arrived while the process had no global time (invalid too).
  std::int64_t commands_unsynced() const { return unsynced_; }
  // Repeats of a Command the channel already had (rhc.repeat_sends): not
  // played, not invalid.
  std::int64_t commands_repeated() const { return repeated_; }

 private:
  std::map<int, RadioChannel> channels_;
  std::set<int> report_to_;  // report_played: the radio-driven vehicles
  std::int64_t frame_us_, phase_us_, latency_us_;
  double loss_probability_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::ostream *frames_log_, *commands_log_;
  std::int64_t frames_ = 0, lost_ = 0, commands_ = 0, invalid_ = 0, wrong_sender_ = 0,
               unsynced_ = 0, repeated_ = 0;
};

}  // namespace drhc
