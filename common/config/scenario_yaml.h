// A scenario file as the loaders read it: the compact form expanded to the
// long one, then every --set override applied. The long form has one section
// per process (clock_master, plant_sim, vision_emulator, radio_bridge) and
// the fleet; the compact form has one entry per vehicle and derives the
// rest:
//
//   duration_s: 30
//   base_port: 9200        # clock_master 9200, plant_sim +1, vision_emulator +2,
//   host: 127.0.0.1        # radio_bridge +3, the k-th vehicle's node +10+k
//   rhc: {control_points: 4}                   # fleet.rhc
//   camera: {sigma_position_m: 0.002}          # vision_emulator settings
//   radio: {latency_s: 0.005}                  # radio_bridge settings
//   plant: {step_s: 0.001}                     # plant_sim settings
//   obstacles: [...]; lockstep: {...}; seed: 1; key_file: ...   # as in the long form
//   vehicles:
//     - {id: 1, model: wheeled, initial_state: [2.37, 0.88, 0, 0, 0], simulated: true,
//        role: leader, reference: {type: circle76}}
//     - {id: 2, model: wheeled, initial_state: [...], role: follower,
//        neighbours: [{id: 1, r_ij: 0.1}], weights: {...}, solver: {...}}
//
// A vehicle entry's host (default: the top-level host) is where its node
// runs: its node address is host:base_port+10+k. Its plant keys (model,
// initial_state, parameter_seed, which
// defaults to the vehicle id, simulated, side) go to plant_sim.vehicles, its
// neutral_v (default: zero volts) to its radio_bridge channel (vehicles
// that are not simulated), everything else to its fleet.vehicles entry. A
// relative nominal_params path is made absolute (relative to the file), so
// the resolved form can be written anywhere.
//
// An override is KEY=VALUE with KEY a dotted path (fleet.rhc.period_s,
// vehicles[2].role or vehicles.2.role for the third entry) and VALUE YAML
// (0.05, [1, 2], {type: circle76}); it may add a key the file leaves to its
// default. Keys the loader does not know are errors after loading
// (LoadScenario), naming the option when an override put them there.
#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace drhc {

// Throws ConfigError naming the file (or the option), the key and the value.
YAML::Node ResolveScenarioYaml(const std::string& path, const std::vector<std::string>& overrides);

// The key paths the overrides set, as ConfigNode::UnreadKeys names them
// (a.b[2].c), paired with the option's text.
std::vector<std::pair<std::string, std::string>> OverriddenKeys(
    const std::vector<std::string>& overrides);

}  // namespace drhc
