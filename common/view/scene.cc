#include "common/view/scene.h"

#include <algorithm>
#include <cmath>

#include "common/rhc/reference.h"

namespace drhc::view {

const SceneVehicle* Scene::Find(int id) const {
  for (const SceneVehicle& v : vehicles) {
    if (v.id == id) return &v;
  }
  return nullptr;
}

Scene SceneOf(const Scenario& sc, const std::string& name) {
  Scene s;
  s.name = name;
  s.duration_s = sc.duration_s;
  s.obstacles = sc.obstacles;
  s.safety_m = sc.rhc.separation_m > 0 ? sc.rhc.separation_m : 0.05;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9), hi = Eigen::Vector2d::Constant(-1e9);
  const auto cover = [&](const Eigen::Vector2d& p, double r) {
    lo = lo.cwiseMin(Eigen::Vector2d(p.array() - r));
    hi = hi.cwiseMax(Eigen::Vector2d(p.array() + r));
  };
  for (const FleetVehicle& v : sc.vehicles) {
    SceneVehicle sv;
    sv.id = v.id;
    sv.model = v.model;
    sv.role = ToString(v.role);
    for (const VehicleConfig& pv : sc.testbed.plant.vehicles) {
      if (pv.id != v.id) continue;
      // Where the model keeps its position (none for the angle-only one
      // and the test stands).
      const ModelFacts& f = Facts(v.model);
      if (f.pose_x >= 0 && f.pose_y >= 0) {
        sv.start = Eigen::Vector2d(pv.initial_state[f.pose_x], pv.initial_state[f.pose_y]);
      }
    }
    cover(sv.start, 0.1);
    s.vehicles.push_back(sv);
    for (const FormationEdge& e : v.neighbours) s.edges.push_back({v.id, e.neighbour, e.r_ij_m});
    if (v.reference) {
      const PositionReference ref = MakeReference(*v.reference);
      Scene::Path path{v.id, {}};
      const int n = static_cast<int>(std::ceil(sc.duration_s / kPathStepS));
      for (int k = 0; k <= n; ++k) {
        path.points.push_back(ref(std::min(k * kPathStepS, sc.duration_s)));
        cover(path.points.back(), 0.1);
      }
      s.references.push_back(std::move(path));
    }
  }
  for (const ObstacleConfig& o : s.obstacles) cover(o.center_m, o.radius_m);
  if (lo.x() > hi.x()) lo = Eigen::Vector2d::Zero(), hi = Eigen::Vector2d::Ones();
  // A margin around everything, and never less than a metre across.
  const Eigen::Vector2d mid = 0.5 * (lo + hi);
  const Eigen::Vector2d half = (0.5 * (hi - lo)).cwiseMax(Eigen::Vector2d::Constant(0.5));
  s.lo = mid - half - Eigen::Vector2d::Constant(0.3);
  s.hi = mid + half + Eigen::Vector2d::Constant(0.3);
  return s;
}

nlohmann::json ToJson(const Scene& s) {
  using nlohmann::json;
  json j;
  j["name"] = s.name;
  j["duration_s"] = s.duration_s;
  j["arena"] = {{"x0", s.lo.x()}, {"y0", s.lo.y()}, {"x1", s.hi.x()}, {"y1", s.hi.y()}};
  j["safety_m"] = s.safety_m;
  j["obstacles"] = json::array();
  for (const ObstacleConfig& o : s.obstacles) {
    j["obstacles"].push_back({{"x", o.center_m.x()}, {"y", o.center_m.y()}, {"r", o.radius_m}});
  }
  j["references"] = json::array();
  for (const Scene::Path& p : s.references) {
    json pts = json::array();
    for (const Eigen::Vector2d& q : p.points) pts.push_back({q.x(), q.y()});
    j["references"].push_back({{"vehicle", p.vehicle}, {"points", pts}});
  }
  j["vehicles"] = json::array();
  for (const SceneVehicle& v : s.vehicles) {
    j["vehicles"].push_back({{"id", v.id}, {"model", ToString(v.model)}, {"role", v.role}});
  }
  j["edges"] = json::array();
  for (const SceneEdge& e : s.edges) j["edges"].push_back({{"from", e.from}, {"to", e.to}, {"r", e.r_m}});
  return j;
}

}  // namespace drhc::view
