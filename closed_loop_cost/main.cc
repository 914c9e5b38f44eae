// closed_loop_cost: the closed-loop cost of a run folder's ground truth
// (common/app/closed_loop_cost.h) as JSON on stdout; scripts/runreport.py
// puts it into metrics.json as closed_loop_cost.
//
//   closed_loop_cost --scenario RUN/scenario.yaml --plant RUN/plant.csv
//                    [--from S] [--to S]
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "common/app/closed_loop_cost.h"
#include "common/util/cli.h"

namespace {

constexpr const char* kUsage =
    "usage: closed_loop_cost --scenario FILE --plant PLANT_CSV [--from S] [--to S]\n"
    "  Every fleet vehicle's cost functional on the plant log's ground truth over\n"
    "  [S_from, S_to] (default 0 to the scenario's duration_s), as JSON.\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace drhc;
  std::string scenario, plant;
  double from_s = 0.0;
  std::optional<double> to_s;
  try {
    cli::Args args(argc, argv);
    while (args.Next()) {
      const std::string a = args.flag();
      if (a == "--help" || a == "-h") {
        std::cout << kUsage;
        return 0;
      } else if (a == "--scenario") {
        scenario = args.Value();
      } else if (a == "--plant") {
        plant = args.Value();
      } else if (a == "--from") {
        from_s = cli::Number(a, args.Value());
      } else if (a == "--to") {
        to_s = cli::Number(a, args.Value());
      } else {
        throw std::invalid_argument("unknown argument '" + a + "'");
      }
    }
    if (scenario.empty()) throw std::invalid_argument("--scenario is required");
    if (plant.empty()) throw std::invalid_argument("--plant is required");
  } catch (const std::exception& e) {
    std::cerr << "closed_loop_cost: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    const Scenario sc = LoadScenario(scenario);
    const ClosedLoopCost c =
        EvaluateClosedLoopCost(sc, ReadPlantLog(sc, plant), from_s, to_s.value_or(sc.duration_s));
    nlohmann::json j;
    j["total"] = c.total;
    j["beyond_thesis"] = c.beyond_thesis;
    j["from_s"] = c.from_s;
    j["to_s"] = c.to_s;
    for (const auto& [id, v] : c.by_vehicle) j["by_vehicle"][std::to_string(id)] = v;
    for (const auto& [term, v] : c.by_term) j["by_term"][term] = v;
    std::cout << j.dump(1) << '\n';
  } catch (const std::exception& e) {
    std::cerr << "closed_loop_cost: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
