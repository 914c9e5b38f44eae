// vision_emulator: the 25 Hz overhead camera system. Takes Truth from
// plant_sim, emulates each vehicle's camera frames (interpolation, noise,
// finite differences, bounded delay, drops; see common/sim/vision.h) and sends
// every node its vehicle's Measurement, stamped with the capture time. Logs
// every frame with its injected delay.
#include <fstream>
#include <iostream>
#include <map>

#include "common/config/synced_process.h"
#include "common/config/testbed_args.h"
#include "common/config/testbed_parts.h"
#include "common/sim/vision.h"

int main(int argc, char** argv) {
  using namespace drhc;
  TestbedArgs args;
  if (const auto rc = ParseTestbedArgs(argc, argv, "vision_emulator", &args)) return *rc;
  const TestbedConfig& cfg = args.config;
  try {
    SyncedProcess process(cfg, cfg.vision.address, kVisionEmulatorSender);
    net::EventLoop& loop = process.loop;
    net::UdpEndpoint& ep = process.ep;
    net::SyncedClock& clock = process.clock;
    std::map<int, net::udp::endpoint> nodes;
    std::map<int, VisionEmulator> cameras;
    for (const VehicleConfig& v : cfg.plant.vehicles) {
      const auto node = cfg.vision.nodes.find(v.id);
      // No camera without a node to send to, nor for a simulated vehicle
      // (mixed reality: plant_sim sends its node the exact state).
      if (node == cfg.vision.nodes.end() || v.simulated) continue;
      nodes[v.id] = net::ParseEndpoint(node->second);
      VisionConfig c = cfg.vision.camera;
      c.seed += static_cast<std::uint64_t>(v.id);  // independent noise per vehicle
      cameras.emplace(v.id, VisionEmulator(c));
    }
    std::ofstream log(cfg.vision.log);
    log << kVisionLogHeader << '\n';
    log.precision(9);
    ep.Start([&](const wire::Message& m, const net::udp::endpoint&, std::int64_t rx) {
      if (clock.Handle(m, rx)) return;
      const auto* t = std::get_if<wire::Truth>(&m.payload);
      if (t == nullptr) return;
      const auto cam = cameras.find(t->vehicle);
      if (cam == cameras.end()) return;
      Pose p;
      if (!PoseOfState(t->state.data(), t->state.size(), &p)) return;
      cam->second.AddTruth(t->time_us, p);
    });
    loop.Every(std::chrono::milliseconds(1), [&] {
      const auto now = clock.GlobalNow();
      if (!now) return;
      for (auto& [id, cam] : cameras) {
        for (const VisionFrame& f : cam.Poll(*now)) {
          wire::Measurement meas;
          meas.vehicle = static_cast<std::uint16_t>(id);
          meas.capture_time_us = f.capture_us;
          meas.pose = {f.pose.x, f.pose.y, f.pose.theta};
          meas.velocity = {f.velocity.x, f.velocity.y, f.velocity.theta};
          ep.Send(meas, *now, nodes[id]);
          WriteVisionRow(log, id, f);
        }
      }
    });
    std::cout << "vision_emulator: " << cameras.size() << " cameras on " << cfg.vision.address
              << std::endl;
    loop.Run(args.duration_s);
    log.flush();
  } catch (const std::exception& e) {
    std::cerr << "vision_emulator: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
