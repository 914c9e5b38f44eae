// plant_sim: the physical world in real time (common/testbed/plant_core.h).
// Steps every vehicle of the scenario at step_s against the clock, publishes
// Truth at truth_hz, logs ground truth, and at its end (SIGINT, SIGTERM or
// --duration) writes plant_sim.summary.json beside its log. After a loss of
// sync it runs on with the last known clock offset (flagged in the log) and
// exits 3 at its end, as it does if it never synced.
//
//   plant_sim --config FILE [--duration S]
#include <fstream>
#include <iostream>

#include "common/app/process_driver.h"
#include "common/app/core_summaries.h"
#include "common/app/testbed_args.h"
#include "common/testbed/plant_core.h"
#include "common/util/log_file.h"

int main(int argc, char** argv) {
  using namespace drhc;
  TestbedArgs args;
  if (const auto rc = ParseTestbedArgs(argc, argv, "plant_sim", &args)) return *rc;
  const TestbedConfig& cfg = args.config;
  int rc = 0;
  try {
    ProcessDriver driver(cfg, cfg.plant.address, kPlantSimSender, WhenUnsynced::kHoldover,
                         SiblingLog(cfg.plant.log, "_link"));
    std::ofstream log = OpenLog(cfg.plant.log);
    PlantCore core(cfg, &log);
    driver.Receive([&](const Arrival& a) { core.OnMessage(a); });
    driver.EveryWithTime(std::chrono::microseconds(core.step_us()),
                         [&](const CoreTime& now, Outbox* out) { core.Tick(now, out); });
    std::cout << "plant_sim: " << cfg.plant.vehicles.size() << " vehicles on " << cfg.plant.address
              << std::endl;
    driver.Run(args.duration_s);
    log.flush();
    nlohmann::json summary = PlantSummaryJson(core);
    summary.update(DriverJson(driver));
    WriteSummary(SummaryPath(cfg.plant.log, "plant_sim"), summary);
    rc = driver.ExitCode();
    std::cout << "plant_sim: steps " << core.steps() << " overruns " << core.overruns() << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "plant_sim: " << e.what() << "\n";
    return 1;
  }
  return rc;
}
