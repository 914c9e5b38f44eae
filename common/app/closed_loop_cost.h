// The closed-loop cost of a run: every fleet vehicle's own cost functional,
// the terms and weights its controller has, evaluated on the ground truth
// (the plant log: true states and the inputs the plant applied) over the
// experiment [0, duration], so that a decentralized and a centralized run of
// one scenario compare like for like.
//
// Each stage term is integrated along the run, ∫ w e² dt, by the rectangle
// rule over the plant log's rows (the same CostTerm code the solver uses, at
// dt the row spacing); a formation edge compares the vehicle's true position
// with its neighbour's true position at the same instant. Terminal terms are
// a horizon's, not a run's: left out. The total is the thesis's terms:
// tracking (56)/(82), the desired angle (66), input effort (82), the obstacle
// potential (85) and formation (57)/(88) without (88)'s window shift; the
// terms beyond the thesis (input rate, heading alignment) are reported on
// their own and not in the total. An open-loop vehicle has no cost.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "common/config/scenario.h"

namespace drhc {

// One plant-log row of one vehicle.
struct TruthRow {
  std::int64_t t_us = 0;
  Eigen::VectorXd x, u;
};

struct ClosedLoopCost {
  double total = 0.0;                          // the thesis's terms, every vehicle
  double beyond_thesis = 0.0;                  // input rate, heading alignment
  std::map<int, double> by_vehicle;            // thesis terms, per vehicle
  std::map<std::string, double> by_term;       // every term kind (formation_0 … as "formation")
  double from_s = 0.0, to_s = 0.0;             // the window integrated over
};

// Rows per vehicle in time order (every vehicle logged at the same instants,
// as plant_sim and lockstep write them).
ClosedLoopCost EvaluateClosedLoopCost(const Scenario& sc,
                                      const std::map<int, std::vector<TruthRow>>& truth,
                                      double from_s, double to_s);

// The plant log (plant.csv, kPlantLogHeader) as TruthRows, each vehicle's
// state and input cut to its model's sizes. Throws std::runtime_error naming
// the file and line on a malformed row.
std::map<int, std::vector<TruthRow>> ReadPlantLog(const Scenario& sc, const std::string& path);

}  // namespace drhc
