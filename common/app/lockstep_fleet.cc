#include "common/app/lockstep_fleet.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <variant>

#include "common/app/core_summaries.h"
#include "common/link/seeded_network.h"
#include "common/node/central_core.h"
#include "common/node/node_core.h"
#include "common/testbed/plant_core.h"
#include "common/testbed/radio_core.h"
#include "common/testbed/vision_core.h"

namespace drhc {
namespace {

template <class M>
using NodePtr = std::unique_ptr<NodeCore<M>>;
using AnyNode = std::variant<NodePtr<WheeledModel>, NodePtr<HovercraftModel>, NodePtr<AngleModel>>;
template <class M>
using CentralPtr = std::unique_ptr<CentralCore<M>>;
using AnyCentral = std::variant<std::monostate, CentralPtr<WheeledModel>, CentralPtr<HovercraftModel>>;

// The centralized controller of a fleet.mode: centralized run, scheduled as
// a node is (due, busy_until), with its compute time measured: a joint solve
// has no fitted compute model, and its growth with the fleet is the point.
struct LockstepCentral {
  AnyCentral core;
  std::optional<std::int64_t> due;
  std::int64_t busy_until = INT64_MIN;
  int first_id = 0;  // the party its Commands leave from
};

struct LockstepNode {
  std::unique_ptr<std::ofstream> log, rx_log, plan_log, out;
  AnyNode core;
  std::int64_t accepted = 0;  // datagrams delivered to it
  // As a process's loop: a step falls due at each k·δ, but runs only once
  // the previous solve has ended (busy_until); a step that waited longer
  // than a period is replaced by the latest one due (and counted missed).
  std::optional<std::int64_t> due;
  std::int64_t busy_until = INT64_MIN;
  // The modeled compute time of a step: base + per iteration (by backend).
  double compute_base_s = 0.0, compute_per_iteration_s = 0.0;
};

std::ofstream Open(const std::filesystem::path& p) {
  std::ofstream f(p);
  if (!f) throw std::runtime_error("lockstep: cannot write " + p.string());
  f.precision(9);
  return f;
}

}  // namespace

LockstepResult RunLockstepFleet(const Scenario& scenario, const std::string& out_dir,
                                double end_s) {
  const auto wall_start = std::chrono::steady_clock::now();
  // Ipopt without its wall-clock budget (max_iterations still bounds it).
  Scenario sc = scenario;
  for (FleetVehicle& v : sc.vehicles) v.controller.solver.time_budget_s = 0.0;
  const TestbedConfig& cfg = sc.testbed;
  const LockstepSettings& ls = sc.lockstep;
  const std::filesystem::path dir(out_dir);
  std::filesystem::create_directories(dir);
  auto log_path = [&](const std::string& configured, const char* fallback) {
    return dir / std::filesystem::path(configured.empty() ? fallback : configured).filename();
  };
  std::ofstream plant_log = Open(log_path(cfg.plant.log, "plant.csv"));
  std::ofstream vision_log = Open(log_path(cfg.vision.log, "vision.csv"));
  const std::filesystem::path radio_path = log_path(cfg.radio.log, "radio.csv");
  std::ofstream radio_log = Open(radio_path);
  std::ofstream commands_log = Open(SiblingLog(radio_path.string(), "_commands"));

  // What the link faults did, when the scenario has any.
  std::ofstream link_log;
  if (cfg.link_faults.active()) {
    link_log = Open(dir / "link.csv");
    link_log << kLinkLogHeader << '\n';
  }

  LockstepResult result;
  SeededNetwork net(ls.network_delay_min_s, ls.network_delay_max_s,
                    sc.seed * 0x9E3779B97F4A7C15ULL + 17, cfg.link_faults,
                    cfg.link_faults.active() ? &link_log : nullptr);
  PlantCore plant(cfg, &plant_log);
  VisionCore vision(cfg, &vision_log);
  RadioCore radio(cfg, &radio_log, &commands_log);

  std::map<int, LockstepNode> nodes;
  LockstepCentral central;
  const bool centralized = sc.mode == FleetMode::kCentralized;
  for (const FleetVehicle& v : sc.vehicles) {
    LockstepNode& n = nodes[v.id];
    const std::string name = "node_" + std::to_string(v.id);
    n.log = std::make_unique<std::ofstream>(Open(dir / (name + ".csv")));
    n.rx_log = std::make_unique<std::ofstream>(Open(dir / (name + "_rx.csv")));
    n.plan_log = std::make_unique<std::ofstream>(Open(dir / (name + "_plan.csv")));
    n.out = std::make_unique<std::ofstream>(Open(dir / (name + ".out")));
    const bool dense = v.controller.solver.backend == SolverBackend::kDenseLm;
    n.compute_base_s = dense ? ls.dense_compute_base_s : ls.compute_base_s;
    n.compute_per_iteration_s = dense ? ls.dense_compute_per_iteration_s : ls.compute_per_iteration_s;
    if (centralized) {
      *n.rx_log << kNodeRxLogHeader << '\n';  // no StatePlans: the header only
      continue;
    }
    VisitNodeModel(v.model, [&]<class M>(std::type_identity<M>) {
      auto core = std::make_unique<NodeCore<M>>(NodeConfigOf(sc, v.id), n.log.get(),
                                                n.rx_log.get(), n.plan_log.get());
      // The wall time of a virtual-time run says nothing about the run and is
      // not reproducible: the node logs the modeled compute time.
      core->LogComputeTimeAsSolveTime();
      n.core = std::move(core);
    });
  }

  if (centralized) {
    std::vector<NodeConfig> configs;
    std::vector<std::ostream*> logs, plan_logs;
    for (const FleetVehicle& v : sc.vehicles) {
      configs.push_back(NodeConfigOf(sc, v.id));
      logs.push_back(nodes.at(v.id).log.get());
      plan_logs.push_back(nodes.at(v.id).plan_log.get());
    }
    central.first_id = sc.vehicles.front().id;
    if (sc.vehicles.front().model == ModelKind::kWheeled) {
      central.core = std::make_unique<CentralCore<WheeledModel>>(configs, logs, plan_logs);
    } else {
      central.core = std::make_unique<CentralCore<HovercraftModel>>(configs, logs, plan_logs);
    }
  }
  // Every vehicle's node core: its own, or its place in the central core.
  const auto each_node = [&](const auto& fn) {
    if (centralized) {
      std::visit(
          [&](auto& c) {
            if constexpr (!std::is_same_v<std::decay_t<decltype(c)>, std::monostate>) {
              for (int m = 0; m < c->size(); ++m) fn(sc.vehicles[m].id, c->node(m));
            }
          },
          central.core);
      return;
    }
    for (auto& entry : nodes) {
      std::visit([&](auto& core) { fn(entry.first, *core); }, entry.second.core);
    }
  };

  // The link: envelopes from one party, in the order it emitted them.
  const auto send = [&](const Party& from, Outbox&& box) {
    for (Envelope& e : box) {
      if (e.to.kind == Party::Kind::kNode && !nodes.count(e.to.node)) continue;
      if (e.to.kind == Party::Kind::kViewer) continue;  // no viewer in virtual time
      net.Send(from, std::move(e));
    }
  };
  const auto deliver = [&](const Datagram& d) {
    ++result.datagrams;
    const Arrival a{d.payload, d.sent_us, d.at_us, 0, d.from};
    switch (d.to.kind) {
      case Party::Kind::kPlant:
        return plant.OnMessage(a);
      case Party::Kind::kVision:
        return vision.OnMessage(a);
      case Party::Kind::kRadio:
        return radio.OnMessage(a);
      case Party::Kind::kViewer:
        return;
      case Party::Kind::kNode:
        break;
    }
    LockstepNode& n = nodes.at(d.to.node);
    ++n.accepted;
    if (centralized) {
      std::visit(
          [&](auto& c) {
            if constexpr (!std::is_same_v<std::decay_t<decltype(c)>, std::monostate>) c->OnMessage(a);
          },
          central.core);
      return;
    }
    std::visit([&](auto& core) { core->OnMessage(a); }, n.core);
  };

  const std::int64_t step_us = plant.step_us();
  const std::int64_t frame_us = radio.frame_period_us(), phase_us = radio.frame_phase_us();
  const std::int64_t period_us = std::llround(sc.rhc.period_s * 1e6);
  const std::int64_t truth_us =
      std::max<std::int64_t>(1, std::llround(1e6 / cfg.plant.truth_hz) / step_us) * step_us;
  const std::int64_t end_us = std::llround(end_s * 1e6);
  // Every periodic event must fall on a plant step.
  for (const auto& [name, us] : {std::pair{"radio frame", frame_us},
                                 {"radio frame phase", phase_us},
                                 {"control period", period_us},
                                 {"truth period", truth_us},
                                 {"neighbour watchdog", kNeighbourWatchdogUs}}) {
    if (us % step_us != 0) {
      throw std::runtime_error("lockstep: the " + std::string(name) + " (" + std::to_string(us) +
                               " µs) is not a multiple of the plant step (" +
                               std::to_string(step_us) + " µs)");
    }
  }
  std::int64_t t = std::llround(ls.start_s * 1e6 / static_cast<double>(step_us)) * step_us;
  while (t < end_us) {
    while (const auto d = net.Due(t)) deliver(*d);
    if ((t - phase_us) % frame_us == 0) {
      Outbox box;
      radio.Tick(CoreTime::Exact(t), &box);
      send(Party::Radio(), std::move(box));
    }
    if (centralized) {
      if (t >= 0 && t % period_us == 0) central.due = t;
      std::visit(
          [&](auto& c) {
            if constexpr (!std::is_same_v<std::decay_t<decltype(c)>, std::monostate>) {
              // Before t = 0 (the vehicles at rest under neutral), once every
              // vehicle has a state: the first step's joint problem solved
              // ahead, untimed, as a controller prepares before the run starts.
              if (t < -period_us && t % period_us == 0) c->Prime(0);
              if (!central.due || t < central.busy_until) return;
              const std::int64_t t_s = *central.due;
              central.due.reset();
              Outbox box = c->Step(t_s, t, [&](const StepResult& r) {
                result.wall_solve_ms.push_back(r.solve.solve_time_s * 1e3);
                central.busy_until =
                    t + std::max<std::int64_t>(1, std::llround(r.solve.solve_time_s * 1e6));
                return central.busy_until;
              });
              send(Party::Node(central.first_id), std::move(box));
            }
          },
          central.core);
    }
    for (auto& entry : nodes) {  // not a structured binding: lambdas capture these
      if (centralized) break;
      const int id = entry.first;
      LockstepNode& n = entry.second;
      if (t >= 0 && t % period_us == 0) n.due = t;
      if (!n.due || t < n.busy_until) continue;
      const std::int64_t t_s = *n.due;
      n.due.reset();
      std::visit(
          [&](auto& core) {
            const auto out = core->Step(t_s, t, [&](const StepResult& r) {
              result.wall_solve_ms.push_back(r.solve.solve_time_s * 1e3);
              n.busy_until = t + std::llround((n.compute_base_s +
                                               n.compute_per_iteration_s * r.solve.iterations) *
                                              1e6);
              return n.busy_until;
            });
            if (out) send(Party::Node(id), core->Route(*out));
          },
          n.core);
    }
    if (t >= 0 && t % kNeighbourWatchdogUs == 0) {  // the neighbour watchdog, as the node's
      each_node([&](int id, auto& core) {
        for (const std::string& line : core.Changes(t)) *nodes.at(id).out << line << '\n';
        if (Outbox box = core.RepeatDue(t); !box.empty()) send(Party::Node(id), std::move(box));
      });
    }
    Outbox truth;
    plant.Step(t, &truth);
    send(Party::Plant(), std::move(truth));
    t += step_us;
    Outbox frames;
    vision.Tick(t, &frames);
    send(Party::Vision(), std::move(frames));
  }
  result.radio_lost = radio.frames_lost();
  each_node([&](int id, auto& core) {
    LockstepNode& n = nodes.at(id);
    const NodeSummary s = core.summary();
    wire::DecodeStats counts;
    counts.accepted = n.accepted;
    *n.out << NodeSummaryLines(s, counts);
    WriteSummary(dir / ("node_" + std::to_string(id) + ".summary.json"), NodeSummaryJson(s, counts));
    result.steps += s.steps;
    result.missed += s.missed;
  });
  WriteSummary(dir / "plant_sim.summary.json", PlantSummaryJson(plant));
  WriteSummary(dir / "vision_emulator.summary.json", VisionSummaryJson(vision));
  WriteSummary(dir / "radio_bridge.summary.json", RadioSummaryJson(radio));
  if (net.faults_active()) {
    WriteSummary(dir / "link_faults.summary.json", LinkFaultsJson(net.fault_counts()));
  }
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::vector<std::ofstream*> logs = {&plant_log, &vision_log, &radio_log, &commands_log};
  if (net.faults_active()) logs.push_back(&link_log);
  for (auto& [id, n] : nodes) {
    logs.insert(logs.end(), {n.log.get(), n.rx_log.get(), n.plan_log.get(), n.out.get()});
  }
  for (std::ofstream* f : logs) {
    f->flush();
    if (!*f) throw std::runtime_error("lockstep: a log could not be written in " + out_dir);
  }
  return result;
}

}  // namespace drhc
