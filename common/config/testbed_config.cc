#include "common/config/testbed_config.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/config/scenario_yaml.h"
#include "common/config/yaml_config.h"
#include "common/link/envelope.h"
#include "common/net/udp_endpoint.h"

namespace drhc {
namespace {

std::string Address(const ConfigNode& n, const std::string& key) {
  const std::string a = n.String(key);
  try {
    net::ParseEndpoint(a);
  } catch (const std::invalid_argument& e) {
    n.Fail(key, e.what());
  }
  return a;
}

// A vehicle's id, which is also its node's sender id on the wire: ids from
// 0xFF00 up are the testbed processes' own (plant_sim 0xFF01, vision_emulator
// 0xFF02, radio_bridge 0xFF03, clock_master 0xFFFF).
int VehicleId(const ConfigNode& n) {
  const std::int64_t id = n.Integer("id", 0, 0, 65535);
  if (id >= kFirstTestbedSender) {
    n.Fail("id", "vehicle ids go up to 65279: " + std::to_string(id) +
                     " is in 65280-65535 (0xFF00-0xFFFF), the testbed processes' sender ids");
  }
  return static_cast<int>(id);
}

// Every address a process binds, once: a second process on one address
// would never see its datagrams.
class AddressBook {
 public:
  void Add(const ConfigNode& n, const std::string& key, const std::string& address,
           const std::string& owner) {
    const auto e = net::ParseEndpoint(address);
    for (const auto& [other, who] : seen_) {
      if (other == e) n.Fail(key, address + " is already " + who + "'s address");
    }
    seen_.emplace_back(e, owner);
  }

 private:
  std::vector<std::pair<net::udp::endpoint, std::string>> seen_;
};

}  // namespace

TestbedConfig LoadTestbedConfig(const std::string& path) {
  return LoadTestbedConfig(ConfigNode::Of(path, ResolveScenarioYaml(path, {})));
}

namespace {

// One link's faults (`link_faults.all` or a kind), over base.
LinkFaultConfig LoadLinkFault(const ConfigNode& n, LinkFaultConfig base) {
  base.loss = n.Number("loss", base.loss, 0.0, 1.0);
  base.burst_enter = n.Number("burst_enter", base.burst_enter, 0.0, 1.0);
  base.burst_exit = n.Number("burst_exit", base.burst_exit, 1e-6, 1.0);
  base.burst_loss = n.Number("burst_loss", base.burst_loss, 0.0, 1.0);
  base.delay_s = n.Number("delay_s", base.delay_s, 0.0, 10.0);
  base.jitter_s = n.Number("jitter_s", base.jitter_s, 0.0, 10.0);
  base.reorder = n.Number("reorder", base.reorder, 0.0, 1.0);
  base.reorder_s = n.Number("reorder_s", base.reorder_s, 0.0, 10.0);
  base.duplicate = n.Number("duplicate", base.duplicate, 0.0, 1.0);
  base.corrupt = n.Number("corrupt", base.corrupt, 0.0, 1.0);
  if (n.Has("blackouts")) {
    base.blackouts_s.clear();
    const ConfigNode bs = n["blackouts"];
    for (std::size_t i = 0; i < bs.size(); ++i) {
      const double from = bs[i].Number("from_s", 0.0, -1e6, 1e6);
      const double to = bs[i].Number("to_s", 0.0, -1e6, 1e6);
      if (!(to > from)) {
        bs[i].Fail("to_s", "a blackout ends after it starts (from_s " + std::to_string(from) +
                               ", to_s " + std::to_string(to) + ")");
      }
      base.blackouts_s.emplace_back(from, to);
    }
  }
  return base;
}

// `actuators:` of a node (a plant vehicle, or plant_sim for all): `ideal`,
// `real` (ActuatorSettings::Real), or a map of the settings. Strict (a
// vehicle's own): a setting its kind does not have is an error; otherwise
// (plant_sim's) each vehicle takes what fits it.
ActuatorSettings LoadActuators(const ConfigNode& owner, ModelKind kind, bool strict) {
  const ActuatorSettings real = ActuatorSettings::Real(kind);
  if (!owner.HasMap("actuators")) {
    const std::string preset = owner.String("actuators");
    if (preset == "ideal") return {};
    if (preset == "real") return real;
    owner.Fail("actuators", "expected ideal, real or a map of fan_maps, dead_band_v, "
                            "battery_sag_per_min, got '" + preset + "'");
  }
  const ConfigNode a = owner["actuators"];
  ActuatorSettings s;
  const bool hovercraft = kind == ModelKind::kHovercraft, wheeled = kind == ModelKind::kWheeled;
  const auto refuse = [&](const char* key, bool fits) {
    if (strict && !fits && a.Has(key)) {
      a.Fail(key, std::string("a ") + ToString(kind) + " has no " + key +
                      " (fan_maps: hovercraft; dead_band_v, battery_sag_per_min: wheeled)");
    }
    return fits;
  };
  if (refuse("fan_maps", hovercraft)) s.fan_maps = a.Bool("fan_maps", false);
  if (refuse("dead_band_v", wheeled)) s.dead_band_v = a.Number("dead_band_v", 0.0, 0.0, 5.0);
  if (refuse("battery_sag_per_min", wheeled)) {
    s.battery_sag_per_min = a.Number("battery_sag_per_min", 0.0, 0.0, 0.5);
  }
  if (!strict) {  // plant_sim's map: the keys a kind lacks are read, not unknown
    a.Has("fan_maps");
    a.Has("dead_band_v");
    a.Has("battery_sag_per_min");
  }
  return s;
}

}  // namespace

TestbedConfig LoadTestbedConfig(const ConfigNode& root) {
  TestbedConfig c;
  c.file = root.file();
  if (root.Has("key_file")) {
    try {
      c.key_file = root.String("key_file");
      c.key = wire::LoadKeyFile(c.key_file);
    } catch (const std::runtime_error& e) {
      root.Fail("key_file", e.what());
    }
  }
  if (root.Has("link_faults")) {
    const ConfigNode lf = root["link_faults"];
    // By default the scenario's seed (scripts/experiment --seed), so that
    // seeds vary the faults with the rest.
    const std::int64_t scenario_seed = root.Has("seed") ? root.Integer("seed", 1, 0, 1LL << 52) : 1;
    c.link_faults.seed = static_cast<std::uint64_t>(lf.Integer("seed", scenario_seed, 0, 1LL << 52));
    const LinkFaultConfig all = lf.Has("all") ? LoadLinkFault(lf["all"], {}) : LinkFaultConfig{};
    for (int k = 0; k < kLinkKinds; ++k) {
      const std::string name = ToString(static_cast<LinkKind>(k));
      c.link_faults.links[k] = lf.Has(name) ? LoadLinkFault(lf[name], all) : all;
    }
  }
  // The time source (`clock:`): clock_master (default), or the leader's
  // node (Fig.103), resolved below once the nodes' addresses are known.
  bool from_leader = false;
  if (root.Has("clock")) {
    const std::string source = root.String("clock");
    if (source != "clock_master" && source != "leader") {
      root.Fail("clock", "expected clock_master or leader, got '" + source + "'");
    }
    from_leader = source == "leader";
  }
  AddressBook addresses;
  if (!from_leader || root.Has("clock_master")) {
    c.clock_master_address = Address(root["clock_master"], "address");
    if (!from_leader) {
      addresses.Add(root["clock_master"], "address", c.clock_master_address, "clock_master");
    }
  }

  const ConfigNode p = root["plant_sim"];
  c.plant.address = Address(p, "address");
  addresses.Add(p, "address", c.plant.address, "plant_sim");
  c.plant.log = p.String("log", "plant.csv");
  c.plant.step_s = p.Number("step_s", 0.001, 1e-5, 1e-3);  // ≥ 1 kHz
  c.plant.truth_hz = p.Number("truth_hz", 100.0, 100.0, 1000.0);
  c.plant.receiver_timeout_s = p.Number("receiver_timeout_s", 0.2, 0.01, 10.0);
  // `actuators:` for every vehicle (each gets what fits its kind), or per
  // vehicle (where a setting that does not fit is an error).
  const std::optional<ConfigNode> fleet_actuators =
      p.Has("actuators") ? std::optional<ConfigNode>(p) : std::nullopt;
  const ConfigNode vs = p["vehicles"];
  if (vs.size() == 0) p.Fail("vehicles", "needs at least one vehicle");
  for (std::size_t i = 0; i < vs.size(); ++i) {
    const ConfigNode v = vs[i];
    VehicleConfig vc;
    vc.id = VehicleId(v);
    for (const VehicleConfig& other : c.plant.vehicles) {
      if (other.id == vc.id) v.Fail("id", "vehicle " + std::to_string(vc.id) + " is listed twice");
    }
    const std::string model = v.String("model");
    const auto kind = ModelKindNamed(model);
    if (!kind) v.Fail("model", "expected " + ModelKindNames() + ", got '" + model + "'");
    vc.model = *kind;
    const ModelFacts& facts = Facts(vc.model);
    if (*facts.sides[0]) {
      const std::string side = v.String("side");
      if (side != facts.sides[0] && side != facts.sides[1]) {
        v.Fail("side", "a " + model + " is " + facts.sides[0] + " or " + facts.sides[1] +
                           ", got '" + side + "'");
      }
      vc.side = side == facts.sides[0] ? 0 : 1;
    }
    vc.initial_state = v.Numbers("initial_state");
    const std::size_t nx = static_cast<std::size_t>(facts.nx);
    if (vc.initial_state.size() != nx) {
      v.Fail("initial_state", "a " + model + " state has " + std::to_string(nx) +
                                  " entries, got " + std::to_string(vc.initial_state.size()));
    }
    vc.parameter_seed = static_cast<std::uint64_t>(v.Integer("parameter_seed", 1, 0, 1LL << 52));
    vc.simulated = v.Bool("simulated", false);
    if (v.Has("actuators")) {
      vc.actuators = LoadActuators(v, vc.model, /*strict=*/true);
    } else if (fleet_actuators) {
      vc.actuators = LoadActuators(*fleet_actuators, vc.model, /*strict=*/false);
    }
    c.plant.vehicles.push_back(vc);
  }

  const ConfigNode v = root["vision_emulator"];
  c.vision.address = Address(v, "address");
  addresses.Add(v, "address", c.vision.address, "vision_emulator");
  c.vision.log = v.String("log", "vision.csv");
  VisionConfig& cam = c.vision.camera;
  cam.rate_hz = v.Number("rate_hz", 25.0, 1.0, 200.0);
  cam.sigma_position_m = v.Number("sigma_position_m", 0.002, 0.0, 1.0);
  cam.sigma_angle_rad = v.Number("sigma_angle_rad", 0.01, 0.0, 1.0);
  const std::string diff = v.String("differencing", "central");
  if (diff != "central" && diff != "backward") {
    v.Fail("differencing", "expected central or backward, got '" + diff + "'");
  }
  cam.differencing = diff == "central" ? Differencing::kCentral : Differencing::kBackward;
  cam.delay_max_s = v.Number("delay_max_s", 0.06, 0.0, 1.0);
  cam.delay_min_s = v.Number("delay_min_s", 0.02, 0.0, cam.delay_max_s);
  cam.drop_probability = v.Number("drop_probability", 0.0, 0.0, 1.0);
  cam.seed = static_cast<std::uint64_t>(v.Integer("seed", 1, 0, 1LL << 52));
  const ConfigNode nodes = v["nodes"];
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const int id = VehicleId(nodes[i]);
    const std::string address = Address(nodes[i], "address");
    if (!c.vision.nodes.emplace(id, address).second) {
      nodes[i].Fail("id", "vehicle " + std::to_string(id) + " is listed twice");
    }
    addresses.Add(nodes[i], "address", address, "node " + std::to_string(id));
  }
  // A simulated vehicle's truth goes to its node (mixed reality).
  for (std::size_t i = 0; i < vs.size(); ++i) {
    const VehicleConfig& vc = c.plant.vehicles[i];
    if (vc.simulated && !c.vision.nodes.count(vc.id)) {
      vs[i].Fail("simulated", "vehicle " + std::to_string(vc.id) +
                                  " needs a vision_emulator.nodes entry (its node's address)");
    }
  }

  const ConfigNode r = root["radio_bridge"];
  c.radio.address = Address(r, "address");
  addresses.Add(r, "address", c.radio.address, "radio_bridge");
  c.radio.log = r.String("log", "radio.csv");
  RadioConfig& ch = c.radio.channel;
  ch.frame_hz = r.Number("frame_hz", 50.0, 1.0, 1000.0);
  ch.dac_bits = static_cast<int>(r.Integer("dac_bits", 12, 1, 24));
  ch.range_min_v = r.Number("range_min_v", -10.0);
  ch.range_max_v = r.Number("range_max_v", 10.0);
  if (!(ch.range_max_v > ch.range_min_v)) r.Fail("range_max_v", "must exceed range_min_v");
  ch.rate_limit_v_per_s = r.Number("rate_limit_v_per_s", 200.0, 1e-3, 1e6);
  ch.valid_commands_to_arm = static_cast<int>(r.Integer("valid_commands_to_arm", 3, 1, 1000));
  ch.command_timeout_s = r.Number("command_timeout_s", 0.25, 1e-3, 10.0);
  ch.max_command_age_s = r.Number("max_command_age_s", ch.command_timeout_s, 1e-3, 10.0);
  c.radio.latency_s = r.Number("latency_s", 0.005, 0.0, 1.0);
  c.radio.frame_phase_s = r.Number("frame_phase_s", 0.0, 0.0, 1.0);
  if (c.radio.frame_phase_s >= 1.0 / ch.frame_hz) {
    r.Fail("frame_phase_s", "must be under one frame (1 / frame_hz = " +
                                std::to_string(1.0 / ch.frame_hz) + " s)");
  }
  c.radio.loss_probability = r.Number("loss_probability", 0.0, 0.0, 1.0);
  c.radio.seed = static_cast<std::uint64_t>(r.Integer("seed", 1, 0, 1LL << 52));
  c.radio.report_played = r.Bool("report_played", false);
  const ConfigNode chans = r["channels"];
  for (std::size_t i = 0; i < chans.size(); ++i) {
    const int id = VehicleId(chans[i]);
    const VehicleConfig* vehicle = nullptr;
    for (const VehicleConfig& vc : c.plant.vehicles) {
      if (vc.id == id) vehicle = &vc;
    }
    if (vehicle == nullptr) {
      chans[i].Fail("id", "vehicle " + std::to_string(id) + " has no plant_sim.vehicles entry");
    }
    for (const auto& [other, v_other] : c.radio.channels) {
      if (other == id) chans[i].Fail("id", "vehicle " + std::to_string(id) + " has two channels");
    }
    // One neutral voltage per input of the vehicle: with any other count
    // the channel's frames never match the vehicle and it never arms.
    const std::vector<double> neutral = chans[i].Numbers("neutral_v");
    const ModelFacts& facts = Facts(vehicle->model);
    if (neutral.size() != static_cast<std::size_t>(facts.nu)) {
      chans[i].Fail("neutral_v", "vehicle " + std::to_string(id) + " is a " +
                                     std::string(facts.name) + " with " +
                                     std::to_string(facts.nu) + " inputs, got " +
                                     std::to_string(neutral.size()) + " voltages");
    }
    c.radio.channels.emplace_back(id, neutral);
  }

  if (from_leader) {
    // The first fleet vehicle whose role is leader (the default role) serves
    // time from its node's address, with its own sender id.
    const ConfigNode fleet = root["fleet"]["vehicles"];
    for (std::size_t i = 0; i < fleet.size() && !c.time_source_vehicle; ++i) {
      if (fleet[i].String("role", "leader") == "leader") {
        c.time_source_vehicle = static_cast<int>(fleet[i].Integer("id", 0, 0, 65279));
      }
    }
    if (!c.time_source_vehicle || !c.vision.nodes.count(*c.time_source_vehicle)) {
      root.Fail("clock", "leader needs a fleet vehicle with role leader and a node address");
    }
    c.clock_master_address = c.vision.nodes.at(*c.time_source_vehicle);
    c.clock_master_sender = static_cast<std::uint16_t>(*c.time_source_vehicle);
  }

  // The viewer, when the scenario (or the launcher's --view) gives it an
  // address: the plant, the camera and the nodes then send it what it shows.
  if (root.Has("viewer")) {
    const ConfigNode w = root["viewer"];
    c.viewer.address = Address(w, "address");
    addresses.Add(w, "address", c.viewer.address, "viewer");
  }
  return c;
}

}  // namespace drhc
