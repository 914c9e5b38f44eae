// The thinnest closed loop with real processes: clock_master, plant_sim,
// vision_emulator, radio_bridge and one node (wheeled leader on the circle
// (76)), all on loopback.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "tests/process_util.h"

namespace drhc {
namespace {

using drhc::testing::Process;
using drhc::testing::ReadCsv;
using drhc::testing::ReadFile;
using drhc::testing::TestPort;
using drhc::testing::WithTestPorts;

TEST(NodeProcessTest, WheeledLeaderTracksTheCircleThroughCameraAndRadio) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("drhc_node_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  // The committed testbed config with this test's ports and log folder.
  std::string text = WithTestPorts(ReadFile(DRHC_SCENARIO_DIR "/testbed_wheeled.yaml"));
  for (const char* log : {"plant.csv", "vision.csv", "radio.csv"}) {
    const auto at = text.find(std::string("log: ") + log);
    text.replace(at, 5 + std::string(log).size(), "log: " + (dir / log).string());
  }
  const std::string config = (dir / "testbed.yaml").string();
  std::ofstream(config) << text;
  const std::string master_address = "127.0.0.1:" + std::to_string(TestPort(0));
  Process master({DRHC_CLOCK_MASTER, "--bind", master_address, "--duration", "60"});
  Process plant({DRHC_PLANT_SIM, "--config", config, "--duration", "60"});
  Process vision({DRHC_VISION_EMULATOR, "--config", config, "--duration", "60"});
  Process radio({DRHC_RADIO_BRIDGE, "--config", config, "--duration", "60"});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::string node_log = (dir / "node.csv").string();
  Process node(
      {DRHC_NODE, "--scenario", config, "--vehicle", "1", "--duration", "20", "--log", node_log});
  ASSERT_EQ(node.Wait(std::chrono::seconds(40)), 0) << node.output();
  // Step deadlines: at most a couple missed on a busy 2-core machine.
  const auto at = node.output().find("missed ");
  ASSERT_NE(at, std::string::npos) << node.output();
  EXPECT_LE(std::stoi(node.output().substr(at + 7)), 2) << node.output();
  radio.Kill();
  vision.Kill();
  plant.Kill();
  master.Kill();
  // Tracking error of the node's own estimate against (76) over the last 8 s.
  std::vector<std::pair<double, double>> err;  // (t, |p − p_D|)
  for (const auto& r : ReadCsv(node_log)) {
    const auto num = [&r](const char* k) { return std::atof(r.at(k).c_str()); };
    err.emplace_back(num("t_s"), std::hypot(num("x") - num("ref_x"), num("y") - num("ref_y")));
  }
  ASSERT_GT(err.size(), 150u);  // ≈ 10 steps/s for ≈ 19 s once synced
  double sum = 0;
  int n = 0;
  for (const auto& [t, e] : err) {
    if (t > err.back().first - 8.0) sum += e * e, ++n;
  }
  const double rms = std::sqrt(sum / n);
  std::printf("steps %zu, tracking RMS over the last 8 s: %.4f m\n", err.size(), rms);
  // The thesis's 3 cm: measured 0.47-0.64 cm here with the offset-free estimate
  // (3.7-3.8 cm from the raw camera state); the bound catches a loop that
  // does not track or keeps losing its radio.
  EXPECT_LT(rms, 0.03);
  // While the node runs, the radio never falls back to neutral: one Command
  // per period, later or earlier by the solve-time jitter, stays within T_cmd.
  const double last_step_us = err.back().first * 1e6;
  int drops = 0;
  bool armed = false;
  for (const auto& r : ReadCsv((dir / "radio.csv").string())) {
    if (std::atof(r.at("t_us").c_str()) > last_step_us) break;
    if (r.at("armed") == "1") armed = true;
    if (armed && r.at("neutral") == "1") ++drops, armed = false;
  }
  EXPECT_EQ(drops, 0) << "neutral frames while the node was commanding";
  // The frames fall on lockstep's grid of global time (k · 20 ms, phase 0),
  // each within a timer's lateness of it.
  int frames = 0, off_grid = 0;
  for (const auto& r : ReadCsv((dir / "radio.csv").string())) {
    const long long t = std::atoll(r.at("t_us").c_str());
    const long long past = ((t % 20'000) + 20'000) % 20'000;
    ++frames;
    if (past > 3'000) ++off_grid;
  }
  EXPECT_GT(frames, 500);
  EXPECT_LE(off_grid, frames / 100) << off_grid << " of " << frames << " frames > 3 ms off the grid";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace drhc
