// node: the receding-horizon controller of one vehicle as a process
// (node.h). Reads the whole scenario, validates it, and runs the vehicle's
// model, role and controller from it.
//
//   node --scenario FILE --vehicle ID [--duration S] [--end T] [--log FILE]
//        [--no-delay-compensation]
//   node --scenario FILE --check     validate the scenario and exit
#include <iostream>

#include "common/net/cli.h"
#include "node/node.h"

namespace {
constexpr const char* kUsage =
    "usage: node --scenario FILE --vehicle ID [--duration S] [--end T] [--log FILE]\n"
    "            [--no-delay-compensation]\n"
    "  --duration S: stop after S s of wall time; --end T: stop at global time T s\n"
    "       node --scenario FILE --check\n";
}

int main(int argc, char** argv) {
  using namespace drhc;
  std::string scenario_path;
  int vehicle = -1;
  bool check = false, no_compensation = false;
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
      } else if (f == "--log") {
        opt.log_path = a.Value();
      } else if (f == "--no-delay-compensation") {
        no_compensation = true;
      } else if (f == "--check") {
        check = true;
      } else {
        throw std::invalid_argument("unknown argument '" + f + "'");
      }
    }
    if (scenario_path.empty()) throw std::invalid_argument("--scenario is required");
    if (vehicle < 0 && !check) throw std::invalid_argument("--vehicle is required");
  } catch (const std::exception& e) {
    std::cerr << "node: " << e.what() << "\n" << kUsage;
    return 2;
  }
  Scenario sc;
  const FleetVehicle* me = nullptr;
  try {
    sc = LoadScenario(scenario_path);
    if (check) {
      std::cout << "node: " << scenario_path << ": " << sc.vehicles.size() << " vehicles, valid\n";
      return 0;
    }
    if (no_compensation) sc.rhc.delay_compensation = false;
    me = sc.Find(vehicle);
    if (!me) {
      throw std::invalid_argument(scenario_path + ": fleet.vehicles has no vehicle " +
                                  std::to_string(vehicle));
    }
  } catch (const std::exception& e) {
    std::cerr << "node: " << e.what() << "\n";
    return 2;
  }
  try {
    if (me->model == "wheeled") return RunNode<WheeledModel>(sc, *me, opt);
    // A test stand runs on the angle-only node (IsTestStand).
    if (me->model == "angle" || IsTestStand(me->model)) {
      return RunNode<AngleModel>(sc, *me, opt);
    }
    return RunNode<HovercraftModel>(sc, *me, opt);
  } catch (const std::exception& e) {
    std::cerr << "node: " << e.what() << "\n";
    return 1;
  }
}
