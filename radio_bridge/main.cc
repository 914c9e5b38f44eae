// radio_bridge: the D/A board and FM transmitter (common/testbed/
// radio_core.h). Plays out each vehicle's Command at the radio frame rate,
// fails safe to neutral, and sends the applied voltages to plant_sim across
// the seeded FM link; logs every frame (LOG) and every Command
// (LOG_commands), and at its end writes radio_bridge.summary.json beside
// its log. Exits 3 if it lost sync or never synced.
//
//   radio_bridge --config FILE [--duration S]
#include <fstream>
#include <iostream>

#include "common/app/process_driver.h"
#include "common/app/core_summaries.h"
#include "common/app/testbed_args.h"
#include "common/testbed/radio_core.h"
#include "common/util/log_file.h"

int main(int argc, char** argv) {
  using namespace drhc;
  TestbedArgs args;
  if (const auto rc = ParseTestbedArgs(argc, argv, "radio_bridge", &args)) return *rc;
  const TestbedConfig& cfg = args.config;
  int rc = 0;
  try {
    ProcessDriver driver(cfg, cfg.radio.address, kRadioBridgeSender, WhenUnsynced::kHoldover,
                         SiblingLog(cfg.radio.log, "_link"));
    std::ofstream frames = OpenLog(cfg.radio.log);
    std::ofstream commands = OpenLog(SiblingLog(cfg.radio.log, "_commands"));
    RadioCore core(cfg, &frames, &commands);
    driver.Receive([&](const Arrival& a) { core.OnMessage(a); });
    // Before the first sync nothing is sent (the plant's receivers hold
    // neutral); after a loss of sync every channel sends neutral. The frames
    // fall on lockstep's grid of global time.
    driver.OnGlobalGrid(core.frame_period_us(), core.frame_phase_us(),
                        [&](const CoreTime& now, Outbox* out) { core.Tick(now, out); });
    std::cout << "radio_bridge: " << core.channels() << " channels on " << cfg.radio.address
              << std::endl;
    driver.Run(args.duration_s);
    frames.flush();
    commands.flush();
    nlohmann::json summary = RadioSummaryJson(core);
    summary.update(DriverJson(driver));
    WriteSummary(SummaryPath(cfg.radio.log, "radio_bridge"), summary);
    rc = driver.ExitCode();
  } catch (const std::exception& e) {
    std::cerr << "radio_bridge: " << e.what() << "\n";
    return 1;
  }
  return rc;
}
