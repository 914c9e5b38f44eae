// The centralized controller's Asio driver (node --central): the process
// wiring (ProcessDriver) around CentralCore (common/node/central_core.h).
//
// It is every vehicle's node at once: it binds every vehicle's node address
// (the first vehicle's is its main endpoint, which syncs the clock; the
// others speak as their vehicle, AlsoSpeakAs), so the camera, the plant and
// the radio see the addresses and sender ids they would see from the nodes.
// Before global t = 0 it solves the first step's joint problem ahead
// (CentralCore::Prime), or, restarted mid-run, at its first step (skipping
// the steps that solve overruns); every δ from t = 0 it runs one joint step and sends
// every vehicle's Command as soon as the joint solve ends. Beside LOG (the folder of --log),
// node_ID.csv and node_ID.summary.json for each vehicle as a node writes
// them (every row carries the joint step's time), node_ID_rx.csv with its
// header only (no StatePlans), and central.summary.json (the driver's
// datagrams on the main endpoint, sync and link faults). Exits 3 if it lost sync or never had it.
#pragma once

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <vector>

#include "common/app/node_driver.h"
#include "common/config/scenario.h"
#include "common/node/central_core.h"
#include "common/util/log_file.h"

namespace drhc {

// The solve ahead of step t_s (µs), on the process's output.
template <class Model>
void PrintPrime(const CentralCore<Model>& core, std::int64_t t_s) {
  const SolveResult* r = core.primed_solve();
  if (!r) return;
  std::cout << "central: step t = " << t_s * 1e-6 << " s solved ahead: " << ToString(r->status)
            << " in " << r->iterations << " iterations, " << r->solve_time_s * 1e3 << " ms"
            << std::endl;
}

template <class Model>
int RunCentral(const Scenario& sc, const NodeOptions& opt) {
  const std::filesystem::path dir = std::filesystem::path(opt.log_path).parent_path();
  const FleetVehicle& first = sc.vehicles.front();
  ProcessDriver driver(sc.testbed, sc.testbed.vision.nodes.at(first.id),
                       static_cast<std::uint16_t>(first.id), WhenUnsynced::kWait,
                       SiblingLog(opt.log_path, "_link"));
  std::vector<std::unique_ptr<std::ofstream>> logs;
  std::vector<std::ostream*> log_ptrs, plan_ptrs;
  std::vector<NodeConfig> configs;
  for (const FleetVehicle& v : sc.vehicles) {
    if (v.id != first.id) {
      driver.AlsoSpeakAs(sc.testbed.vision.nodes.at(v.id), static_cast<std::uint16_t>(v.id));
    }
    const std::filesystem::path log = dir / ("node_" + std::to_string(v.id) + ".csv");
    logs.push_back(std::make_unique<std::ofstream>(OpenLog(log.string())));
    log_ptrs.push_back(logs.back().get());
    logs.push_back(std::make_unique<std::ofstream>(OpenLog(SiblingLog(log.string(), "_plan"))));
    plan_ptrs.push_back(logs.back().get());
    std::ofstream rx = OpenLog((dir / ("node_" + std::to_string(v.id) + "_rx.csv")).string());
    LogHeader(rx, kNodeRxLogHeader);
    configs.push_back(NodeConfigOf(sc, v.id));
  }
  CentralCore<Model> core(configs, log_ptrs, plan_ptrs);
  driver.Receive([&](const Arrival& a) { core.OnMessage(a); });
  driver.Every(std::chrono::microseconds(kNeighbourWatchdogUs), [&](std::int64_t now, Outbox* out) {
    // The first step's joint problem solved ahead while the vehicles wait
    // (CentralCore::Prime): at least a period before t = 0, so that its
    // cold solve ends before the first step is due.
    if (now < -core.period_us() && core.Prime(0)) PrintPrime(core, 0);
    for (int m = 0; m < core.size(); ++m) {
      for (const std::string& line : core.node(m).Changes(now)) std::cout << line << std::endl;
      for (Envelope& e : core.node(m).RepeatDue(now)) out->push_back(std::move(e));
    }
  });
  EveryStep(driver, core.period_us(), opt, [&](std::int64_t t_s, std::int64_t now, Outbox* out) {
    // Not primed before t = 0 (a controller restarted mid-run, or one that
    // synced late): prime now instead of a cold first step. The cold solve
    // can take periods (217 ms at 48 vehicles); the steps it overran are
    // skipped, and the first after it re-solves from it, on time.
    if (!core.stepped() && core.Prime(t_s)) {
      PrintPrime(core, t_s);
      core.SkipStepsBefore(NextStepAfter(driver.clock.GlobalNow().value_or(now), core.period_us()));
    }
    *out = core.Step(t_s, now, [&](const StepResult&) {
      return driver.clock.GlobalNow().value_or(now);
    });
    for (Envelope& e : *out) {
      if (auto* st = std::get_if<wire::NodeStatus>(&e.payload)) st->sync_error_us = SyncErrorUs(driver);
    }
    for (auto& log : logs) log->flush();  // a killed controller keeps every step it made
  });
  std::cout << "central: " << core.size() << ' ' << ToString(first.model)
            << " vehicles on one joint problem, on " << sc.testbed.vision.nodes.at(first.id)
            << " and every vehicle's node address" << std::endl;
  driver.Run(opt.duration_s);
  wire::DecodeStats none;
  for (auto& log : logs) log->flush();
  for (int m = 0; m < core.size(); ++m) {
    const NodeSummary s = core.node(m).summary();
    WriteSummary(dir / ("node_" + std::to_string(s.vehicle) + ".summary.json"),
                 NodeSummaryJson(s, none));
  }
  nlohmann::json summary = DriverJson(driver);
  summary["vehicles"] = core.size();
  WriteSummary(SummaryPath(opt.log_path, "central"), summary);
  return driver.ExitCode();
}

}  // namespace drhc
