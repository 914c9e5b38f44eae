// node: the receding-horizon controller of one vehicle as a process
// (common/app/node_driver.h). Reads the whole scenario, validates it, and
// runs the vehicle's model, role and controller from it.
//
//   node --scenario FILE --vehicle ID [--duration S] [--end T] [--log FILE]
//        [--no-delay-compensation] [--append-logs] [--set KEY=VALUE ...]
//   node --scenario FILE --central [--duration S] [--end T] [--log DIR/central.csv]
//        the centralized controller of the whole fleet (fleet.mode: centralized;
//        common/app/central_driver.h)
//   node --scenario FILE --check            validate the scenario and exit
//   node --scenario FILE --print-resolved   the scenario in long form (YAML)
//   node --scenario FILE --print-facts      its facts for the launcher (YAML)
#include <iostream>

#include "common/app/central_driver.h"
#include "common/app/node_driver.h"
#include "common/config/scenario.h"
#include "common/config/scenario_facts.h"
#include "common/util/cli.h"
#include "common/util/log_file.h"

namespace {
constexpr const char* kUsage =
    "usage: node --scenario FILE --vehicle ID [--duration S] [--end T] [--log FILE]\n"
    "            [--no-delay-compensation] [--append-logs] [--set KEY=VALUE ...]\n"
    "       node --scenario FILE --central [--duration S] [--end T] [--log DIR/central.csv]\n"
    "  --duration S: stop after S s of wall time; --end T: stop at global time T s\n"
    "  --zero-in S: with clock: leader, the leader's node (the time source) puts global\n"
    "       t = 0 S s after its start\n"
    "  --central: the whole fleet's centralized controller (fleet.mode: centralized)\n"
    "  --append-logs: a restarted life, its logs go on after the earlier life's\n"
    "       node --scenario FILE [--set KEY=VALUE ...] --check | --print-resolved |\n"
    "            --print-facts\n";
}

int main(int argc, char** argv) {
  using namespace drhc;
  std::string scenario_path;
  int vehicle = -1;
  bool check = false, print = false, facts = false, no_compensation = false, central = false;
  std::vector<std::string> overrides;
  NodeOptions opt;
  try {
    cli::Args a(argc, argv);
    while (a.Next()) {
      const std::string f = a.flag();
      if (f == "--help" || f == "-h") {
        std::cout << kUsage;
        return 0;
      } else if (f == "--scenario" || f == "--config") {
        scenario_path = a.Value();
      } else if (f == "--vehicle") {
        vehicle = static_cast<int>(cli::Number(f, a.Value()));
      } else if (f == "--duration") {
        opt.duration_s = cli::Positive(f, a.Value());
      } else if (f == "--end") {
        opt.end_s = cli::Number(f, a.Value());
      } else if (f == "--zero-in") {
        opt.serve_time_zero_in_s = cli::Number(f, a.Value());
      } else if (f == "--log") {
        opt.log_path = a.Value();
      } else if (f == "--set") {
        overrides.push_back(a.Value());
      } else if (f == "--no-delay-compensation") {
        no_compensation = true;
      } else if (f == "--central") {
        central = true;
      } else if (f == "--append-logs") {
        AppendLogs() = true;
      } else if (f == "--check") {
        check = true;
      } else if (f == "--print-resolved") {
        print = true;
      } else if (f == "--print-facts") {
        facts = true;
      } else {
        throw std::invalid_argument("unknown argument '" + f + "'");
      }
    }
    if (scenario_path.empty()) throw std::invalid_argument("--scenario is required");
    if (central && vehicle >= 0) throw std::invalid_argument("--central runs every vehicle: no --vehicle");
    if (vehicle < 0 && !check && !print && !facts && !central) {
      throw std::invalid_argument("--vehicle (or --central) is required");
    }
  } catch (const std::exception& e) {
    std::cerr << "node: " << e.what() << "\n" << kUsage;
    return 2;
  }
  Scenario sc;
  NodeConfig cfg;
  try {
    if (print) {
      std::cout << ResolvedScenarioYaml(scenario_path, overrides) << '\n';
      return 0;
    }
    sc = LoadScenario(scenario_path, overrides);
    if (facts) {
      std::cout << ScenarioFactsYaml(sc) << '\n';
      return 0;
    }
    if (check) {
      std::cout << "node: " << scenario_path << ": " << sc.vehicles.size() << " vehicles, valid\n";
      return 0;
    }
    if (no_compensation) sc.rhc.delay_compensation = false;
    if (central && sc.mode != FleetMode::kCentralized) {
      throw std::invalid_argument(scenario_path +
                                  ": --central needs fleet.mode: centralized (it is decentralized)");
    }
    if (!central && sc.mode == FleetMode::kCentralized) {
      throw std::invalid_argument(scenario_path + ": fleet.mode is centralized: run node --central, "
                                  "not one node per vehicle");
    }
    if (!central) cfg = NodeConfigOf(sc, vehicle);
    // With clock: leader the time source's node serves global time (from
    // its start unless --zero-in); no other process may.
    const bool source = !central && sc.testbed.time_source_vehicle == vehicle;
    if (opt.serve_time_zero_in_s && !source) {
      throw std::invalid_argument("--zero-in is for the time source: the scenario's clock is " +
                                  std::string(sc.testbed.clock_from_leader()
                                                  ? "vehicle " + std::to_string(*sc.testbed.time_source_vehicle) + "'s node"
                                                  : "clock_master"));
    }
    if (source && !opt.serve_time_zero_in_s) opt.serve_time_zero_in_s = 0.0;
  } catch (const std::exception& e) {
    std::cerr << "node: " << e.what() << "\n";
    return 2;
  }
  try {
    if (central) {
      if (sc.vehicles.front().model == ModelKind::kWheeled) return RunCentral<WheeledModel>(sc, opt);
      return RunCentral<HovercraftModel>(sc, opt);
    }
    return VisitNodeModel(cfg.me.model, [&]<class M>(std::type_identity<M>) {
      return RunNode<M>(sc.testbed, std::move(cfg), opt);
    });
  } catch (const std::exception& e) {
    std::cerr << "node: " << e.what() << "\n";
    return 1;
  }
}
