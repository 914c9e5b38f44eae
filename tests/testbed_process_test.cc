// Loopback integration of the testbed: real clock_master, plant_sim,
// vision_emulator and radio_bridge processes; this test plays the node of
// vehicle 1 (an open-loop step Command) and checks what comes back.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/config/testbed_config.h"
#include "common/models/perturb.h"
#include "common/net/event_loop.h"
#include "common/net/udp_endpoint.h"
#include "tests/process_util.h"

namespace drhc {
namespace {

using drhc::testing::Process;
using drhc::testing::TestPort;

std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(f, line);  // header
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

TEST(TestbedProcessTest, StepCommandMovesTheVehicleForgedOnesDoNotAndSilenceGoesNeutral) {
  // Also: another node's commands for this vehicle are dropped (a forger
  // sends them before the step).
  const auto dir =
      std::filesystem::temp_directory_path() / ("drhc_testbed_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto port = [](int slot) { return "127.0.0.1:" + std::to_string(TestPort(slot)); };
  const std::string config = (dir / "testbed.yaml").string();
  std::ofstream(config)
      << "clock_master: {address: " << port(4) << "}\n"
      << "plant_sim:\n  address: " << port(5) << "\n  log: " << (dir / "plant.csv").string()
      << "\n  vehicles:\n    - {id: 1, model: wheeled, initial_state: [1, 1, 0, 0, 0], "
         "parameter_seed: 11}\n"
      << "vision_emulator:\n  address: " << port(6) << "\n  log: " << (dir / "vision.csv").string()
      << "\n  nodes: [{id: 1, address: " << port(7) << "}]\n"
      << "radio_bridge:\n  address: " << port(8) << "\n  log: " << (dir / "radio.csv").string()
      << "\n  channels: [{id: 1, neutral_v: [0, 0]}]\n";
  Process master({DRHC_CLOCK_MASTER, "--bind", port(4), "--duration", "30"});
  Process plant({DRHC_PLANT_SIM, "--config", config, "--duration", "30"});
  Process vision({DRHC_VISION_EMULATOR, "--config", config, "--duration", "30"});
  Process radio({DRHC_RADIO_BRIDGE, "--config", config, "--duration", "30"});

  // This process is node 1. On one host every clock is CLOCK_MONOTONIC and the
  // master has no offset, so local time is global time here.
  net::EventLoop loop;
  net::EndpointConfig ec;
  net::SetBind(&ec, port(7));
  ec.sender_id = 1;
  net::UdpEndpoint node(loop.io(), ec);
  struct Received {
    std::int64_t at_us;
    wire::Measurement m;
  };
  std::vector<Received> frames;
  node.Start([&](const wire::Message& m, const net::udp::endpoint&, std::int64_t rx) {
    if (const auto* meas = std::get_if<wire::Measurement>(&m.payload))
      frames.push_back({rx, *meas});
  });
  // A forger: node 2's sender id, commanding vehicle 1 before the step.
  net::EndpointConfig fc;
  net::SetBind(&fc, port(9));
  fc.sender_id = 2;
  net::UdpEndpoint forger(loop.io(), fc);
  const net::udp::endpoint bridge = net::ParseEndpoint(port(8));
  const std::int64_t t0 = net::MonotonicNowUs();
  const double U = 2.0;  // V on both motors, from 1.5 s to 3.5 s
  std::int64_t last_command_us = 0;
  int forged = 0;
  loop.Every(std::chrono::milliseconds(20), [&] {
    const std::int64_t now = net::MonotonicNowUs();
    const double t = (now - t0) * 1e-6;
    if (t >= 0.5 && t < 1.4) {  // 5 V from the wrong sender: must not move it
      forger.Send(wire::Command{1, now, 20'000, 2, std::vector<float>(20, 5.0f)}, now, bridge);
      ++forged;
    }
    if (t >= 1.5 && t < 3.5) {
      wire::Command c{1, now, 20'000, 2, std::vector<float>(20, static_cast<float>(U))};
      node.Send(c, now, bridge);
      last_command_us = now;
    }
    if (t >= 5.0) loop.Stop();
  });
  loop.Run(10.0);
  radio.Kill();
  plant.Kill();
  vision.Kill();
  master.Kill();

  ASSERT_GT(frames.size(), 80u) << "measurements received";
  // Delays: central differences hold a frame (40 ms) plus the injected
  // [20, 60] ms, plus a little for the processes and the network.
  for (const Received& r : frames) {
    const double age_s = (r.at_us - r.m.capture_time_us) * 1e-6;
    EXPECT_GE(age_s, 0.040 + 0.020 - 0.002);
    EXPECT_LE(age_s, 0.040 + 0.060 + 0.010);
  }
  // At rest before the step, then the steady speed of the true model:
  // v = R (ω_L + ω_R)/2 with ω = (a1 U − a3)/a2.
  const WheeledParams p = PerturbWithinBounds(WheeledParams{}, 11);
  const double v_ss =
      0.5 * p.wheel_radius_m *
      ((p.a1_left * U - p.a3_left) / p.a2_left + (p.a1_right * U - p.a3_right) / p.a2_right);
  double v_before = 0, v_step = 0;
  int n_before = 0, n_step = 0;
  for (const Received& r : frames) {
    const double t = (r.m.capture_time_us - t0) * 1e-6;
    if (t > 0.5 && t < 1.4) v_before += r.m.velocity[0], ++n_before;
    if (t > 2.5 && t < 3.4) v_step += r.m.velocity[0], ++n_step;
  }
  ASSERT_GT(n_before, 10);
  ASSERT_GT(n_step, 10);
  // At rest through the forged commands, which the bridge logged as invalid.
  EXPECT_NEAR(v_before / n_before, 0.0, 0.01);
  ASSERT_GT(forged, 30);
  int forged_logged = 0;
  for (const auto& row : ReadCsv((dir / "radio_commands.csv").string())) {
    const double t = (std::stoll(row[0]) - t0) * 1e-6;
    if (t > 0.5 && t < 1.4) {
      EXPECT_EQ(row[3], "0") << "a forged command was accepted at t = " << t;
      ++forged_logged;
    }
  }
  EXPECT_GT(forged_logged, 30);
  EXPECT_NEAR(v_step / n_step, v_ss, 0.1 * v_ss) << "steady speed (m/s)";
  // Silence after the last command: the bridge's log shows neutral within
  // T_cmd + one frame (+ 5 ms for the command's trip and timer jitter).
  std::int64_t first_neutral = -1;
  for (const auto& row : ReadCsv((dir / "radio.csv").string())) {
    if (std::stoll(row[0]) > last_command_us && row[2] == "1") {
      first_neutral = std::stoll(row[0]);
      break;
    }
  }
  ASSERT_GT(first_neutral, 0);
  const double t_cmd_s = LoadTestbedConfig(config).radio.channel.command_timeout_s;
  EXPECT_LE((first_neutral - last_command_us) * 1e-6, t_cmd_s + 0.02 + 0.005);
  std::printf(
      "frames %zu, speed before %.4f, in step %.4f (true model %.4f) m/s, neutral %.1f ms "
      "after the last command\n",
      frames.size(), v_before / n_before, v_step / n_step, v_ss,
      (first_neutral - last_command_us) * 1e-3);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace drhc
