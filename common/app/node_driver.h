// The node's Asio driver for one vehicle model: the process wiring
// (ProcessDriver) around the socket-free node application
// (common/node/node_core.h).
//
// Steps run from global t = 0 on (before it, the node only syncs), every δ
// at t_s = k·δ, on a 1 ms timer; a step starts when the timer first finds
// its time passed. The Command goes to the radio (to plant_sim for a
// simulated vehicle) as soon as the solve ends, the StatePlan to every node
// that has this vehicle as a neighbour. Besides the per-step log, LOG_rx.csv
// records every StatePlan received (NodeCore), and node_ID.summary.json the
// run's numbers (common/app/summary.h). A node that loses sync stops
// stepping until it returns (its radio channel times out to neutral) and
// exits 3, as it does if it never synced.
#pragma once

#include <fstream>
#include <functional>
#include <iostream>
#include <optional>

#include "common/app/core_summaries.h"
#include "common/app/process_driver.h"
#include "common/clock/time_grid.h"
#include "common/node/node_core.h"
#include "common/util/log_file.h"

namespace drhc {

struct NodeOptions {
  double duration_s = 0.0;  // 0: until SIGINT/SIGTERM
  std::string log_path = "node.csv";
  // Global time (s) at which the node stops: the scenario's end when the
  // clock master counts experiment time from 0 (clock_master --zero-in).
  std::optional<double> end_s;
  // `clock: leader`: this node is the fleet's time source, global t = 0 this
  // many seconds after it starts (as clock_master --zero-in).
  std::optional<double> serve_time_zero_in_s;
};

// The first step time after t (floor division: t is negative before the
// experiment's zero).
inline std::int64_t NextStepAfter(std::int64_t t, std::int64_t period_us) {
  return FloorDiv(t, period_us) * period_us + period_us;
}

// step(t_s, now, outbox) at every step time t_s = k·δ ≥ 0, on a 1 ms timer
// the first time it finds t_s passed (a late step is replaced by the latest
// one due); stops the loop at opt.end_s. The node's and the centralized
// controller's schedule.
inline void EveryStep(ProcessDriver& driver, std::int64_t period_us, const NodeOptions& opt,
                      std::function<void(std::int64_t, std::int64_t, Outbox*)> step) {
  driver.Every(std::chrono::milliseconds(1),
               [&driver, period_us, end_s = opt.end_s, step = std::move(step),
                next_step = std::optional<std::int64_t>()](std::int64_t now, Outbox* out) mutable {
                 if (!next_step) next_step = NextStepAfter(now, period_us);
                 if (now < *next_step) return;
                 const std::int64_t t_s = *next_step;
                 next_step = NextStepAfter(now, period_us);
                 if (end_s && t_s >= std::llround(*end_s * 1e6)) return driver.loop.Stop();
                 if (t_s < 0) return;  // the experiment starts at global t = 0
                 step(t_s, now, out);
               });
}

// The process clock's error bound now (µs, capped at 1e6 for the wire).
inline float SyncErrorUs(ProcessDriver& driver) {
  const double e = driver.clock.ErrorBoundUs(net::MonotonicNowUs());
  return static_cast<float>(std::min(e, 1e6));
}

template <class Model>
int RunNode(const TestbedConfig& testbed, NodeConfig cfg, const NodeOptions& opt) {
  const int id = cfg.me.id;
  const std::string& bind = testbed.vision.nodes.at(id);  // LoadScenario checked it exists
  ProcessDriver driver(testbed, bind, static_cast<std::uint16_t>(id), WhenUnsynced::kWait,
                       SiblingLog(opt.log_path, "_link"));
  std::optional<std::int64_t> time_offset_us;
  if (opt.serve_time_zero_in_s) {
    time_offset_us = -net::MonotonicNowUs() - std::llround(*opt.serve_time_zero_in_s * 1e6);
    driver.clock.ServeTime(*time_offset_us);
    std::cout << "node " << id << ": serving global time, global_minus_monotonic_us "
              << *time_offset_us << std::endl;
  }
  std::ofstream log = OpenLog(opt.log_path);
  std::ofstream rx_log = OpenLog(SiblingLog(opt.log_path, "_rx"));
  std::ofstream plan_log = OpenLog(SiblingLog(opt.log_path, "_plan"));
  NodeCore<Model> core(std::move(cfg), &log, &rx_log, &plan_log);
  driver.Receive([&](const Arrival& a) { core.OnMessage(a); });
  // Neighbour watchdog: state changes are printed as they happen (10 ms
  // resolution), not only at step times.
  driver.Every(std::chrono::microseconds(kNeighbourWatchdogUs), [&](std::int64_t now, Outbox* out) {
    for (const std::string& line : core.Changes(now)) std::cout << line << std::endl;
    *out = core.RepeatDue(now);
  });
  EveryStep(driver, core.period_us(), opt, [&](std::int64_t t_s, std::int64_t now, Outbox* out) {
    auto step = core.Step(t_s, now, [&](const StepResult&) {
      return driver.clock.GlobalNow().value_or(now);
    });
    if (!step) return;
    step->status.sync_error_us = SyncErrorUs(driver);
    *out = core.Route(*step);
    log.flush();  // a killed node keeps every step it made
  });
  const FleetVehicle& me = core.vehicle();
  std::cout << "node " << id << ": " << ToString(me.model) << ' ' << ToString(me.role)
            << (me.simulated ? " (simulated)" : "") << " on " << bind << std::endl;
  driver.Run(opt.duration_s);
  log.flush();
  rx_log.flush();
  plan_log.flush();
  const NodeSummary s = core.summary();
  std::cout << NodeSummaryLines(s, driver.ep.decode_stats()) << std::flush;
  nlohmann::json summary = NodeSummaryJson(s, driver.ep.decode_stats());
  summary.update(DriverJson(driver));
  if (time_offset_us) {
    // As clock_master.summary.json: a same-host run measures sync error with it.
    summary["time_source"] = {{"global_minus_monotonic_us", *time_offset_us},
                              {"requests_answered", driver.clock.answered()}};
  }
  WriteSummary(SummaryPath(opt.log_path, "node_" + std::to_string(id)), summary);
  return driver.ExitCode();
}

}  // namespace drhc
