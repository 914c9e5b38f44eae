// lockstep: runs a scenario in one process in virtual time with the
// processes' cores (common/app/lockstep_fleet.h), writing the same logs and
// summaries as a process run into a folder. scripts/experiment --lockstep
// runs it and writes the report.
//
//   lockstep --scenario FILE --out DIR [--end T] [--set KEY=VALUE ...]
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

#include "common/app/lockstep_fleet.h"
#include "common/config/scenario.h"
#include "common/util/cli.h"
#include "common/util/percentile.h"

namespace {

constexpr const char* kUsage =
    "usage: lockstep --scenario FILE --out DIR [--end T] [--set KEY=VALUE ...]\n"
    "  Runs FILE (its duration_s, or until global time T s) and writes the logs of\n"
    "  every process into DIR.\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace drhc;
  std::string path, out_dir;
  std::optional<double> end_s;
  std::vector<std::string> overrides;
  try {
    cli::Args args(argc, argv);
    while (args.Next()) {
      const std::string a = args.flag();
      if (a == "--help" || a == "-h") {
        std::cout << kUsage;
        return 0;
      } else if (a == "--scenario") {
        path = args.Value();
      } else if (a == "--out") {
        out_dir = args.Value();
      } else if (a == "--end") {
        end_s = cli::Positive(a, args.Value());
      } else if (a == "--set") {
        overrides.push_back(args.Value());
      } else {
        throw std::invalid_argument("unknown argument '" + a + "'");
      }
    }
    if (path.empty()) throw std::invalid_argument("--scenario is required");
    if (out_dir.empty()) throw std::invalid_argument("--out is required");
  } catch (const std::exception& e) {
    std::cerr << "lockstep: " << e.what() << "\n" << kUsage;
    return 2;
  }
  Scenario sc;
  try {
    sc = LoadScenario(path, overrides);
  } catch (const std::exception& e) {
    std::cerr << "lockstep: " << e.what() << "\n";
    return 2;
  }
  try {
    const double end = end_s.value_or(sc.duration_s);
    const LockstepResult r = RunLockstepFleet(sc, out_dir, end);
    const auto pct = [&](double q) { return Percentile(r.wall_solve_ms, q).value_or(0.0); };
    std::cout << "lockstep: " << end << " s of " << path << " in " << r.wall_s << " s wall ("
              << end / r.wall_s << "x real time)\n"
              << "lockstep: node steps " << r.steps << ", missed deadlines " << r.missed
              << ", datagrams " << r.datagrams << ", radio frames lost " << r.radio_lost << "\n"
              << "lockstep: solver wall time per step on this machine: p50 " << pct(0.5)
              << " ms, p99 " << pct(0.99) << " ms"
              << (sc.mode == FleetMode::kCentralized
                      ? " (the centralized step's compute time is this measured one)\n"
                      : " (the run itself used the modeled t_c)\n");
    std::ofstream w(std::filesystem::path(out_dir) / "wall_clock.yaml");
    w << "# The solver's wall time per step during the lockstep run (not reproducible;\n"
      << (sc.mode == FleetMode::kCentralized
              ? "# the centralized run used it as the joint step's compute time)\n"
              : "# the run used the modeled compute time, logged as solve_ms)\n")
      << "run_s: " << r.wall_s << "\nsolve_ms: {p50: " << pct(0.5) << ", p99: " << pct(0.99)
      << ", max: " << pct(1.0) << "}\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "lockstep: " << e.what() << "\n";
    return 1;
  }
}
