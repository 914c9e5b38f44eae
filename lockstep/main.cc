// lockstep: runs a scenario in one process in virtual time with the
// testbed's components and the nodes' step (common/sim/lockstep_fleet.h),
// writing the same logs as a process run into a folder; or one of the
// foundation's in-process closed-loop cases (--case), with its step log
// (CSV) and a summary (metrics.txt).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <optional>
#include <string>

#include "common/config/scenario.h"
#include "common/util/cli.h"
#include "common/sim/cases.h"
#include "common/app/lockstep_fleet.h"
#include "common/sim/metrics.h"
#include "common/util/percentile.h"

namespace {

constexpr const char* kUsage =
    "usage: lockstep --scenario FILE --out DIR [--end T]\n"
    "  Runs FILE (its duration_s, or until global time T s) and writes the logs of\n"
    "  every process into DIR.\n"
    "       lockstep --case NAME [--out DIR] [--seed N] [--duration S] [--flat]\n"
    "                [--angle-mode lateral|literal|frozen] [--fixed-delay S]\n"
    "  NAME: angle_regulation | wheeled_circle | hovercraft_obstacle\n"
    "  Writes DIR/closed_loop.csv and DIR/metrics.txt (DIR defaults to .).\n";

int Fail(const std::string& msg) {
  std::cerr << "lockstep: " << msg << "\n" << kUsage;
  return 2;
}

int RunScenario(const std::string& path, const std::string& out_dir, std::optional<double> end_s) {
  using namespace drhc;
  Scenario sc;
  try {
    sc = LoadScenario(path);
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
              << "lockstep: Ipopt wall time per step on this machine: p50 " << pct(0.5)
              << " ms, p99 " << pct(0.99) << " ms (the run itself used the modeled t_c)\n";
    std::ofstream w(std::filesystem::path(out_dir) / "wall_clock.yaml");
    w << "# Ipopt's wall time per step during the lockstep run (not reproducible;\n"
         "# the run used the modeled compute time, logged as solve_ms)\n"
      << "run_s: " << r.wall_s << "\nsolve_ms: {p50: " << pct(0.5) << ", p99: " << pct(0.99)
      << ", max: " << pct(1.0) << "}\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "lockstep: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace drhc;
  std::string name, out_dir = ".", scenario_path;
  std::optional<double> end_s;
  CaseOptions opt;
  try {
    cli::Args args(argc, argv);
    while (args.Next()) {
      const std::string a = args.flag();
      if (a == "--help" || a == "-h") {
        std::cout << kUsage;
        return 0;
      } else if (a == "--scenario") {
        scenario_path = args.Value();
      } else if (a == "--end") {
        end_s = cli::Number(a, args.Value());
        if (!(*end_s > 0)) throw std::invalid_argument("--end must be > 0");
      } else if (a == "--case") {
        name = args.Value();
      } else if (a == "--out") {
        out_dir = args.Value();
      } else if (a == "--seed") {
        const double seed = cli::Number(a, args.Value());
        if (seed < 0 || seed != std::floor(seed)) {
          throw std::invalid_argument("--seed needs a non-negative integer");
        }
        opt.seed = static_cast<std::uint64_t>(seed);
      } else if (a == "--duration") {
        opt.duration_s = cli::Number(a, args.Value());
        if (!(opt.duration_s > 0)) throw std::invalid_argument("--duration must be > 0");
      } else if (a == "--flat") {
        opt.flat = true;
      } else if (a == "--fixed-delay") {
        opt.measured_compute_delay = false;
        opt.fixed_compute_delay_s = cli::Number(a, args.Value());
        if (opt.fixed_compute_delay_s < 0)
          throw std::invalid_argument("--fixed-delay must be >= 0");
      } else if (a == "--angle-mode") {
        const std::string m = args.Value();
        if (m == "lateral")
          opt.angle_mode = DesiredAngleMode::kLateral;
        else if (m == "literal")
          opt.angle_mode = DesiredAngleMode::kLiteral;
        else if (m == "frozen")
          opt.angle_mode = DesiredAngleMode::kFrozen;
        else
          throw std::invalid_argument("unknown --angle-mode '" + m + "'");
      } else {
        throw std::invalid_argument("unknown argument '" + a + "'");
      }
    }
  } catch (const std::exception& e) {
    return Fail(e.what());
  }
  if (!scenario_path.empty()) return RunScenario(scenario_path, out_dir, end_s);
  if (name.empty()) return Fail("--case or --scenario is required");

  CaseResult result;
  PositionIndex pos{0, 1};
  double window_start = 0.0;
  if (name == "angle_regulation") {
    result = RunAngleRegulation(opt);
    pos = {AngleModel::kTheta, AngleModel::kTheta};
  } else if (name == "wheeled_circle") {
    result = RunWheeledCircle(opt);
    window_start = (opt.duration_s > 0 ? opt.duration_s : 30.0) - 10.0;
  } else if (name == "hovercraft_obstacle") {
    result = RunHovercraftObstacle(opt);
    pos = {HovercraftModel::kX, HovercraftModel::kY};
  } else {
    return Fail("unknown case '" + name + "'");
  }

  std::filesystem::create_directories(out_dir);
  const std::filesystem::path csv = std::filesystem::path(out_dir) / "closed_loop.csv";
  std::ofstream f(csv);
  WriteCsv(result.log, f);
  f.close();
  if (!f) {
    std::cerr << "lockstep: could not write " << csv << "\n";
    return 1;
  }
  const RunMetrics m = ComputeMetrics(result.log, pos, window_start, result.obstacles);
  // The angle example has no positions: its figure of merit is the angle error.
  double max_angle_error_after_5s = 0.0;
  for (const StepRecord& s : result.log.steps) {
    if (name == "angle_regulation" && s.t_s >= 5.0) {
      max_angle_error_after_5s = std::max(max_angle_error_after_5s,
                                          std::abs(s.x[AngleModel::kTheta] - std::numbers::pi / 2));
    }
  }
  std::ofstream mf(std::filesystem::path(out_dir) / "metrics.txt");
  auto print = [&](std::ostream& o) {
    o << "case " << name << "\n"
      << "steps " << result.log.steps.size() << "\n";
    if (name == "angle_regulation") {
      o << "max_angle_error_after_5s_rad " << max_angle_error_after_5s << "\n";
    } else {
      o << "tracking_rms_m " << m.tracking_rms_m << "\n"
        << "tracking_rms_window_m " << m.tracking_rms_window_m << " (from t = " << window_start
        << " s)\n"
        << "final_tracking_error_m " << m.final_tracking_error_m << "\n"
        << "min_obstacle_clearance_m " << m.min_obstacle_clearance_m << "\n";
    }
    o << "solve_ms p50 " << m.solve_ms_p50 << " p99 " << m.solve_ms_p99 << " max " << m.solve_ms_max
      << "\n"
      << "unusable_solves " << m.unusable_solves << "\n";
  };
  print(mf);
  print(std::cout);
  std::cout << "wrote " << csv.string() << "\n";
  return 0;
}
