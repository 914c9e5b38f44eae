#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <span>
#include <stdexcept>

#include "common/config/scenario.h"
#include "common/config/scenario_facts.h"
#include "common/config/testbed_config.h"
#include "common/rhc/reference.h"
#include "common/config/yaml_config.h"
#include "common/models/hovercraft.h"
#include "common/models/kind.h"

namespace drhc {
namespace {

const char* kGood = R"(clock_master: {address: 127.0.0.1:9100}
plant_sim:
  address: 127.0.0.1:9101
  vehicles:
    - {id: 1, model: wheeled, initial_state: [1, 1, 0, 0, 0], parameter_seed: 11}
    - {id: 2, model: hovercraft, initial_state: [0, 0, 0, 2, 2, 0]}
vision_emulator:
  address: 127.0.0.1:9102
  differencing: backward
  nodes: [{id: 1, address: 127.0.0.1:9110}]
radio_bridge:
  address: 127.0.0.1:9103
  channels: [{id: 1, neutral_v: [0, 0]}]
)";

// CTest runs each test case as its own process, several at once: the
// process id keeps their files apart.
std::string Write(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("drhc_config_" + std::to_string(getpid()) + "_" + name + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  if (at == std::string::npos) throw std::runtime_error("no '" + from + "' to replace");
  return s.replace(at, from.size(), to);
}

// A committed scenario's text, to edit and Write.
std::string ScenarioText(const std::string& name) {
  std::ifstream in(DRHC_SCENARIO_DIR "/" + name + ".yaml");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The thrown message of f, or "" when it does not throw.
template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigTest, LoadsTheTestbedSectionsWithDefaults) {
  const TestbedConfig c = LoadTestbedConfig(Write("good", kGood));
  EXPECT_EQ(c.plant.vehicles.size(), 2u);
  EXPECT_EQ(c.plant.vehicles[1].model, ModelKind::kHovercraft);
  EXPECT_DOUBLE_EQ(c.plant.step_s, 0.001);
  EXPECT_EQ(c.vision.camera.differencing, Differencing::kBackward);
  EXPECT_DOUBLE_EQ(c.vision.camera.delay_max_s, 0.06);  // T_SD (41)
  EXPECT_EQ(c.radio.channel.dac_bits, 12);
  EXPECT_FALSE(c.key.has_value());
}

// kGood with `from` replaced by `to` must be refused, and the error must name
// the file, the key and the value.
struct BadCase {
  std::string from, to, key, value;
};

void ExpectEachRejected(std::span<const BadCase> cases) {
  for (const BadCase& c : cases) {
    const std::string path = Write("bad", Replace(kGood, c.from, c.to));
    try {
      LoadTestbedConfig(path);
      ADD_FAILURE() << "accepted: " << c.to;
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      EXPECT_NE(msg.find(c.key), std::string::npos) << msg;
      EXPECT_NE(msg.find(c.value), std::string::npos) << msg;
    }
  }
}

TEST(ConfigTest, BadValuesNameTheFileTheKeyAndTheValue) {
  const BadCase cases[] = {
      {"address: 127.0.0.1:9101", "address: nowhere", "plant_sim.address", "nowhere"},
      {"model: hovercraft", "model: boat", "plant_sim.vehicles[1].model", "boat"},
      {"initial_state: [1, 1, 0, 0, 0]", "initial_state: [1, 1]", "initial_state", "got 2"},
      {"differencing: backward", "differencing: sideways", "vision_emulator.differencing",
       "sideways"},
      {"neutral_v: [0, 0]", "neutral_v: [0, x]", "neutral_v[1]", "x"},
      {"address: 127.0.0.1:9103", "address: 127.0.0.1:9103\n  dac_bits: 40",
       "radio_bridge.dac_bits", "40"},
      {"address: 127.0.0.1:9102", "address: 127.0.0.1:9102\n  delay_max_s: -1",
       "vision_emulator.delay_max_s", "-1"},
      {"radio_bridge:", "radio_bridgex:", "radio_bridge", "missing"},
  };
  ExpectEachRejected(cases);
}

TEST(ConfigTest, IdCollisionsInputCountsAndSharedAddressesAreRejected) {
  const BadCase cases[] = {
      // A vehicle id that is a testbed process's sender id (radio_bridge's).
      {"{id: 1, model: wheeled", "{id: 65283, model: wheeled", "plant_sim.vehicles[0].id",
       "65283"},
      {"{id: 2, model: hovercraft", "{id: 1, model: hovercraft", "plant_sim.vehicles[1].id",
       "listed twice"},
      // A wheeled vehicle has two inputs: three neutral voltages never arm it.
      {"neutral_v: [0, 0]", "neutral_v: [0, 0, 0]", "radio_bridge.channels[0].neutral_v",
       "got 3 voltages"},
      {"channels: [{id: 1,", "channels: [{id: 7,", "radio_bridge.channels[0].id",
       "vehicle 7 has no plant_sim.vehicles entry"},
      {"channels: [{id: 1, neutral_v: [0, 0]}]",
       "channels: [{id: 1, neutral_v: [0, 0]}, {id: 1, neutral_v: [0, 0]}]",
       "radio_bridge.channels[1].id", "two channels"},
      {"nodes: [{id: 1, address: 127.0.0.1:9110}]", "nodes: [{id: 1, address: 127.0.0.1:9103}]",
       "radio_bridge.address", "127.0.0.1:9103 is already node 1's address"},
      {"address: 127.0.0.1:9102", "address: 127.0.0.1:9101", "vision_emulator.address",
       "plant_sim's address"},
  };
  ExpectEachRejected(cases);
}

TEST(ConfigTest, ActuatorsAreIdealByDefaultRealByNameOrSetOneByOne) {
  const TestbedConfig ideal = LoadTestbedConfig(Write("act_ideal", kGood));
  for (const VehicleConfig& v : ideal.plant.vehicles) EXPECT_TRUE(v.actuators.ideal()) << v.id;
  // plant_sim's `real`: each vehicle what its kind has.
  const TestbedConfig real = LoadTestbedConfig(
      Write("act_real", Replace(kGood, "address: 127.0.0.1:9101", "address: 127.0.0.1:9101\n  actuators: real")));
  EXPECT_FALSE(real.plant.vehicles[0].actuators.fan_maps);
  EXPECT_DOUBLE_EQ(real.plant.vehicles[0].actuators.dead_band_v, 0.05);
  EXPECT_DOUBLE_EQ(real.plant.vehicles[0].actuators.battery_sag_per_min, 0.05);
  EXPECT_TRUE(real.plant.vehicles[1].actuators.fan_maps);
  EXPECT_DOUBLE_EQ(real.plant.vehicles[1].actuators.dead_band_v, 0.0);
  // A vehicle's own map overrides plant_sim's.
  const TestbedConfig own = LoadTestbedConfig(Write(
      "act_own", Replace(Replace(kGood, "address: 127.0.0.1:9101", "address: 127.0.0.1:9101\n  actuators: real"),
                         "parameter_seed: 11}", "parameter_seed: 11, actuators: {dead_band_v: 0.5}}")));
  EXPECT_DOUBLE_EQ(own.plant.vehicles[0].actuators.dead_band_v, 0.5);
  EXPECT_DOUBLE_EQ(own.plant.vehicles[0].actuators.battery_sag_per_min, 0.0);
  EXPECT_TRUE(own.plant.vehicles[1].actuators.fan_maps);
}

TEST(ConfigTest, ActuatorsAVehicleLacksOrABadPresetAreNamed) {
  const BadCase cases[] = {
      {"parameter_seed: 11}", "parameter_seed: 11, actuators: {fan_maps: true}}",
       "plant_sim.vehicles[0].actuators.fan_maps", "a wheeled has no fan_maps"},
      {"initial_state: [0, 0, 0, 2, 2, 0]}", "initial_state: [0, 0, 0, 2, 2, 0], actuators: {dead_band_v: 0.2}}",
       "plant_sim.vehicles[1].actuators.dead_band_v", "a hovercraft has no dead_band_v"},
      {"address: 127.0.0.1:9101", "address: 127.0.0.1:9101\n  actuators: realistic",
       "plant_sim.actuators", "realistic"},
      {"parameter_seed: 11}", "parameter_seed: 11, actuators: {dead_band_v: 9}}",
       "plant_sim.vehicles[0].actuators.dead_band_v", "9"},
  };
  ExpectEachRejected(cases);
}

TEST(ConfigTest, TheCommittedTestbedConfigLoads) {
  const TestbedConfig c = LoadTestbedConfig(DRHC_SCENARIO_DIR "/testbed_wheeled.yaml");
  EXPECT_EQ(c.plant.vehicles.size(), 1u);
  EXPECT_EQ(c.vision.nodes.size(), 1u);
  EXPECT_EQ(c.radio.channels.size(), 1u);
}

TEST(ConfigTest, MissingOrBrokenFilesAreNamed) {
  EXPECT_THROW(LoadTestbedConfig("/nonexistent/testbed.yaml"), ConfigError);
  const std::string path = Write("broken", "plant_sim: [unclosed");
  try {
    LoadTestbedConfig(path);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
}

}  // namespace
}  // namespace drhc

namespace drhc {
namespace {

// Every committed scenario passes the full validation, cross references
// included.
TEST(ScenarioTest, EveryCommittedScenarioLoads) {
  int n = 0;
  for (const auto& f : std::filesystem::directory_iterator(DRHC_SCENARIO_DIR)) {
    if (f.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(LoadScenario(f.path().string())) << f.path();
    ++n;
  }
  EXPECT_GE(n, 6);
}

TEST(ScenarioTest, PresetsOverridesAndModesComeFromTheFile) {
  const Scenario s = LoadScenario(DRHC_SCENARIO_DIR "/wheeled_formation_3_mixed_a.yaml");
  ASSERT_EQ(s.vehicles.size(), 3u);
  const FleetVehicle& leader = s.vehicles[0];
  EXPECT_EQ(leader.role, Role::kLeader);
  EXPECT_FALSE(leader.simulated);
  ASSERT_TRUE(leader.reference.has_value());
  EXPECT_EQ(leader.reference->type, "circle76");
  EXPECT_DOUBLE_EQ(leader.controller.cost.angle_weight, 0.5);  // (75)
  const FleetVehicle& f3 = s.vehicles[2];
  EXPECT_TRUE(f3.simulated);
  ASSERT_EQ(f3.neighbours.size(), 2u);
  EXPECT_EQ(f3.neighbours[1].neighbour, 2);
  ASSERT_EQ(f3.controller.cost.formation.size(), 2u);
  EXPECT_DOUBLE_EQ(f3.controller.cost.formation[0].stage_weight, 1.5);  // (79)
  EXPECT_EQ(f3.controller.cost.shift_stages, 0);
  EXPECT_EQ(s.rhc.actuation, Actuation::kOnTheFly);
  EXPECT_EQ(s.rhc.prediction, NeighbourPrediction::kSharedPlan);
}

TEST(ScenarioTest, TheBackendIsDenseUnlessTheFleetOrAVehicleNamesIpopt) {
  // wheeled_formation_3 (compact) names Ipopt for the fleet; its followers'
  // own solver sections set the Hessian only, so the fleet's backend stays.
  const std::string f = DRHC_SCENARIO_DIR "/wheeled_formation_3.yaml";
  const auto backends = [](const Scenario& s) {
    std::vector<SolverBackend> b;
    for (const FleetVehicle& v : s.vehicles) b.push_back(v.controller.solver.backend);
    return b;
  };
  using B = SolverBackend;
  EXPECT_EQ(backends(LoadScenario(f)), (std::vector<B>{B::kIpopt, B::kIpopt, B::kIpopt}));
  EXPECT_EQ(LoadScenario(f).vehicles[2].controller.solver.hessian, HessianMode::kGradientDifferences);
  // No solver named anywhere: the dense backend.
  const std::string none = Write("no_backend", Replace(ScenarioText("wheeled_formation_3"),
                                                       "solver: {backend: ipopt}", ""));
  EXPECT_EQ(backends(LoadScenario(none)), (std::vector<B>{B::kDenseLm, B::kDenseLm, B::kDenseLm}));
  // fleet.solver for every vehicle (long-form key), a vehicle's own over it.
  EXPECT_EQ(backends(LoadScenario(f, {"fleet.solver.backend=dense_lm"})),
            (std::vector<B>{B::kDenseLm, B::kDenseLm, B::kDenseLm}));
  const Scenario mixed = LoadScenario(
      f, {"solver.cold_starts=3", "vehicles[1].solver={backend: dense_lm, cold_starts: 2}"});
  EXPECT_EQ(backends(mixed), (std::vector<B>{B::kIpopt, B::kDenseLm, B::kIpopt}));
  EXPECT_EQ(mixed.vehicles[0].controller.cold_starts, 3);
  EXPECT_EQ(mixed.vehicles[1].controller.cold_starts, 2);
  // A bad backend is named, in the fleet's section too.
  const std::string e = ErrorOf([&] { LoadScenario(f, {"fleet.solver.backend=ceres"}); });
  EXPECT_NE(e.find("backend"), std::string::npos) << e;
  EXPECT_NE(e.find("ceres"), std::string::npos) << e;
}

TEST(ScenarioTest, AnEdgeWeightScalesOnlyThatEdgesFormationTerm) {
  const Scenario s = LoadScenario(Write(
      "weighted", Replace(ScenarioText("wheeled_formation_3"),
                          "neighbours: [{id: 1, r_ij: 0.1}, {id: 2, r_ij: 0.1}]",
                          "neighbours: [{id: 1, r_ij: 0.1, weight: 3}, {id: 2, r_ij: 0.1}]")));
  const CostConfig& c = s.vehicles[2].controller.cost;
  ASSERT_EQ(c.formation.size(), 2u);
  // The wheeled follower preset's P = K = 10 (beyond (61)'s 1), times 3 on
  // the weighted edge only.
  EXPECT_DOUBLE_EQ(c.formation[0].stage_weight, 30.0);
  EXPECT_DOUBLE_EQ(c.formation[1].stage_weight, 10.0);
  EXPECT_DOUBLE_EQ(c.formation[1].terminal_weight, 10.0);
  EXPECT_DOUBLE_EQ(c.formation[0].terminal_weight, 30.0);
  EXPECT_TRUE(c.formation_terminal_at_end);
  EXPECT_EQ(s.vehicles[2].state_filter, StateFilter::kOffsetFree);  // the wheeled default
}

TEST(ScenarioTest, AnOffsetGivesTheDisplacementFormWithRIjItsLength) {
  const std::string text = ScenarioText("wheeled_formation_3");
  const std::string edges = "neighbours: [{id: 1, r_ij: 0.1}, {id: 2, r_ij: 0.1}]";
  const Scenario s = LoadScenario(Write(
      "offset", Replace(text, edges, "neighbours: [{id: 1, offset: [0.06, -0.08]}, {id: 2, r_ij: 0.1}]")));
  const CostConfig& c = s.vehicles[2].controller.cost;
  ASSERT_EQ(c.formation.size(), 2u);
  ASSERT_TRUE(c.formation[0].offset_m.has_value());
  EXPECT_EQ(*c.formation[0].offset_m, Eigen::Vector2d(0.06, -0.08));
  EXPECT_NEAR(c.formation[0].r_ij_m, 0.1, 1e-12);  // |d_ij|, for the metrics
  EXPECT_FALSE(c.formation[1].offset_m.has_value());
  // The leader's view of the edges to it carries the offset too.
  EXPECT_TRUE(s.vehicles[2].neighbours[0].offset_m.has_value());
  // An r_ij that is not |offset|, or an offset that is not two numbers, is named.
  const std::string both = ErrorOf([&] {
    LoadScenario(Write("offset_r", Replace(text, edges,
                                           "neighbours: [{id: 1, offset: [0.06, -0.08], r_ij: 0.2}, "
                                           "{id: 2, r_ij: 0.1}]")));
  });
  EXPECT_NE(both.find("r_ij"), std::string::npos) << both;
  EXPECT_NE(both.find("differs from |offset|"), std::string::npos) << both;
  const std::string one = ErrorOf([&] {
    LoadScenario(Write("offset_1", Replace(text, edges,
                                           "neighbours: [{id: 1, offset: [0.06]}, {id: 2, r_ij: 0.1}]")));
  });
  EXPECT_NE(one.find("offset"), std::string::npos) << one;
  EXPECT_NE(one.find("expected [x, y]"), std::string::npos) << one;
  // The angle example has no positions to offset.
  const std::string angle = ErrorOf([&] {
    LoadScenario(Write("offset_angle", Replace(ScenarioText("angle_regulation"),
                                               "neighbours: [{id: 1, r_ij: 0}]",
                                               "neighbours: [{id: 1, offset: [0, 0]}]")));
  });
  EXPECT_NE(angle.find("the displacement form is a wheeled or hovercraft"), std::string::npos)
      << angle;
}

TEST(ScenarioTest, ARampedReferenceStartsFromRestAndRunsOnHalfTheRampLate) {
  const std::string text = ScenarioText("wheeled_formation_3");
  const Scenario s = LoadScenario(
      Write("ramp", Replace(text, "reference: {type: circle76}",
                            "reference: {type: circle76, ramp_s: 2}")));
  ASSERT_TRUE(s.vehicles[0].reference.has_value());
  EXPECT_EQ(s.vehicles[0].reference->ramp_s, 2.0);
  const PositionReference ramped = MakeReference(*s.vehicles[0].reference);
  const PositionReference circle = ThesisCircle76();
  // τ = t²/(2T) up to T = 2 s, then t − 1 s; at rest before 0.
  EXPECT_LT((ramped(-1.0) - circle(0.0)).norm(), 1e-12);
  EXPECT_LT((ramped(1.0) - circle(0.25)).norm(), 1e-12);
  EXPECT_LT((ramped(5.0) - circle(4.0)).norm(), 1e-12);
  // Its speed ramps up: from 0 at the start to the circle's 0.75 m/s at T.
  const auto speed = [&](double t) { return (ramped(t + 1e-6) - ramped(t - 1e-6)).norm() / 2e-6; };
  EXPECT_NEAR(speed(1e-3), 0.75 * 1e-3 / 2.0, 1e-6);
  EXPECT_NEAR(speed(1.0), 0.375, 1e-6);
  EXPECT_NEAR(speed(3.0), 0.75, 1e-6);
  const std::string bad = ErrorOf([&] {
    LoadScenario(Write("ramp_bad", Replace(text, "reference: {type: circle76}",
                                           "reference: {type: circle76, ramp_s: -1}")));
  });
  EXPECT_NE(bad.find("ramp_s"), std::string::npos) << bad;
}

TEST(ScenarioTest, SigmaShiftStartsFollowerIAtIMinusOneSigma) {
  const Scenario s = LoadScenario(
      Write("sigma", Replace(ScenarioText("hovercraft_formation_3"), "interpolation_points: 50}",
                             "interpolation_points: 50, prediction: sigma_shift, sigma_s: 0.06, "
                             "actuation: retarded}")));
  EXPECT_EQ(s.rhc.prediction, NeighbourPrediction::kSigmaShift);
  EXPECT_EQ(s.rhc.actuation, Actuation::kRetarded);
  // dt = T / N_i = 20 ms: (i − 1)σ is 3 samples for vehicle 2, 6 for vehicle 3.
  EXPECT_EQ(s.vehicles[0].controller.cost.shift_stages, 0);
  EXPECT_EQ(s.vehicles[1].controller.cost.shift_stages, 3);
  EXPECT_EQ(s.vehicles[2].controller.cost.shift_stages, 6);
  // Their horizons run on to t + T + (i − 1)σ (88), in steps of dt.
  EXPECT_EQ(s.vehicles[0].controller.horizon.interpolation_points, 50);
  EXPECT_EQ(s.vehicles[1].controller.horizon.interpolation_points, 53);
  EXPECT_NEAR(s.vehicles[1].controller.horizon.horizon_s, 1.06, 1e-12);
  EXPECT_EQ(s.vehicles[2].controller.horizon.interpolation_points, 56);
  EXPECT_NEAR(s.vehicles[2].controller.horizon.horizon_s, 1.12, 1e-12);
  EXPECT_EQ(s.vehicles[2].controller.horizon.control_points, 4);
  // σ left to `auto` is ζ + φ + T_SD (81): 1 ms + 5 ms + the camera's bound.
  const std::string text = ScenarioText("hovercraft_formation_3");
  const Scenario a = LoadScenario(Write(
      "sigma_auto", Replace(Replace(text, "interpolation_points: 50}",
                                    "interpolation_points: 50, prediction: sigma_shift}"),
                            "delay_max_s: 0.06", "delay_max_s: 0.1")));
  EXPECT_NEAR(a.rhc.sigma_s, 0.106, 1e-12);
  EXPECT_EQ(a.vehicles[1].controller.cost.shift_stages, 5);  // 106 ms in 20 ms samples
  // Past the samples a plan carries, or with one centralized horizon: named.
  const std::string far = ErrorOf([&] {
    LoadScenario(Write("sigma_far", Replace(text, "interpolation_points: 50}",
                                            "interpolation_points: 50, prediction: sigma_shift, "
                                            "sigma_s: 0.3}")));
  });
  EXPECT_NE(far.find("extends vehicle 2's horizon to 65 samples"), std::string::npos) << far;
  const std::string central = ErrorOf([&] {
    LoadScenario(Write("sigma_central",
                       Replace(Replace(text, "interpolation_points: 50}",
                                       "interpolation_points: 50, prediction: sigma_shift}"),
                               "fleet:\n", "fleet:\n  mode: centralized\n")));
  });
  EXPECT_NE(central.find("prediction"), std::string::npos) << central;
  // Only the leader avoids the obstacle (87); followers keep formation (88).
  EXPECT_EQ(s.vehicles[0].controller.cost.obstacles.size(), 1u);
  EXPECT_TRUE(s.vehicles[1].controller.cost.obstacles.empty());
}

// A radio timeout under two RHC periods would put vehicles to neutral on
// ordinary solve-time jitter (each node sends one Command per period).
TEST(ScenarioTest, ACommandTimeoutUnderTwoPeriodsIsRejected) {
  const std::string f = DRHC_SCENARIO_DIR "/wheeled_formation_3.yaml";
  const std::string msg =
      ErrorOf([&] { LoadScenario(f, {"radio_bridge.command_timeout_s=0.1"}); });
  ASSERT_FALSE(msg.empty()) << "a 0.1 s T_cmd with δ = 0.1 s loaded";
  EXPECT_NE(msg.find("radio_bridge.command_timeout_s"), std::string::npos) << msg;
  EXPECT_NE(msg.find("0.1"), std::string::npos) << msg;
  EXPECT_NO_THROW(LoadScenario(f, {"radio_bridge.command_timeout_s=0.2"}));
}

// The camera filter defaults by model (hovercraft kalman, wheeled
// offset-free) unless a vehicle says otherwise; a bad choice is named, and
// offset-free is refused for a model without an input offset.
TEST(ScenarioTest, FanMapsActuatorModelIsAHovercraftNodesOnly) {
  const std::string text = ScenarioText("hovercraft_formation_3");
  const Scenario fans = LoadScenario(Write(
      "fan_maps", Replace(text, "{id: 2, role: follower,", "{id: 2, actuator_model: fan_maps, role: follower,")));
  EXPECT_FALSE(fans.vehicles[0].fan_maps);
  EXPECT_TRUE(fans.vehicles[1].fan_maps);
  const std::string bad = ErrorOf([&] {
    LoadScenario(Write("fan_maps", Replace(text, "{id: 2, role: follower,",
                                           "{id: 2, actuator_model: fans, role: follower,")));
  });
  EXPECT_NE(bad.find("actuator_model"), std::string::npos) << bad;
  EXPECT_NE(bad.find("fans"), std::string::npos) << bad;
  const std::string wheeled = ErrorOf([&] {
    LoadScenario(Write("fan_maps", Replace(ScenarioText("wheeled_formation_3"), "role: leader,",
                                           "actuator_model: fan_maps, role: leader,")));
  });
  EXPECT_NE(wheeled.find("a hovercraft controller's (this vehicle is a wheeled"), std::string::npos)
      << wheeled;
}

TEST(ScenarioTest, StateFilterDefaultsByModelAndIsNamedWhenBad) {
  EXPECT_EQ(LoadScenario(DRHC_SCENARIO_DIR "/hovercraft_formation_3.yaml").vehicles[0].state_filter,
            StateFilter::kKalman);
  EXPECT_EQ(
      LoadScenario(DRHC_SCENARIO_DIR "/wheeled_formation_3_camera.yaml").vehicles[0].state_filter,
      StateFilter::kOffsetFree);
  const std::string text = ScenarioText("hovercraft_formation_3");
  const std::string from = "{id: 2, role: follower,";
  const Scenario off = LoadScenario(
      Write("filter", Replace(text, from, "{id: 2, state_filter: none, role: follower,")));
  EXPECT_EQ(off.vehicles[0].state_filter, StateFilter::kKalman);
  EXPECT_EQ(off.vehicles[1].state_filter, StateFilter::kNone);
  try {
    LoadScenario(
        Write("filter", Replace(text, from, "{id: 2, state_filter: median, role: follower,")));
    ADD_FAILURE() << "state_filter: median loaded";
  } catch (const std::exception& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("state_filter"), std::string::npos) << msg;
    EXPECT_NE(msg.find("median"), std::string::npos) << msg;
  }
  try {
    LoadScenario(
        Write("filter", Replace(text, from, "{id: 2, state_filter: offset_free, role: follower,")));
    ADD_FAILURE() << "offset_free loaded for a hovercraft";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("state_filter"), std::string::npos) << e.what();
  }
}

TEST(ScenarioTest, RigMotorsAndBenchFansNameTheirSideAndRunOpenLoopOnly) {
  const Scenario sc = LoadScenario(DRHC_SCENARIO_DIR "/sysid_motor.yaml");
  ASSERT_EQ(sc.vehicles.size(), 6u);
  EXPECT_EQ(sc.vehicles[0].model, ModelKind::kMotor);
  EXPECT_EQ(SideOf(sc.testbed.plant.vehicles[0]), "left");
  EXPECT_EQ(SideOf(sc.testbed.plant.vehicles[3]), "right");
  const std::string text = ScenarioText("sysid_motor");
  const auto expect_named = [&](const std::string& from, const std::string& to,
                                const std::vector<std::string>& words) {
    try {
      LoadScenario(Write("motor", Replace(text, from, to)));
      ADD_FAILURE() << to << " loaded";
    } catch (const std::exception& e) {
      for (const std::string& w : words) {
        EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
      }
    }
  };
  expect_named("{id: 1, model: motor, side: left,", "{id: 1, model: motor, side: middle,",
               {"side", "middle"});
  expect_named("{id: 1, model: motor, side: left,", "{id: 1, model: motor,", {"side"});
  const std::string fan = ScenarioText("sysid_fan");
  try {
    LoadScenario(Write(
        "fan", Replace(fan, "{id: 1, model: fan, side: tail,", "{id: 1, model: fan, side: left,")));
    ADD_FAILURE() << "a fan with side: left loaded";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("tail or main"), std::string::npos) << e.what();
  }
  expect_named("{id: 1, role: open_loop, schedule: [{from_s: 5, volts: [0.2]}]}",
               "{id: 1, role: leader, reference: {type: line91}}", {"role", "open_loop"});
}

TEST(ScenarioTest, CompactFormDerivesEveryProcessSectionAndPort) {
  // wheeled_formation_6 is written in the compact form: one entry a vehicle.
  const Scenario sc = LoadScenario(DRHC_SCENARIO_DIR "/wheeled_formation_6.yaml");
  ASSERT_EQ(sc.vehicles.size(), 6u);
  EXPECT_EQ(sc.testbed.clock_master_address, "127.0.0.1:9100");
  EXPECT_EQ(sc.testbed.plant.address, "127.0.0.1:9101");
  EXPECT_EQ(sc.testbed.vision.address, "127.0.0.1:9102");
  EXPECT_EQ(sc.testbed.radio.address, "127.0.0.1:9103");
  EXPECT_EQ(sc.testbed.vision.nodes.at(6), "127.0.0.1:9115");  // the 6th vehicle's node
  ASSERT_EQ(sc.testbed.radio.channels.size(), 6u);
  EXPECT_EQ(sc.testbed.radio.channels[5].second, std::vector<double>({0.0, 0.0}));
  EXPECT_EQ(sc.testbed.plant.vehicles[4].parameter_seed, 5u);  // defaults to the id
  EXPECT_TRUE(sc.testbed.plant.vehicles[4].simulated);
  EXPECT_EQ(sc.Find(2)->neighbours.size(), 4u);
  EXPECT_DOUBLE_EQ(sc.Find(2)->neighbours[0].weight, 3.0);
  // Twelve vehicles fit on one screen.
  const std::string twelve = DRHC_SCENARIO_DIR "/examples/wheeled_lattice_12.yaml";
  EXPECT_EQ(LoadScenario(twelve).vehicles.size(), 12u);
  std::ifstream in(twelve);
  const auto lines = std::count(std::istreambuf_iterator<char>(in), {}, '\n');
  EXPECT_LE(lines, 40);
}

TEST(ScenarioTest, UnknownKeysAreErrorsNamingFileKeyAndValue) {
  const std::string path =
      Write("typo", Replace(ScenarioText("wheeled_formation_2"), "sigma_position_m: 0.002",
                            "sigma_positon_m: 0.002"));
  const std::string e = ErrorOf([&] { LoadScenario(path); });
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("vision_emulator.sigma_positon_m"), std::string::npos) << e;
  EXPECT_NE(e.find("0.002"), std::string::npos) << e;
  // In a compact vehicle entry: the key lands in its fleet entry.
  const std::string compact = Write(
      "typo_compact", Replace(ScenarioText("wheeled_formation_3"), "role: leader", "rol: leader"));
  const std::string c = ErrorOf([&] { LoadScenario(compact); });
  EXPECT_NE(c.find("rol"), std::string::npos) << c;
  // An unknown top-level key of the compact form.
  const std::string top = Write(
      "typo_top", Replace(ScenarioText("wheeled_formation_3"), "base_port: 9100", "base_prt: 9100"));
  const std::string t = ErrorOf([&] { LoadScenario(top); });
  EXPECT_NE(t.find("base_prt"), std::string::npos) << t;
}

TEST(ScenarioTest, OverridesSetKeysAndNameTheOptionWhenWrong) {
  const std::string f = DRHC_SCENARIO_DIR "/wheeled_formation_3.yaml";
  const Scenario sc = LoadScenario(
      f, {"rhc.period_s=0.05", "vehicles[2].neighbours[1].r_ij=0.2", "duration_s=7",
          "fleet.vehicles.0.reference={type: circle, center: [1, 1], radius_m: 0.5}"});
  EXPECT_DOUBLE_EQ(sc.rhc.period_s, 0.05);
  EXPECT_DOUBLE_EQ(sc.Find(3)->neighbours[1].r_ij_m, 0.2);
  EXPECT_DOUBLE_EQ(sc.duration_s, 7.0);
  EXPECT_EQ(sc.Find(1)->reference->type, "circle");
  // A key the file leaves to its default can be set.
  EXPECT_DOUBLE_EQ(LoadScenario(f, {"vision_emulator.drop_probability=0.1"})
                       .testbed.vision.camera.drop_probability,
                   0.1);
  const auto expect = [&](const std::string& option, std::vector<std::string> words) {
    const std::string e = ErrorOf([&] { LoadScenario(f, {option}); });
    ASSERT_FALSE(e.empty()) << option << " was accepted";
    words.push_back("--set " + option);
    for (const std::string& w : words) EXPECT_NE(e.find(w), std::string::npos) << e;
  };
  expect("fleet.rhc.perod_s=0.05", {"fleet.rhc.perod_s", "unknown"});
  expect("fleet.rhc.period_s=abc", {"fleet.rhc.period_s", "abc"});
  expect("fleet.vehicles[7].role=leader", {"index"});
  expect("no_equals_sign", {"KEY=VALUE"});
  // The resolved form is what the processes read: it loads to the same scenario.
  const std::string resolved = Write("resolved", ResolvedScenarioYaml(f, {"rhc.period_s=0.05"}));
  EXPECT_DOUBLE_EQ(LoadScenario(resolved).rhc.period_s, 0.05);
  EXPECT_EQ(LoadScenario(resolved).testbed.vision.nodes.at(3), "127.0.0.1:9112");
}

TEST(ScenarioTest, CentralizedModeNeedsOneModelAndNoOpenLoopVehicle) {
  const std::string f = DRHC_SCENARIO_DIR "/wheeled_formation_3.yaml";
  EXPECT_EQ(LoadScenario(f).mode, FleetMode::kDecentralized);
  EXPECT_EQ(LoadScenario(f, {"mode=centralized"}).mode, FleetMode::kCentralized);
  const auto expect = [&](const std::string& file, std::vector<std::string> set,
                          std::vector<std::string> words) {
    const std::string e = ErrorOf([&] { LoadScenario(file, set); });
    ASSERT_FALSE(e.empty()) << "accepted";
    for (const std::string& w : words) EXPECT_NE(e.find(w), std::string::npos) << e;
  };
  expect(f, {"mode=central"}, {"fleet.mode", "central"});
  // A step test's open-loop vehicle has no place in a joint solve.
  expect(DRHC_SCENARIO_DIR "/sysid_wheeled.yaml", {"fleet.mode=centralized"},
         {"fleet.mode", "open_loop"});
  // The fault schedule names the one controller process.
  expect(f, {"mode=centralized", "faults=[{at_s: 1, kill: node_2}]"}, {"node_2", "central"});
  EXPECT_EQ(LoadScenario(f, {"mode=centralized", "faults=[{at_s: 1, kill: central}]"})
                .faults.front()
                .process,
            "central");
}

// The fault schedule's clock step: clock_master only, a nonzero by_s in
// whole microseconds, in the facts the launcher reads.
TEST(ScenarioTest, AClockStepIsClockMastersAndNeedsANonzeroStep) {
  const std::string f = DRHC_SCENARIO_DIR "/wheeled_formation_3.yaml";
  const Scenario s =
      LoadScenario(f, {"faults=[{at_s: 4, step_clock: clock_master, by_s: -0.0250004}]"});
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_EQ(s.faults[0].action, FaultEvent::Action::kStepClock);
  EXPECT_EQ(ToString(s.faults[0].action), "step_clock");
  EXPECT_DOUBLE_EQ(s.faults[0].by_s, -0.025);
  EXPECT_NE(ScenarioFactsYaml(LoadScenario(
                f, {"faults=[{at_s: 4, step_clock: clock_master, by_s: 0.5}]"}))
                .find("by_s: 0.5"),
            std::string::npos);
  const auto expect = [&](const std::string& faults, std::vector<std::string> words) {
    const std::string e = ErrorOf([&] { LoadScenario(f, {"faults=" + faults}); });
    ASSERT_FALSE(e.empty()) << faults << " accepted";
    for (const std::string& w : words) EXPECT_NE(e.find(w), std::string::npos) << e;
  };
  expect("[{at_s: 4, step_clock: node_2, by_s: 0.5}]", {"step_clock", "node_2", "monotonic"});
  expect("[{at_s: 4, step_clock: clock_master}]", {"step_clock", "by_s"});
  expect("[{at_s: 4, step_clock: clock_master, by_s: 0}]", {"by_s", "no step"});
  expect("[{at_s: 4, step_clock: clock_master, by_s: 7200}]", {"by_s", "7200"});
  expect("[{at_s: 4, step_clock: clock_master, kill: node_2, by_s: 1}]",
         {"exactly one", "step_clock"});
}

// A node's estimator models what lies between its Commands and its motors
// (common/node/state_estimate.h): through the radio, its latency and half a
// frame, its rate limit, its K and its T_cmd; a simulated vehicle's direct
// channel plays from the first Command, at once, with the same T_cmd.
TEST(ScenarioTest, ANodeModelsItsRadioAndASimulatedVehicleItsDirectChannel) {
  const Scenario sc =
      LoadScenario(DRHC_SCENARIO_DIR "/wheeled_formation_3_mixed_a.yaml",
                   {"radio_bridge.valid_commands_to_arm=5", "radio_bridge.command_timeout_s=0.3"});
  const ActuatorLink camera = NodeConfigOf(sc, 1).actuator;  // the leader, through the radio
  EXPECT_EQ(camera.commands_to_arm, 5);
  EXPECT_DOUBLE_EQ(camera.command_timeout_s, 0.3);
  EXPECT_DOUBLE_EQ(camera.delay_s, 0.005 + 0.5 / 50.0);
  EXPECT_DOUBLE_EQ(camera.rate_limit_v_per_s, 200.0);
  const ActuatorLink simulated = NodeConfigOf(sc, 2).actuator;
  EXPECT_EQ(simulated.commands_to_arm, 1);
  EXPECT_DOUBLE_EQ(simulated.command_timeout_s, 0.3);
  EXPECT_DOUBLE_EQ(simulated.delay_s, 0.0);
  EXPECT_TRUE(std::isinf(simulated.rate_limit_v_per_s));
}

TEST(ScenarioTest, NeighbourhoodModeGivesEachNodeItsNeighboursAndRefusesWhatItLacks) {
  const std::string f = DRHC_SCENARIO_DIR "/wheeled_formation_3.yaml";
  const Scenario sc = LoadScenario(f, {"mode=neighbourhood"});
  EXPECT_EQ(sc.mode, FleetMode::kNeighbourhood);
  EXPECT_EQ(ToString(sc.mode), "neighbourhood");
  // Vehicle 3 estimates 1 and 2, in its neighbours' order; every node shares
  // its inputs (its followers measure ε against them).
  const NodeConfig c3 = NodeConfigOf(sc, 3);
  ASSERT_EQ(c3.neighbourhood.size(), 2u);
  EXPECT_EQ(c3.neighbourhood[0].id, 1);
  EXPECT_EQ(c3.neighbourhood[1].id, 2);
  EXPECT_TRUE(NodeConfigOf(sc, 1).neighbourhood.empty());
  EXPECT_TRUE(NodeConfigOf(sc, 1).share_inputs);
  EXPECT_FALSE(NodeConfigOf(LoadScenario(f), 1).share_inputs);
  const auto expect = [&](const std::string& file, std::vector<std::string> set,
                          std::vector<std::string> words) {
    const std::string e = ErrorOf([&] { LoadScenario(file, set); });
    ASSERT_FALSE(e.empty()) << "accepted";
    for (const std::string& w : words) EXPECT_NE(e.find(w), std::string::npos) << e;
  };
  expect(f, {"mode=neighbourhood", "rhc.separation_m=0.05"}, {"fleet.mode", "separation_m"});
  expect(f, {"mode=neighbourhood", "rhc.prediction=sigma_shift"}, {"fleet.mode", "sigma_shift"});
  expect(f, {"mode=neighbourhood", "rhc.leader_governor_m=0.05"}, {"fleet.mode", "governor"});
}

// The separation term's form and horizon reach every controller but an
// open-loop vehicle's; a bad form or a negative horizon is named.
TEST(ScenarioTest, SeparationFormAndHorizonReachTheControllersAndBadOnesAreNamed) {
  const std::string f = DRHC_SCENARIO_DIR "/wheeled_formation_3.yaml";
  const Scenario sc = LoadScenario(f, {"rhc.separation_m=0.05", "rhc.separation_form=distance",
                                       "rhc.separation_horizon_s=0.3"});
  for (const FleetVehicle& v : sc.vehicles) {
    EXPECT_EQ(v.controller.cost.separation_form, SeparationForm::kDistance) << v.id;
    EXPECT_DOUBLE_EQ(v.controller.cost.separation_horizon_s, 0.3) << v.id;
  }
  const CostConfig plain = LoadScenario(f).vehicles[0].controller.cost;
  EXPECT_EQ(plain.separation_form, SeparationForm::kHalfPlane);
  EXPECT_DOUBLE_EQ(plain.separation_horizon_s, 0.2);
  const std::string form = ErrorOf([&] { LoadScenario(f, {"rhc.separation_form=voronoi"}); });
  EXPECT_NE(form.find("separation_form"), std::string::npos) << form;
  EXPECT_NE(form.find("voronoi"), std::string::npos) << form;
  const std::string horizon = ErrorOf([&] { LoadScenario(f, {"rhc.separation_horizon_s=-1"}); });
  EXPECT_NE(horizon.find("separation_horizon_s"), std::string::npos) << horizon;
  // In fleet order only the later vehicle keeps apart: the whole distance.
  EXPECT_EQ(LoadScenario(f, {"rhc.separation_priority=fleet_order"})
                .vehicles[1].controller.cost.separation_form,
            SeparationForm::kDistance);
  const std::string ordered = ErrorOf([&] {
    LoadScenario(f, {"rhc.separation_priority=fleet_order", "rhc.separation_form=halfplane"});
  });
  EXPECT_NE(ordered.find("separation_form"), std::string::npos) << ordered;
  EXPECT_NE(ordered.find("fleet_order"), std::string::npos) << ordered;
}

TEST(ScenarioTest, TheLeadersNodeCanBeTheClock) {
  const std::string f = DRHC_SCENARIO_DIR "/wheeled_formation_3.yaml";
  const TestbedConfig plain = LoadScenario(f).testbed;
  EXPECT_FALSE(plain.clock_from_leader());
  EXPECT_EQ(plain.clock_master_sender, wire::kClockMasterSender);
  const Scenario s = LoadScenario(f, {"clock=leader"});
  ASSERT_TRUE(s.testbed.clock_from_leader());
  EXPECT_EQ(s.testbed.time_source_vehicle, std::optional<int>(1));  // the first leader
  EXPECT_EQ(s.testbed.clock_master_address, s.testbed.vision.nodes.at(1));
  EXPECT_EQ(s.testbed.clock_master_sender, 1);
  // Every process reads the same: plant_sim loads only the testbed sections.
  const std::string resolved = ResolvedScenarioYaml(f, {"clock=leader"});
  const auto path = std::filesystem::temp_directory_path() / "leader_clock_test.yaml";
  std::ofstream(path) << resolved;
  EXPECT_EQ(LoadTestbedConfig(path.string()).clock_master_address, s.testbed.vision.nodes.at(1));
  std::filesystem::remove(path);
  // No clock_master to kill, a bad source named, no leader node when centralized.
  const auto expect = [&](std::vector<std::string> set, std::vector<std::string> words) {
    const std::string e = ErrorOf([&] { LoadScenario(f, set); });
    ASSERT_FALSE(e.empty()) << "accepted";
    for (const std::string& w : words) EXPECT_NE(e.find(w), std::string::npos) << e;
  };
  expect({"clock=sundial"}, {"clock", "sundial", "leader"});
  expect({"clock=leader", "faults=[{at_s: 1, kill: clock_master}]"}, {"clock_master"});
  expect({"clock=leader", "mode=centralized"}, {"clock", "decentralized"});
}

TEST(ModelKindTest, OneTableNamesEveryKindWithItsSizesAndSides) {
  for (const ModelKind k : {ModelKind::kWheeled, ModelKind::kHovercraft, ModelKind::kAngle,
                            ModelKind::kMotor, ModelKind::kFan}) {
    EXPECT_EQ(ModelKindNamed(ToString(k)), k);
    EXPECT_EQ(Facts(k).kind, k);
  }
  EXPECT_EQ(ModelKindNamed("boat"), std::nullopt);
  EXPECT_EQ(Facts(ModelKind::kHovercraft).nx, 6);
  EXPECT_EQ(Facts(ModelKind::kHovercraft).pose_x, HovercraftModel::kX);
  EXPECT_STREQ(Facts(ModelKind::kMotor).sides[1], "right");
  EXPECT_TRUE(Facts(ModelKind::kFan).test_stand);
  EXPECT_LT(Facts(ModelKind::kFan).pose_theta, 0);  // a bench fan is not seen
}

}  // namespace
}  // namespace drhc
