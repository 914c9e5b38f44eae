#include "common/config/scenario_yaml.h"

#include <filesystem>
#include <set>

#include "common/config/yaml_config.h"
#include "common/models/kind.h"

namespace drhc {
namespace {

// The keys of a compact vehicle entry that belong to plant_sim.vehicles and
// to the radio channel; everything else is the fleet entry's.
const std::set<std::string> kPlantKeys = {"model", "initial_state", "parameter_seed", "simulated",
                                          "side", "actuators"};

// The top-level keys of the compact form.
const std::set<std::string> kCompactKeys = {"duration_s", "seed",   "key_file",  "obstacles",
                                            "lockstep",   "host",   "base_port", "rhc",
                                            "plant",      "camera", "radio",     "vehicles",
                                            "faults",     "link_faults", "mode",
                                            "clock",      "solver"};

std::string At(const std::string& host, int port) { return host + ":" + std::to_string(port); }

[[noreturn]] void Fail(const std::string& file, const std::string& key, const std::string& what) {
  throw ConfigError(file + ": key '" + key + "': " + what);
}

YAML::Node Expand(const std::string& file, const YAML::Node& in) {
  YAML::Node out;
  const std::string host = in["host"] ? in["host"].as<std::string>() : "127.0.0.1";
  int base = 9100;
  if (in["base_port"]) {
    try {
      base = in["base_port"].as<int>();
    } catch (const YAML::Exception&) {
      Fail(file, "base_port", "expected a port number, got '" + in["base_port"].Scalar() + "'");
    }
  }
  const YAML::Node vs = in["vehicles"];
  if (!vs.IsSequence() || vs.size() == 0) Fail(file, "vehicles", "needs at least one vehicle");
  if (base < 1024 || base + 10 + static_cast<int>(vs.size()) > 65535) {
    Fail(file, "base_port", "needs room for 10 + " + std::to_string(vs.size()) +
                                " ports in 1024-65535, got " + std::to_string(base));
  }
  // Top-level keys that keep their place.
  for (const char* k :
       {"duration_s", "seed", "key_file", "obstacles", "lockstep", "faults", "link_faults", "clock"}) {
    if (in[k]) out[k] = in[k];
  }
  // Sections copied from their compact names (or left to their defaults).
  const auto section = [&](const char* compact) {
    return in[compact] ? YAML::Clone(in[compact]) : YAML::Node(YAML::NodeType::Map);
  };
  out["clock_master"]["address"] = At(host, base);
  YAML::Node plant = section("plant"), camera = section("camera"), radio = section("radio");
  plant["address"] = At(host, base + 1);
  camera["address"] = At(host, base + 2);
  radio["address"] = At(host, base + 3);
  YAML::Node fleet;
  if (in["rhc"]) fleet["rhc"] = in["rhc"];
  if (in["mode"]) fleet["mode"] = in["mode"];
  if (in["solver"]) fleet["solver"] = in["solver"];
  plant["vehicles"] = YAML::Node(YAML::NodeType::Sequence);
  camera["nodes"] = YAML::Node(YAML::NodeType::Sequence);
  radio["channels"] = YAML::Node(YAML::NodeType::Sequence);
  fleet["vehicles"] = YAML::Node(YAML::NodeType::Sequence);
  for (std::size_t k = 0; k < vs.size(); ++k) {
    const YAML::Node v = vs[k];
    const std::string where = "vehicles[" + std::to_string(k) + "]";
    if (!v.IsMap() || !v["id"]) Fail(file, where + ".id", "is missing");
    YAML::Node pv, fv, ch;  // its plant_sim, fleet and radio channel entries
    pv["id"] = v["id"];
    fv["id"] = v["id"];
    ch["id"] = v["id"];
    for (const auto& kv : v) {
      const std::string key = kv.first.as<std::string>();
      if (key == "id" || key == "host") continue;  // host: where its node runs (below)
      if (kPlantKeys.count(key)) {
        pv[key] = kv.second;
      } else if (key == "neutral_v") {
        ch[key] = kv.second;
      } else {
        fv[key] = kv.second;
      }
    }
    if (!pv["parameter_seed"]) pv["parameter_seed"] = v["id"];
    plant["vehicles"].push_back(pv);
    YAML::Node node;
    node["id"] = v["id"];
    // A vehicle's node runs on its own host when it names one (the testbed
    // and the clock stay on the top-level host).
    const std::string node_host = v["host"] ? v["host"].as<std::string>() : host;
    node["address"] = At(node_host, base + 10 + static_cast<int>(k));
    camera["nodes"].push_back(node);
    // Every vehicle has a radio channel (a simulated one's stays neutral and
    // unused, as in the long-form files).
    if (!ch["neutral_v"]) {
      int nu = 2;
      if (v["model"] && v["model"].IsScalar()) {
        if (const auto kind = ModelKindNamed(v["model"].as<std::string>())) nu = Facts(*kind).nu;
      }
      ch["neutral_v"] = std::vector<double>(static_cast<std::size_t>(nu), 0.0);
    }
    radio["channels"].push_back(ch);
    fleet["vehicles"].push_back(fv);
  }
  out["plant_sim"] = plant;
  out["vision_emulator"] = camera;
  out["radio_bridge"] = radio;
  out["fleet"] = fleet;
  // Anything else at the top would be lost: say so.
  for (const auto& kv : in) {
    const std::string key = kv.first.as<std::string>();
    if (!kCompactKeys.count(key)) {
      std::string known;
      for (const std::string& k : kCompactKeys) known += (known.empty() ? "" : ", ") + k;
      Fail(file, key, "is not a key of the compact form (one of: " + known + ")");
    }
  }
  return out;
}

// The path segments of an override key: a.b[2].c and a.b.2.c are both
// {a, b, 2, c}.
std::vector<std::string> Segments(const std::string& key) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : key) {
    if (c == '.' || c == '[' || c == ']') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

bool IsIndex(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

void Apply(YAML::Node root, const std::string& option) {
  const auto eq = option.find('=');
  const std::string what = "--set " + option;
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError(what + ": expected KEY=VALUE (a dotted key such as fleet.rhc.period_s)");
  }
  const std::vector<std::string> path = Segments(option.substr(0, eq));
  YAML::Node value;
  try {
    value = YAML::Load(option.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ConfigError(what + ": the value is not YAML: " + e.what());
  }
  YAML::Node n = root;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const std::string& seg = path[i];
    const bool last = i + 1 == path.size();
    if (n.IsSequence()) {
      if (!IsIndex(seg) || std::stoul(seg) >= n.size()) {
        throw ConfigError(what + ": '" + seg + "' is not an index of this list (0-" +
                          std::to_string(n.size() - 1) + ")");
      }
      if (last) {
        n[std::stoul(seg)] = value;
        return;
      }
      n.reset(n[std::stoul(seg)]);
    } else if (n.IsMap() || n.IsNull()) {
      if (last) {
        n[seg] = value;
        return;
      }
      if (!n[seg]) n[seg] = YAML::Node(YAML::NodeType::Map);
      n.reset(n[seg]);
    } else {
      throw ConfigError(what + ": '" + seg + "' is below a value, not a map or a list");
    }
  }
}

void AbsoluteParamFiles(const std::string& file, YAML::Node root) {
  const YAML::Node vs = root["fleet"]["vehicles"];
  if (!vs || !vs.IsSequence()) return;
  const std::filesystem::path dir = std::filesystem::absolute(file).parent_path();
  for (std::size_t i = 0; i < vs.size(); ++i) {
    YAML::Node v = vs[i];
    if (!v.IsMap() || !v["nominal_params"] || !v["nominal_params"].IsScalar()) continue;
    const std::filesystem::path p(v["nominal_params"].as<std::string>());
    if (p.is_relative()) v["nominal_params"] = (dir / p).lexically_normal().string();
  }
}

}  // namespace

YAML::Node ResolveScenarioYaml(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot be read");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": not valid YAML: " + e.what());
  }
  if (!root.IsMap()) throw ConfigError(path + ": expected a map of sections");
  // In a compact file, an override of a compact key (vehicles[2].role,
  // rhc.period_s, camera.seed) applies before the expansion, any other
  // (vision_emulator.seed, plant_sim.log) after it.
  const bool compact = root["vehicles"] && !root["plant_sim"];
  std::vector<std::string> after;
  for (const std::string& o : overrides) {
    const std::vector<std::string> key = Segments(o.substr(0, o.find('=')));
    if (compact && !key.empty() && kCompactKeys.count(key.front())) {
      Apply(root, o);
    } else {
      after.push_back(o);
    }
  }
  if (compact) root = Expand(path, root);
  AbsoluteParamFiles(path, root);
  for (const std::string& o : after) Apply(root, o);
  return root;
}

std::vector<std::pair<std::string, std::string>> OverriddenKeys(
    const std::vector<std::string>& overrides) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& o : overrides) {
    std::string key;
    for (const std::string& seg : Segments(o.substr(0, o.find('=')))) {
      key += IsIndex(seg) ? "[" + seg + "]" : (key.empty() ? "" : ".") + seg;
    }
    out.emplace_back(key, o);
  }
  return out;
}

}  // namespace drhc
