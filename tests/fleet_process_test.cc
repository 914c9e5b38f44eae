// Whole fleets as real processes on loopback, started by the launcher
// (scripts/experiment) from the committed scenarios with this test's ports.
// Each run bounds its time; the launcher stops every process it started by
// pid, and the test stops the launcher by pid if it overruns.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "common/config/testbed_config.h"
#include "tests/process_util.h"

namespace drhc {
namespace {

namespace fs = std::filesystem;
using drhc::testing::Process;
using drhc::testing::ReadCsv;
using drhc::testing::ReadFile;
using drhc::testing::WithTestPorts;

struct Run {
  fs::path dir;
  std::string output;
  int exit_code = -1;
};

fs::path TestDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("drhc_fleet_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A passing test removes its folder; a failing one keeps the run's logs for
// whoever reads the failure.
void CleanUp(const fs::path& dir) {
  if (::testing::Test::HasFailure()) {
    std::printf("logs kept in %s\n", dir.c_str());
  } else {
    fs::remove_all(dir);
  }
}

// Writes the scenario (with this test's ports) into a fresh folder.
fs::path PrepareScenario(const std::string& name, const fs::path& dir) {
  const fs::path scenario = dir / (name + ".yaml");
  std::ofstream(scenario) << WithTestPorts(ReadFile(DRHC_SCENARIO_DIR "/" + name + ".yaml"));
  return scenario;
}

std::vector<std::string> LauncherArgv(const fs::path& scenario, const fs::path& out,
                                      const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv = {"/usr/bin/python3", DRHC_EXPERIMENT, scenario.string(), "--out",
                                   out.string()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

double Number(const std::map<std::string, std::string>& row, const std::string& key) {
  const auto it = row.find(key);
  return it == row.end() ? NAN : std::atof(it->second.c_str());
}

// Hovercraft positions of plant.csv by time: t_us → vehicle → (x, y).
using Truth = std::map<long long, std::map<int, std::pair<double, double>>>;

// plant.csv's positions by time and vehicle: hovercraft in s3, s4; wheeled
// in s0, s1.
Truth LoadTruth(const fs::path& csv, bool hovercraft) {
  Truth out;
  for (const auto& r : ReadCsv(csv.string())) {
    out[std::atoll(r.at("t_us").c_str())][std::atoi(r.at("vehicle").c_str())] = {
        Number(r, hovercraft ? "s3" : "s0"), Number(r, hovercraft ? "s4" : "s1")};
  }
  return out;
}

// Mean over these edges of |‖p_i − p_j‖ − r_ij| (62) in the last 5 s.
double FinalFormationError(const Truth& truth, const std::vector<std::pair<int, int>>& edges,
                           double r_ij) {
  const long long end_us = truth.rbegin()->first;
  double sum = 0;
  int n = 0;
  for (const auto& [t, p] : truth) {
    if (t < end_us - 5'000'000) continue;
    for (const auto& [i, j] : edges) {
      if (!p.count(i) || !p.count(j)) continue;
      sum += std::abs(std::hypot(p.at(i).first - p.at(j).first, p.at(i).second - p.at(j).second) -
                      r_ij);
      ++n;
    }
  }
  return n ? sum / n : 1e9;
}

// Thesis section 6.3: three hovercraft, the leader along (91) past the
// obstacle (90), followers at r_ij = 0.1 m, 30 s.
TEST(FleetProcessTest, ThreeHovercraftPassTheObstacleInFormation) {
  const fs::path dir = TestDir("hover");
  const fs::path scenario = PrepareScenario("hovercraft_formation_3", dir);
  Process launcher(LauncherArgv(scenario, dir / "run"));
  ASSERT_EQ(launcher.Wait(std::chrono::seconds(60)), 0) << launcher.output();
  const fs::path run = dir / "run";
  // Every process exited 0 (nodes end at the scenario's end on their own).
  const std::string codes = ReadFile((run / "exit_codes.yaml").string());
  for (const char* p : {"clock_master", "plant_sim", "vision_emulator", "radio_bridge", "node_1",
                        "node_2", "node_3"}) {
    EXPECT_NE(codes.find(std::string(p) + ": 0"), std::string::npos) << p << "\n" << codes;
  }
  // No missed step deadline, and ≈ 10 steps/s over the 30 s.
  for (int v = 1; v <= 3; ++v) {
    const std::string out = ReadFile((run / ("node_" + std::to_string(v) + ".out")).string());
    EXPECT_NE(out.find(" missed 0 "), std::string::npos) << out;
    EXPECT_GE(ReadCsv((run / ("node_" + std::to_string(v) + ".csv")).string()).size(), 280u);
  }
  // The leader never enters the obstacle (ground truth at 100 Hz).
  const auto truth = LoadTruth(run / "plant.csv", true);
  double min_clearance = 1e9;
  for (const auto& [t, p] : truth) {
    if (p.count(1)) {
      min_clearance =
          std::min(min_clearance, std::hypot(p.at(1).first - 1.5, p.at(1).second - 1.25) - 0.4);
    }
  }
  const double error = FinalFormationError(truth, {{2, 1}, {3, 1}, {3, 2}}, 0.1);
  std::printf("min leader clearance %.3f m, final formation error %.4f m\n", min_clearance, error);
  EXPECT_GT(min_clearance, 0.0);
  // Section 6.3's formation: with the camera filter (CameraFilter) three runs
  // measured 0.37-0.58 cm; from the camera's raw finite differences the
  // followers chase velocity noise at rest, and sixteen runs measured
  // 0.56-3.16 cm.
  EXPECT_LE(error, 0.03);
  CleanUp(dir);
}

// Fig.84: the leader on the circle (76), one follower at r_ij = 0.1 m, both
// simulated vehicles (Fig.84 is a simulation), 30 s of real processes.
TEST(FleetProcessTest, TwoWheeledVehiclesHoldTheFormation) {
  const fs::path dir = TestDir("wheeled2");
  const fs::path scenario = PrepareScenario("wheeled_formation_2", dir);
  Process launcher(LauncherArgv(scenario, dir / "run"));
  ASSERT_EQ(launcher.Wait(std::chrono::seconds(60)), 0) << launcher.output();
  const fs::path run = dir / "run";
  for (int v = 1; v <= 2; ++v) {
    const std::string out = ReadFile((run / ("node_" + std::to_string(v) + ".out")).string());
    EXPECT_NE(out.find(" missed 0 "), std::string::npos) << out;
  }
  const double error = FinalFormationError(LoadTruth(run / "plant.csv", false), {{2, 1}}, 0.1);
  std::printf("final formation error %.4f m\n", error);
  EXPECT_LE(error, 0.03);
  CleanUp(dir);
}

// One follower is SIGKILLed mid-run: the others keep running and mark it
// LOST 500 ms after its last plan (the node checks every 10 ms), and the
// radio puts its vehicle to neutral within T_cmd + 20 ms of its last command.
TEST(FleetProcessTest, KilledFollowerIsLostAndItsVehicleGoesNeutral) {
  const fs::path dir = TestDir("kill");
  const fs::path scenario = PrepareScenario("wheeled_formation_3_camera", dir);
  const fs::path run = dir / "run";
  Process launcher(LauncherArgv(scenario, run, {"--duration", "8"}));
  // Wait for node 2 to run ~3 s of steps, then kill it by its pid.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline &&
         (!fs::exists(run / "node_2.csv") || ReadCsv((run / "node_2.csv").string()).size() < 30)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const std::string pids = ReadFile((run / "pids.yaml").string());
  const auto at = pids.find("node_2: ");
  ASSERT_NE(at, std::string::npos) << pids;
  const pid_t node2 = std::atoi(pids.c_str() + at + 8);
  ASSERT_GT(node2, 0);
  ASSERT_EQ(kill(node2, SIGKILL), 0);
  // The launcher goes on without node 2 and reports it as failed.
  EXPECT_EQ(launcher.Wait(std::chrono::seconds(40)), 1) << launcher.output();

  const std::string codes = ReadFile((run / "exit_codes.yaml").string());
  EXPECT_NE(codes.find("node_1: 0"), std::string::npos) << codes;
  EXPECT_NE(codes.find("node_3: 0"), std::string::npos) << codes;
  EXPECT_NE(codes.find("node_2: -9"), std::string::npos) << codes;
  // The survivors stepped to the end (t = 8 s).
  for (int v : {1, 3}) {
    const auto rows = ReadCsv((run / ("node_" + std::to_string(v) + ".csv")).string());
    ASSERT_FALSE(rows.empty());
    EXPECT_GE(Number(rows.back(), "t_s"), 7.8) << v;
  }
  // Node 3 (neighbours 1 and 2) prints the transition with the plan's age.
  const std::string out3 = ReadFile((run / "node_3.out").string());
  const auto lost = out3.find("neighbour 2 lost at t ");
  ASSERT_NE(lost, std::string::npos) << out3;
  const auto ago = out3.find("(last plan ", lost);
  const double age_ms = std::atof(out3.c_str() + ago + 11);
  std::printf("node 3 marked node 2 LOST %.1f ms after its last plan\n", age_ms);
  EXPECT_GT(age_ms, 500.0);
  // 500 ms + the 10 ms check + a solve in progress: the check runs on the
  // node's one loop, between solves, and a solve may take its 50 ms budget
  // (a CI run saw 523 ms, the check 13 ms behind a solve).
  EXPECT_LE(age_ms, 560.0);
  // node 3's log shows 2 lost from then on, with lost_events counted.
  const auto rows3 = ReadCsv((run / "node_3.csv").string());
  EXPECT_NE(rows3.back().at("neighbour_states").find("lost"), std::string::npos);
  EXPECT_EQ(rows3.back().at("lost_events"), "1");

  // Radio: the last valid command for vehicle 2, then its first neutral frame.
  long long last_command = -1;
  for (const auto& r : ReadCsv((run / "radio_commands.csv").string())) {
    if (r.at("vehicle") == "2" && r.at("valid") == "1")
      last_command = std::atoll(r.at("t_us").c_str());
  }
  ASSERT_GT(last_command, 0);
  long long neutral_at = -1;
  for (const auto& r : ReadCsv((run / "radio.csv").string())) {
    const long long t = std::atoll(r.at("t_us").c_str());
    if (r.at("vehicle") == "2" && t > last_command && r.at("neutral") == "1") {
      neutral_at = t;
      break;
    }
  }
  ASSERT_GT(neutral_at, 0);
  const double delay_ms = (neutral_at - last_command) * 1e-3;
  const double t_cmd_ms =
      1e3 * LoadTestbedConfig(scenario.string()).radio.channel.command_timeout_s;
  std::printf("radio: vehicle 2 neutral %.1f ms after its last command (T_cmd %.0f ms)\n", delay_ms,
              t_cmd_ms);
  // T_cmd + one 20 ms frame by design (the first frame after T_cmd; measured
  // 253-269 ms), + 5 ms for the frame timer's jitter on a loaded machine, as
  // in testbed_process_test.
  EXPECT_LE(delay_ms, t_cmd_ms + 20.0 + 5.0);
  CleanUp(dir);
}

// --hosts: addresses written with a host name are mapped to the host's
// address, and each process starts behind the host's command prefix.
TEST(FleetProcessTest, HostNamesMapToAddressesAndPrefixes) {
  const fs::path dir = TestDir("hosts");
  std::string text = WithTestPorts(ReadFile(DRHC_SCENARIO_DIR "/testbed_wheeled.yaml"));
  for (auto at = text.find("127.0.0.1:"); at != std::string::npos; at = text.find("127.0.0.1:")) {
    text.replace(at, 10, "h1:");
  }
  const fs::path scenario = dir / "named.yaml";
  std::ofstream(scenario) << text;
  const fs::path hosts = dir / "hosts.yaml";
  // The prefix notes each start in a file, then runs the command.
  const fs::path started = dir / "started";
  std::ofstream(hosts) << "h1: {address: 127.0.0.1, prefix: 'sh -c ''echo x >> " << started.string()
                       << "; exec \"$@\"'' sh'}\n";
  const fs::path run = dir / "run";
  Process launcher(LauncherArgv(scenario, run, {"--duration", "3", "--hosts", hosts.string()}));
  ASSERT_EQ(launcher.Wait(std::chrono::seconds(30)), 0) << launcher.output();
  EXPECT_EQ(ReadFile((run / "scenario.yaml").string()).find("h1:"), std::string::npos);
  EXPECT_GE(ReadCsv((run / "node_1.csv").string()).size(), 20u);
  // clock_master, plant_sim, vision_emulator, radio_bridge and node 1.
  EXPECT_EQ(ReadFile(started.string()), "x\nx\nx\nx\nx\n");
  CleanUp(dir);
}

// A bad scenario makes the launcher exit non-zero naming the key, and
// nothing starts (no run folder is made).
TEST(FleetProcessTest, BadScenarioNamesTheKeyAndStartsNothing) {
  const fs::path dir = TestDir("bad");
  const std::string good = ReadFile(DRHC_SCENARIO_DIR "/wheeled_formation_3.yaml");
  struct Case {
    std::string from, to, key;
  };
  const std::vector<Case> cases = {
      // missing key: a leader without its reference
      {"role: leader, reference: {type: circle76}", "role: leader", "fleet.vehicles[0].reference"},
      // wrong type
      {"period_s: 0.1", "period_s: fast", "fleet.rhc.period_s"},
      // unknown vehicle in the graph
      {"neighbours: [{id: 1, r_ij: 0.1}, {id: 2, r_ij: 0.1}]",
       "neighbours: [{id: 1, r_ij: 0.1}, {id: 7, r_ij: 0.1}]",
       "fleet.vehicles[2].neighbours[1].id"},
      // negative δ
      {"period_s: 0.1", "period_s: -0.1", "fleet.rhc.period_s"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    std::string text = good;
    const auto at = text.find(cases[i].from);
    ASSERT_NE(at, std::string::npos) << cases[i].from;
    text.replace(at, cases[i].from.size(), cases[i].to);
    const fs::path scenario = dir / ("bad_" + std::to_string(i) + ".yaml");
    std::ofstream(scenario) << text;
    const fs::path out = dir / ("run_" + std::to_string(i));
    std::string cmd;
    for (const std::string& a : LauncherArgv(scenario, out)) cmd += "'" + a + "' ";
    Process launcher({"/bin/sh", "-c", cmd + "2>&1"});
    EXPECT_EQ(launcher.Wait(std::chrono::seconds(20)), 2) << launcher.output();
    EXPECT_NE(launcher.output().find("key '" + cases[i].key + "'"), std::string::npos)
        << cases[i].key << "\n"
        << launcher.output();
    EXPECT_NE(launcher.output().find(scenario.string()), std::string::npos) << launcher.output();
    EXPECT_FALSE(fs::exists(out)) << "a process was started for case " << i;
  }
  CleanUp(dir);
}

}  // namespace
}  // namespace drhc
