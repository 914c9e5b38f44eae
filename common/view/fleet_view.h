// What the viewer knows of the fleet at a moment, socket-free: the latest
// Truth, camera frame, StatePlan and NodeStatus of every vehicle, a trail of
// where each has been, and what follows from them (each formation edge's
// error, the closest pair of vehicles, collisions, obstacle clearance). Fed
// the same wire payloads live (from the plant, the camera and the nodes) and
// in a replay (rebuilt from a run folder's logs, run_log.h), so the page
// cannot tell the two apart. Times are global µs; positions m.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

#include "common/sim/vision.h"
#include "common/view/scene.h"
#include "common/wire/messages.h"

namespace drhc::view {

// How much trail a vehicle drags (the page's "where it has been").
inline constexpr std::int64_t kTrailEveryUs = 100'000;  // one point per 0.1 s
inline constexpr std::size_t kTrailPoints = 100;        // 10 s of it

class FleetView {
 public:
  explicit FleetView(const Scene& scene);

  // Any payload; what is not about a fleet vehicle is ignored.
  void OnPayload(const wire::Payload& p);
  // The frame the page draws at now_us: every vehicle's poses, plan, trail
  // and status (with its age), the edges, separation and clearance.
  nlohmann::json Frame(std::int64_t now_us) const;
  // Back to nothing known (a replay seeking backwards starts over).
  void Clear();

  // Messages taken, by kind, for the viewer's status.
  std::uint64_t truths() const { return truths_; }
  std::uint64_t frames() const { return measurements_; }
  std::uint64_t plans() const { return plans_; }
  std::uint64_t statuses() const { return statuses_; }

 private:
  struct Timed {
    std::int64_t t_us = 0;
    Pose pose;
  };
  struct Vehicle {
    std::optional<Timed> truth, measured;
    std::deque<Eigen::Vector2d> trail;
    std::optional<std::int64_t> trail_at_us;  // the last trail point's time
    std::optional<wire::StatePlan> plan;
    std::optional<wire::NodeStatus> status;
  };

  const Scene& scene_;
  std::map<int, Vehicle> vehicles_;  // the scene's, by id
  std::uint64_t truths_ = 0, measurements_ = 0, plans_ = 0, statuses_ = 0;
};

}  // namespace drhc::view
