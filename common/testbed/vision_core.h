// vision_emulator's behaviour, socket-free: one camera (common/sim/vision.h)
// per vehicle that has a node and is not simulated, each with its own noise
// seed (the camera seed + the vehicle id).
//
// In: Truth. Out: on every Tick, each frame released by then as a
// Measurement to its vehicle's node (and a copy to the viewer when the
// scenario has one), stamped with its capture time; a vision.csv row per
// frame. Times are global µs.
#pragma once

#include <cstdint>
#include <map>
#include <ostream>

#include "common/link/envelope.h"
#include "common/sim/vision.h"
#include "common/testbed/settings.h"

namespace drhc {

class VisionCore {
 public:
  // log: vision.csv (header written here), or null.
  VisionCore(const TestbedConfig& cfg, std::ostream* log);

  void OnMessage(const Arrival& a);
  // Frames released by now_us; call every millisecond or so.
  void Tick(std::int64_t now_us, Outbox* out);

  std::size_t cameras() const { return cameras_.size(); }
  std::uint64_t frames_captured() const;
  std::uint64_t frames_dropped() const;
  std::uint64_t truth_gaps() const;  // see VisionEmulator::AddTruth

 private:
  struct Camera {
    ModelKind kind;  // what the camera sees of the vehicle's state
    VisionEmulator emulator;
  };
  std::map<int, Camera> cameras_;
  bool to_viewer_;
  std::ostream* log_;
};

}  // namespace drhc
