// plant_sim's behaviour, socket-free: the physical world of a testbed
// (common/sim/plant.h) with the messages around it.
//
// In: Actuation (the radio's applied voltages; each takes effect at the
// first plant step that starts at or after its arrival) and, for a simulated
// vehicle (mixed reality), its node's Command, played out here exactly by a
// direct channel (no D/A, no rate limit, no link) with the radio's fail-safe
// timeout. Out: every 1/truth_hz, each vehicle's Truth to the camera or, for
// a simulated vehicle, straight to its node; about kViewerTruthHz of them to
// the viewer when the scenario has one; a plant.csv row per vehicle.
// Times are global µs.
//
// Each radio-driven vehicle has an FM receiver: when no Actuation has
// arrived for receiver_timeout_s (and at boot, before the first), it holds
// its channel's neutral, as a real receiver's failsafe does. A frame older
// than one it already took (by the radio's frame time) is dropped: the FM
// link delivers frames in order, so only the emulation's datagrams (under
// the fault layer's jitter) can overtake each other, and playing the older
// one would put the vehicle back on a voltage the radio no longer sends. The plant's
// process runs on its own clock after a loss of sync (CoreTime), so the
// world never freezes because a time server died; its rows say so.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <ostream>

#include "common/link/envelope.h"
#include "common/sim/plant.h"
#include "common/sim/radio.h"
#include "common/testbed/settings.h"

namespace drhc {

// How often the viewer gets each vehicle's Truth (Hz): a frame rate the page
// draws at, not the plant's truth rate.
inline constexpr double kViewerTruthHz = 25.0;

class PlantCore {
 public:
  // log: plant.csv (header written here), or null.
  PlantCore(const TestbedConfig& cfg, std::ostream* log);

  void OnMessage(const Arrival& a);
  // One plant step of step_s that starts at t_us: inputs due by then, the
  // direct channels' frames at t_us, RK4; Truth stamped t_us + step on every
  // truth period.
  void Step(std::int64_t t_us, Outbox* out);
  // Real time: every step that has started by t (the first call anchors the
  // plant's time); a call that finds the plant more than two steps behind
  // counts an overrun.
  void Tick(const CoreTime& t, Outbox* out);

  std::int64_t step_us() const { return step_us_; }
  std::int64_t steps() const { return steps_; }
  std::int64_t overruns() const { return overruns_; }
  // Receiver failsafe events (a vehicle's frames stopped after it had some).
  std::int64_t receiver_failsafes() const { return receiver_failsafes_; }
  // Radio frames that came after a newer one and were dropped (see OnMessage).
  std::int64_t frames_out_of_order() const { return frames_out_of_order_; }
  // Plant steps run while the process had no global time.
  std::int64_t holdover_steps() const { return holdover_steps_; }
  const Plant& plant() const { return plant_; }

 private:
  struct Arrived {
    std::int64_t at_us;
    int index;
    Eigen::VectorXd u;
  };
  Plant plant_;
  double step_s_;
  std::int64_t step_us_, truth_every_;
  // Every how many Truths one also goes to the viewer (0: no viewer), for
  // about kViewerTruthHz.
  std::int64_t viewer_every_ = 0, truths_ = 0;
  std::map<int, int> index_;            // vehicle id → plant index
  std::map<int, RadioChannel> direct_;  // simulated vehicles' channels
  std::map<int, Party> truth_to_;       // where each seen vehicle's Truth goes
  std::deque<Arrived> arrived_;
  // An FM receiver: the neutral it holds and when its last frame arrived.
  struct Receiver {
    Eigen::VectorXd neutral;
    std::optional<std::int64_t> last_frame_us;
    std::optional<std::int64_t> newest_frame_us;  // the radio's time of the newest frame taken
    bool failsafe = true;  // no frame yet
  };
  std::map<int, Receiver> receivers_;  // by plant index
  std::int64_t receiver_timeout_us_;
  bool synced_ = true;  // the clock of the current Tick
  std::ostream* log_;
  std::optional<std::int64_t> next_us_;  // Tick: the next step's start
  std::int64_t steps_ = 0, overruns_ = 0, receiver_failsafes_ = 0, holdover_steps_ = 0;
  std::int64_t frames_out_of_order_ = 0;
};

}  // namespace drhc
