// A finished run, played back: a run folder's logs (processes or lockstep)
// turned back into the wire payloads the viewer would have received live,
// in time order, and a player over them (play, pause, speed, seek) that
// feeds a FleetView. What the logs hold:
//   plant.csv         Truth of every vehicle (thinned to kViewerTruthHz)
//   vision.csv        each camera frame, at its release
//   node_ID.csv       one NodeStatus per step (comm delay from node_ID_rx.csv;
//                     the sync error is not logged: unknown)
//   node_ID_plan.csv  each StatePlan the node shared
// Times are global µs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/view/fleet_view.h"

namespace drhc::view {

struct TimedPayload {
  std::int64_t t_us = 0;
  wire::Payload payload;
};

// Every payload of the run folder dir for the scene's vehicles, in time
// order. Throws std::runtime_error naming the file and line of a malformed
// log; a missing node log only leaves that node's plans and status out.
std::vector<TimedPayload> LoadRunEvents(const std::string& dir, const Scene& scene);

class Replay {
 public:
  Replay(const Scene& scene, std::vector<TimedPayload> events);

  void Play() { playing_ = true; }
  void Pause() { playing_ = false; }
  // Playback speed, clamped to [kMinSpeed, kMaxSpeed] times real time.
  void SetSpeed(double speed);
  // To run time t_s (clamped to the run); the view is rebuilt when it goes back.
  void Seek(double t_s);
  // wall_dt_s of wall time has passed: forward by speed × that when playing;
  // pauses at the end.
  void Advance(double wall_dt_s);

  std::int64_t now_us() const { return now_us_; }
  std::int64_t start_us() const { return start_us_; }
  std::int64_t end_us() const { return end_us_; }
  bool playing() const { return playing_; }
  double speed() const { return speed_; }
  std::size_t events() const { return events_.size(); }
  const FleetView& view() const { return view_; }
  // The frame at now with the player's state (t0, t1, playing, speed).
  nlohmann::json Frame() const;

  static constexpr double kMinSpeed = 0.05, kMaxSpeed = 20.0;

 private:
  void FeedTo(std::int64_t t_us);

  std::vector<TimedPayload> events_;
  FleetView view_;
  std::size_t next_ = 0;  // the first event not yet fed
  std::int64_t start_us_ = 0, end_us_ = 0, now_us_ = 0;
  bool playing_ = true;
  double speed_ = 1.0;
};

}  // namespace drhc::view
