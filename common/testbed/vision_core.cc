#include "common/testbed/vision_core.h"

#include "common/testbed/testbed_parts.h"
#include "common/util/log_file.h"

namespace drhc {

VisionCore::VisionCore(const TestbedConfig& cfg, std::ostream* log)
    : to_viewer_(cfg.viewer.on()), log_(log) {
  for (const VehicleConfig& v : cfg.plant.vehicles) {
    // No camera without a node to send to, nor for a simulated vehicle
    // (mixed reality: plant_sim sends its node the exact state).
    if (v.simulated || !cfg.vision.nodes.count(v.id)) continue;
    VisionConfig c = cfg.vision.camera;
    c.seed += static_cast<std::uint64_t>(v.id);  // independent noise per vehicle
    cameras_.emplace(v.id, Camera{v.model, VisionEmulator(c)});
  }
  if (log_) {
    LogHeader(*log_, kVisionLogHeader);
    log_->precision(9);
  }
}

void VisionCore::OnMessage(const Arrival& a) {
  const auto* t = std::get_if<wire::Truth>(&a.payload);
  if (t == nullptr) return;
  const auto cam = cameras_.find(t->vehicle);
  if (cam == cameras_.end()) return;
  Pose p;
  if (PoseOfState(cam->second.kind, t->state.data(), t->state.size(), &p)) {
    cam->second.emulator.AddTruth(t->time_us, p);
  }
}

void VisionCore::Tick(std::int64_t now_us, Outbox* out) {
  for (auto& [id, cam] : cameras_) {
    for (const VisionFrame& f : cam.emulator.Poll(now_us)) {
      if (log_) WriteVisionRow(*log_, id, f);
      wire::Measurement m{static_cast<std::uint16_t>(id),
                          f.capture_us,
                          {f.pose.x, f.pose.y, f.pose.theta},
                          {f.velocity.x, f.velocity.y, f.velocity.theta}};
      if (to_viewer_) out->push_back({Party::Viewer(), now_us, m});
      out->push_back({Party::Node(id), now_us, std::move(m)});
    }
  }
}

std::uint64_t VisionCore::frames_captured() const {
  std::uint64_t n = 0;
  for (const auto& [id, cam] : cameras_) n += cam.emulator.frames_captured();
  return n;
}

std::uint64_t VisionCore::frames_dropped() const {
  std::uint64_t n = 0;
  for (const auto& [id, cam] : cameras_) n += cam.emulator.frames_dropped();
  return n;
}

std::uint64_t VisionCore::truth_gaps() const {
  std::uint64_t n = 0;
  for (const auto& [id, cam] : cameras_) n += cam.emulator.truth_gaps();
  return n;
}

}  // namespace drhc
