// The settings of the testbed processes (plant_sim, vision_emulator,
// radio_bridge): plain structs, read from a scenario's testbed sections by
// common/config/testbed_config.h (LoadTestbedConfig), which documents the
// YAML.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/link/link_faults.h"
#include "common/models/actuators.h"
#include "common/models/kind.h"
#include "common/sim/radio.h"
#include "common/sim/vision.h"
#include "common/wire/codec.h"

namespace drhc {

struct VehicleConfig {
  int id = 1;
  ModelKind model = ModelKind::kWheeled;
  // A test stand's side, as an index into Facts(model).sides: a rig motor's
  // left (0, Table 1) or right (1, Table 2) one, a bench fan's tail (0,
  // Table 4) or main (1, Table 5) one.
  int side = 0;
  std::vector<double> initial_state;
  std::uint64_t parameter_seed = 1;
  // Mixed reality (thesis Fig.96-99): a simulated vehicle bypasses the camera
  // and the radio; plant_sim sends its exact state to its node and plays out
  // the node's Commands itself.
  bool simulated = false;
  // What its drive does beyond the controller's model (ideal by default).
  ActuatorSettings actuators;
};

// A test stand's side by name ("left", "tail", ...); empty for a vehicle.
inline std::string SideOf(const VehicleConfig& v) { return Facts(v.model).sides[v.side]; }

struct TestbedConfig {
  std::string file;
  std::optional<wire::Key> key;
  std::string key_file;  // where key came from, as the scenario gives it (empty: none)
  LinkFaultSettings link_faults;  // `link_faults:`: none unless set
  // The time source: clock_master's address and sender id (0xFFFF), or with
  // `clock: leader` the leader's node's (its vehicle id).
  std::string clock_master_address;
  std::uint16_t clock_master_sender = 0xFFFF;  // wire::kClockMasterSender
  std::optional<int> time_source_vehicle;  // with clock: leader, whose node serves time
  bool clock_from_leader() const { return time_source_vehicle.has_value(); }
  struct Plant {
    std::string address, log;
    double step_s = 0.001, truth_hz = 100.0;
    // A radio-driven vehicle's receiver holds neutral after this long
    // without a frame (10 frames at 50 Hz).
    double receiver_timeout_s = 0.2;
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
    // Frames go out at global times k / frame_hz + frame_phase_s, in
    // lockstep and in the process alike: where the frames fall between the
    // nodes' steps (at k·δ) changes what a late Command costs.
    double frame_phase_s = 0.0;
    std::uint64_t seed = 1;
    // Beyond the thesis: every frame, each radio-driven vehicle's node is
    // also sent the frame's Actuation, which says which Command it played
    // (as a Truth does for a simulated vehicle). Off: the thesis's one-way radio.
    bool report_played = false;
    std::vector<std::pair<int, std::vector<double>>> channels;  // vehicle id → neutral
  } radio;
  // The viewer process (viewer/main.cc), a listener: empty address, none.
  // With one, plant_sim sends it every Truth, vision_emulator every frame
  // and each node its StatePlan and NodeStatus every step.
  struct Viewer {
    std::string address;
    bool on() const { return !address.empty(); }
  } viewer;
};

}  // namespace drhc
