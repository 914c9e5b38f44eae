// Loads the settings of the testbed processes (plant_sim, vision_emulator,
// radio_bridge; common/testbed/settings.h) from a scenario's sections. Validated once at load; errors name the file, key and value.
//
//   key_file: fleet.key                 # optional: signing on
//   clock: clock_master                 # or leader: the leader's node serves time (Fig.103)
//   clock_master: {address: 127.0.0.1:9100}   # (not needed with clock: leader)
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
//   viewer: {address: 127.0.0.1:9104}   # optional: the browser view's process
#pragma once

#include <string>

#include "common/config/yaml_config.h"
#include "common/testbed/settings.h"

namespace drhc {

// The testbed sections of a scenario file (long or compact form:
// common/config/scenario_yaml.h). Throws ConfigError naming the file, the
// key and the bad value.
TestbedConfig LoadTestbedConfig(const std::string& path);
// The same from a resolved document (the scenario loader reads the file once).
TestbedConfig LoadTestbedConfig(const ConfigNode& root);

}  // namespace drhc
