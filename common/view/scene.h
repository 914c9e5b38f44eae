// What the viewer draws that does not move: the arena, the obstacles, each
// leader's reference path, the fleet's vehicles and formation edges, and the
// safety distance that flags a collision. Built once from the scenario (the
// run folder's scenario.yaml in a replay). Positions in m, times in s.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "common/config/scenario.h"

namespace drhc::view {

struct SceneVehicle {
  int id = 0;
  ModelKind model = ModelKind::kWheeled;
  std::string role;  // leader, follower, open_loop
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
};

struct SceneEdge {
  int from = 0, to = 0;  // the follower and its neighbour
  double r_m = 0.0;      // r_ij: the distance the edge keeps
};

struct Scene {
  std::string name;
  double duration_s = 0.0;
  Eigen::Vector2d lo = Eigen::Vector2d::Zero(), hi = Eigen::Vector2d::Ones();  // arena box
  std::vector<ObstacleConfig> obstacles;
  struct Path {
    int vehicle = 0;
    std::vector<Eigen::Vector2d> points;  // the reference every kPathStepS over the run
  };
  std::vector<Path> references;
  std::vector<SceneVehicle> vehicles;  // the fleet's (with a role)
  std::vector<SceneEdge> edges;
  // Two vehicles' centres closer than this are a collision: the scenario's
  // separation distance, or 0.05 m when it has none.
  double safety_m = 0.05;

  const SceneVehicle* Find(int id) const;
};

inline constexpr double kPathStepS = 0.05;

// The scene of a scenario; name is what the page's title shows.
Scene SceneOf(const Scenario& sc, const std::string& name);
nlohmann::json ToJson(const Scene& s);

}  // namespace drhc::view
