// Settings of the testbed processes (plant_sim, vision_emulator, radio_bridge)
// from one YAML file; the scenario format of later issues embeds these same
// sections. Validated once at load; errors name the file, key and value.
//
//   key_file: fleet.key                 # optional: signing on
//   clock_master: {address: 127.0.0.1:9100}
//   plant_sim:
//     address: 127.0.0.1:9101
//     step_s: 0.001                     # RK4 step
//     truth_hz: 100
//     log: plant.csv
//     vehicles:
//       - {id: 1, model: wheeled, initial_state: [1, 1, 0, 0, 0], parameter_seed: 11,
//          simulated: false}
//       - {id: 2, model: motor, side: left, initial_state: [0, 0]}   # rig, [ω φ]
//       - {id: 3, model: fan, side: tail, initial_state: [0]}        # bench, [V̄]
//   vision_emulator:
//     address: 127.0.0.1:9102
//     rate_hz: 25, sigma_position_m: 0.002, sigma_angle_rad: 0.01,
//     differencing: central, delay_min_s: 0.02, delay_max_s: 0.06,
//     drop_probability: 0, seed: 1, log: vision.csv
//     nodes: [{id: 1, address: 127.0.0.1:9110}]   # where each vehicle's frames go
//   radio_bridge:
//     address: 127.0.0.1:9103
//     frame_hz: 50, dac_bits: 12, range_min_v: -10, range_max_v: 10,
//     rate_limit_v_per_s: 200, valid_commands_to_arm: 3, command_timeout_s: 0.25,
//     latency_s: 0.005, loss_probability: 0, seed: 1, log: radio.csv
//     channels: [{id: 1, neutral_v: [0, 0]}]
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/sim/radio.h"
#include "common/sim/vision.h"
#include "common/wire/codec.h"

namespace drhc {

struct VehicleConfig {
  int id = 1;
  std::string model = "wheeled";  // wheeled | hovercraft | angle | motor | fan
  // A motor on the identification rig (model motor): which of the vehicle's
  // two motors, left (Table 1) or right (Table 2); a fan on the bench (model
  // fan): the hovercraft's tail (Table 4) or main (Table 5) one.
  std::string motor_side;
  std::vector<double> initial_state;
  std::uint64_t parameter_seed = 1;
  // Mixed reality (thesis Fig.96-99): a simulated vehicle bypasses the camera
  // and the radio; plant_sim sends its exact state to its node and plays out
  // the node's Commands itself.
  bool simulated = false;
};

// A test stand rather than a vehicle: a motor on its rig (model motor) or
// a fan on its bench (model fan). It has one input and runs open loop only;
// its node is the angle-only one, whose [r θ] state carries the camera's
// view of a rig's cross bar (a bench is not seen).
inline bool IsTestStand(const std::string& model) { return model == "motor" || model == "fan"; }

struct TestbedConfig {
  std::string file;
  std::optional<wire::Key> key;
  std::string clock_master_address;
  struct Plant {
    std::string address, log;
    double step_s = 0.001, truth_hz = 100.0;
    std::vector<VehicleConfig> vehicles;
  } plant;
  struct Vision {
    std::string address, log;
    VisionConfig camera;
    std::map<int, std::string> nodes;  // vehicle id → its node's address
  } vision;
  struct Radio {
    std::string address, log;
    RadioConfig channel;  // neutral_v per channel below
    double latency_s = 0.005, loss_probability = 0.0;
    std::uint64_t seed = 1;
    std::vector<std::pair<int, std::vector<double>>> channels;  // vehicle id → neutral
  } radio;
};

// Throws ConfigError naming the file, the key and the bad value.
TestbedConfig LoadTestbedConfig(const std::string& path);

}  // namespace drhc
