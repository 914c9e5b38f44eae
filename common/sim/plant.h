// The physical world of the testbed, socket-free: every vehicle of a fleet
// (wheeled and hovercraft mixed) integrated with RK4 at a fixed step from the
// voltages last applied to it (zero before the first), with its true
// parameters and the discontinuous Coulomb friction, through its actuators
// (common/models/actuators.h: ideal, or the fan maps, dead band and battery
// the models leave out). plant_sim wraps this in
// real time; tests drive it in virtual time.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <variant>
#include <vector>

#include "common/models/actuators.h"
#include "common/models/angle.h"
#include "common/models/fan_bench.h"
#include "common/models/hovercraft.h"
#include "common/models/motor.h"
#include "common/models/wheeled.h"

namespace drhc {

// The angle-only hovercraft (31) is the toy of section 2.5: its camera sees
// only θ.
// A motor on the identification rig (section 3.2.1) and a fan on its bench
// (section 4.2.1) are plant "vehicles" too.
using VehicleModel =
    std::variant<WheeledModel, HovercraftModel, AngleModel, MotorModel, FanBenchModel>;

struct PlantVehicle {
  VehicleModel model;  // true parameters
  Eigen::VectorXd x;   // state
  Eigen::VectorXd u;   // applied input (V), as commanded
  Actuators actuators;
  Eigen::VectorXd u_eff;  // what the dynamics saw in the last step (V)
};

class Plant {
 public:
  explicit Plant(double step_s = 1e-3);

  // Adds a vehicle with its true model, initial state and actuators;
  // returns its index.
  int AddVehicle(VehicleModel model, Eigen::VectorXd x0, Actuators actuators = {});
  // Voltages to apply from now on, clamped to the model's limits; non-finite
  // entries are ignored (the previous value stays).
  void SetInput(int vehicle, const Eigen::VectorXd& u);
  // Integrates every vehicle over duration_s in steps of step_s.
  void Advance(double duration_s);

  double time_s() const { return static_cast<double>(steps_) * step_s_; }
  const PlantVehicle& vehicle(int i) const { return vehicles_[i]; }
  int num_vehicles() const { return static_cast<int>(vehicles_.size()); }

 private:
  double step_s_;
  std::int64_t steps_ = 0;  // time = steps × step (no accumulated rounding)
  std::vector<PlantVehicle> vehicles_;
};

}  // namespace drhc
