// The node's run loop for one vehicle model: sockets, the synced clock and
// the logs around the socket-free step (common/rhc/node_core.h).
//
// Steps run from global t = 0 on (before it, the node only syncs), every δ
// at t_s = k·δ. The Command goes to the radio (to plant_sim for a simulated
// vehicle) as soon as the solve ends, the StatePlan to every node that has
// this vehicle as a neighbour. Besides the per-step log, LOG_rx.csv records
// every StatePlan received with its one-way delay (send stamp to receipt,
// both in global time) and the clock's offset (global − local) at that
// moment, for the communication-delay and synchronization statistics.
#pragma once

#include <fstream>
#include <iostream>
#include <map>

#include "common/config/scenario.h"
#include "common/config/synced_process.h"
#include "common/rhc/node_core.h"

namespace drhc {

struct NodeOptions {
  double duration_s = 0.0;  // 0: until SIGINT/SIGTERM
  std::string log_path = "node.csv";
  // Global time (s) at which the node stops: the scenario's end when the
  // clock master counts experiment time from 0 (clock_master --zero-in).
  std::optional<double> end_s;
};

// LOG with a suffix before its extension: node_1.csv → node_1_rx.csv.
inline std::string SiblingLog(std::string path, const std::string& suffix) {
  const auto dot = path.rfind('.');
  path.insert(dot == std::string::npos ? path.size() : dot, suffix);
  return path;
}

template <class Model>
int RunNode(const Scenario& sc, const FleetVehicle& me, const NodeOptions& opt) {
  const TestbedConfig& cfg = sc.testbed;
  const std::string& bind = cfg.vision.nodes.at(me.id);  // LoadScenario checked it exists
  SyncedProcess process(cfg, bind, static_cast<std::uint16_t>(me.id));
  net::EventLoop& loop = process.loop;
  net::UdpEndpoint& ep = process.ep;
  net::SyncedClock& clock = process.clock;
  // A simulated vehicle's inputs go straight to the plant.
  const net::udp::endpoint actuator =
      net::ParseEndpoint(me.simulated ? cfg.plant.address : cfg.radio.address);

  std::ofstream log(opt.log_path);
  if (!log) throw std::runtime_error("cannot write the log " + opt.log_path);
  std::ofstream rx_log(SiblingLog(opt.log_path, "_rx"));
  rx_log << "t_us,from,delay_us,clock_offset_us\n";
  NodeCore<Model> core(sc, me, &log);
  std::vector<net::udp::endpoint> others;
  for (const int id : core.plan_recipients()) {
    others.push_back(net::ParseEndpoint(cfg.vision.nodes.at(id)));
  }

  ep.Start([&](const wire::Message& m, const net::udp::endpoint&, std::int64_t rx) {
    if (clock.Handle(m, rx)) return;
    if (const auto* meas = std::get_if<wire::Measurement>(&m.payload)) {
      core.OnMeasurement(*meas);
    } else if (const auto* truth = std::get_if<wire::Truth>(&m.payload)) {
      core.OnTruth(*truth);
    } else if (const auto* plan = std::get_if<wire::StatePlan>(&m.payload)) {
      if (const auto now = clock.ToGlobal(rx)) {
        core.OnStatePlan(*plan, *now);
        rx_log << *now << ',' << plan->vehicle << ',' << *now - m.header.send_time_us << ','
               << *now - rx << '\n';
      }
    }
  });
  // Neighbour watchdog: state changes are printed as they happen (10 ms
  // resolution), not only at step times.
  loop.Every(std::chrono::microseconds(kNeighbourWatchdogUs), [&] {
    if (const auto now = clock.GlobalNow()) {
      for (const std::string& line : core.NeighbourChanges(*now)) std::cout << line << std::endl;
    }
  });
  const std::int64_t period_us = core.period_us();
  std::optional<std::int64_t> next_step;
  loop.Every(std::chrono::milliseconds(1), [&] {
    const auto now = clock.GlobalNow();
    if (!now) return;
    // The first step time after now (floor division: now is negative
    // before the experiment's zero).
    const auto next_after = [&](std::int64_t t) {
      return (t >= 0 ? t / period_us : -((-t + period_us - 1) / period_us)) * period_us + period_us;
    };
    if (!next_step) next_step = next_after(*now);
    if (*now < *next_step) return;
    const std::int64_t t_s = *next_step;
    next_step = next_after(*now);
    if (opt.end_s && t_s >= std::llround(*opt.end_s * 1e6)) return loop.Stop();
    if (t_s < 0) return;  // the experiment starts at global t = 0
    const auto out = core.Step(t_s, *now, [&](const StepResult&) { return *clock.GlobalNow(); });
    if (!out) return;
    ep.Send(out->command, out->sent_us, actuator);
    ep.SendToAll(out->plan, out->sent_us, others);
    log.flush();  // a killed node keeps every step it made
  });
  std::cout << "node " << me.id << ": " << me.model << ' '
            << (me.role == Role::kLeader ? "leader" : "follower")
            << (me.simulated ? " (simulated)" : "") << " on " << bind << std::endl;
  loop.Run(opt.duration_s);
  log.flush();
  rx_log.flush();
  std::cout << "node " << me.id << ": steps " << core.steps() << " missed " << core.missed()
            << " lost_events " << core.lost_events() << std::endl;
  const wire::DecodeStats& d = ep.decode_stats();
  std::cout << "node " << me.id << ": datagrams accepted " << d.accepted << " rejected "
            << d.total_rejected();
  for (int i = 0; i < wire::kRejectReasons; ++i) {
    if (d.rejected[i])
      std::cout << ' ' << ToString(static_cast<wire::Reject>(i)) << ' ' << d.rejected[i];
  }
  std::cout << std::endl;
  return 0;
}

}  // namespace drhc
