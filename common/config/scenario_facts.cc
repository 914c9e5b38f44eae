#include "common/config/scenario_facts.h"

#include <yaml-cpp/yaml.h>

namespace drhc {

std::string ScenarioFactsYaml(const Scenario& sc) {
  const TestbedConfig& tb = sc.testbed;
  YAML::Emitter out;
  out.SetDoublePrecision(17);  // every double reads back as itself
  out << YAML::BeginMap;
  out << YAML::Key << "duration_s" << YAML::Value << sc.duration_s;
  out << YAML::Key << "seed" << YAML::Value << sc.seed;
  out << YAML::Key << "period_s" << YAML::Value << sc.rhc.period_s;
  out << YAML::Key << "mode" << YAML::Value << ToString(sc.mode);
  out << YAML::Key << "signed" << YAML::Value << tb.key.has_value();
  // Every process reads the key from the scenario, except clock_master,
  // which takes no scenario: the launcher passes it this path.
  out << YAML::Key << "key_file" << YAML::Value << tb.key_file;
  // Who serves global time: clock_master, or the leader's node (the
  // launcher then starts no clock_master and that node first).
  out << YAML::Key << "clock" << YAML::Value << (tb.clock_from_leader() ? "leader" : "clock_master");
  out << YAML::Key << "time_source_vehicle" << YAML::Value << tb.time_source_vehicle.value_or(-1);
  out << YAML::Key << "processes" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "clock_master" << YAML::Value << YAML::Flow << YAML::BeginMap
      << YAML::Key << "address" << YAML::Value << tb.clock_master_address << YAML::EndMap;
  out << YAML::Key << "plant_sim" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
      << "address" << YAML::Value << tb.plant.address << YAML::Key << "log" << YAML::Value
      << tb.plant.log << YAML::EndMap;
  out << YAML::Key << "vision_emulator" << YAML::Value << YAML::Flow << YAML::BeginMap
      << YAML::Key << "address" << YAML::Value << tb.vision.address << YAML::Key << "log"
      << YAML::Value << tb.vision.log << YAML::Key << "seed" << YAML::Value << tb.vision.camera.seed
      << YAML::EndMap;
  out << YAML::Key << "radio_bridge" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
      << "address" << YAML::Value << tb.radio.address << YAML::Key << "log" << YAML::Value
      << tb.radio.log << YAML::Key << "seed" << YAML::Value << tb.radio.seed << YAML::EndMap;
  if (tb.viewer.on()) {
    out << YAML::Key << "viewer" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
        << "address" << YAML::Value << tb.viewer.address << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "obstacles" << YAML::Value << YAML::BeginSeq;
  for (const ObstacleConfig& o : sc.obstacles) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "center" << YAML::Value << YAML::Flow
        << YAML::BeginSeq << o.center_m.x() << o.center_m.y() << YAML::EndSeq << YAML::Key
        << "radius" << YAML::Value << o.radius_m << YAML::EndMap;
  }
  out << YAML::EndSeq;
  // The fault schedule, for the launcher (in time order).
  out << YAML::Key << "faults" << YAML::Value << YAML::BeginSeq;
  for (const FaultEvent& f : sc.faults) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "at_s" << YAML::Value << f.at_s
        << YAML::Key << "action" << YAML::Value << ToString(f.action) << YAML::Key << "process"
        << YAML::Value << f.process << YAML::Key << "for_s" << YAML::Value << f.for_s
        << YAML::Key << "by_s" << YAML::Value << f.by_s
        << YAML::EndMap;
  }
  out << YAML::EndSeq;
  // Every plant vehicle; the fleet's with their node.
  out << YAML::Key << "vehicles" << YAML::Value << YAML::BeginSeq;
  for (const VehicleConfig& pv : tb.plant.vehicles) {
    out << YAML::BeginMap;
    out << YAML::Key << "id" << YAML::Value << pv.id;
    out << YAML::Key << "model" << YAML::Value << ToString(pv.model);
    const ModelFacts& f = Facts(pv.model);
    out << YAML::Key << "track_rows" << YAML::Value << YAML::Flow << YAML::BeginSeq << f.track_x
        << f.track_y << YAML::EndSeq;
    out << YAML::Key << "parameter_seed" << YAML::Value << pv.parameter_seed;
    out << YAML::Key << "simulated" << YAML::Value << pv.simulated;
    if (const FleetVehicle* v = sc.Find(pv.id)) {
      out << YAML::Key << "role" << YAML::Value << ToString(v->role);
      out << YAML::Key << "node_address" << YAML::Value << tb.vision.nodes.at(pv.id);
      out << YAML::Key << "neighbours" << YAML::Value << YAML::BeginSeq;
      for (const FormationEdge& e : v->neighbours) {
        out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << e.neighbour
            << YAML::Key << "r_ij" << YAML::Value << e.r_ij_m << YAML::EndMap;
      }
      out << YAML::EndSeq;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::EndMap;
  return out.c_str();
}

}  // namespace drhc
