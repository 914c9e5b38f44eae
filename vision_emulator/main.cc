// vision_emulator: the 25 Hz overhead camera system. Takes Truth from
// plant_sim, emulates each vehicle's camera frames (interpolation, noise,
// finite differences, bounded delay, drops; see common/sim/vision.h) and sends
// every node its vehicle's Measurement, stamped with the capture time. Logs
// every frame with its injected delay.
#include <fstream>
#include <iostream>
#include <map>

#include "common/config/testbed_args.h"
#include "common/net/synced_clock.h"
#include "common/sim/vision.h"

int main(int argc, char** argv) {
  using namespace drhc;
  TestbedArgs args;
  if (const auto rc = ParseTestbedArgs(argc, argv, "vision_emulator", &args)) return *rc;
  const TestbedConfig& cfg = args.config;
  try {
    net::EventLoop loop;
    net::EndpointConfig ec;
    net::SetBind(&ec, cfg.vision.address);
    ec.sender_id = 0xFF02;
    ec.key = cfg.key;
    net::UdpEndpoint ep(loop.io(), ec);
    net::SyncedClock clock(&loop, &ep, net::ParseEndpoint(cfg.clock_master_address));
    std::map<int, net::udp::endpoint> nodes;
    for (const auto& [id, address] : cfg.vision.nodes) nodes[id] = net::ParseEndpoint(address);
    std::map<int, VisionEmulator> cameras;
    for (const auto& [id, address] : cfg.vision.nodes) {
      bool simulated = false;  // mixed reality: no camera for simulated vehicles
      for (const VehicleConfig& v : cfg.plant.vehicles) simulated |= v.id == id && v.simulated;
      if (simulated) continue;
      VisionConfig c = cfg.vision.camera;
      c.seed += static_cast<std::uint64_t>(id);  // independent noise per vehicle
      cameras.emplace(id, VisionEmulator(c));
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
