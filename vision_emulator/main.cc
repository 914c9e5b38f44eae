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
    log << "vehicle,capture_us,release_us,injected_delay_s,x,y,theta,vx,vy,vtheta\n";
    log.precision(9);
    ep.Start([&](const wire::Message& m, const net::udp::endpoint&, std::int64_t rx) {
      if (clock.Handle(m, rx)) return;
      const auto* t = std::get_if<wire::Truth>(&m.payload);
      if (t == nullptr) return;
      const auto cam = cameras.find(t->vehicle);
      if (cam == cameras.end()) return;
      // Pose indices: wheeled [x y θ ...] (5 states), hovercraft [u v r x y θ] (6).
      Pose p;
      if (t->state.size() == 5) {
        p = {t->state[0], t->state[1], t->state[2]};
      } else if (t->state.size() == 6) {
        p = {t->state[3], t->state[4], t->state[5]};
      } else {
        return;
      }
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
          log << id << ',' << f.capture_us << ',' << f.release_us << ',' << f.injected_delay_s
              << ',' << f.pose.x << ',' << f.pose.y << ',' << f.pose.theta << ',' << f.velocity.x
              << ',' << f.velocity.y << ',' << f.velocity.theta << '\n';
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
