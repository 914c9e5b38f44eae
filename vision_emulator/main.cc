// vision_emulator: the 25 Hz overhead camera system
// (common/testbed/vision_core.h). Takes Truth from plant_sim and sends every
// node its vehicle's Measurement, stamped with the capture time; logs every
// frame with its injected delay, and at its end writes
// vision_emulator.summary.json beside its log.
//
//   vision_emulator --config FILE [--duration S]
#include <fstream>
#include <iostream>

#include "common/app/process_driver.h"
#include "common/app/core_summaries.h"
#include "common/app/testbed_args.h"
#include "common/testbed/vision_core.h"
#include "common/util/log_file.h"

int main(int argc, char** argv) {
  using namespace drhc;
  TestbedArgs args;
  if (const auto rc = ParseTestbedArgs(argc, argv, "vision_emulator", &args)) return *rc;
  const TestbedConfig& cfg = args.config;
  int rc = 0;
  try {
    ProcessDriver driver(cfg, cfg.vision.address, kVisionEmulatorSender, WhenUnsynced::kWait,
                         SiblingLog(cfg.vision.log, "_link"));
    std::ofstream log = OpenLog(cfg.vision.log);
    VisionCore core(cfg, &log);
    driver.Receive([&](const Arrival& a) { core.OnMessage(a); });
    driver.Every(std::chrono::milliseconds(1),
                 [&](std::int64_t now, Outbox* out) { core.Tick(now, out); });
    std::cout << "vision_emulator: " << core.cameras() << " cameras on " << cfg.vision.address
              << std::endl;
    driver.Run(args.duration_s);
    log.flush();
    nlohmann::json summary = VisionSummaryJson(core);
    summary.update(DriverJson(driver));
    WriteSummary(SummaryPath(cfg.vision.log, "vision_emulator"), summary);
    rc = driver.ExitCode();
  } catch (const std::exception& e) {
    std::cerr << "vision_emulator: " << e.what() << "\n";
    return 1;
  }
  return rc;
}
