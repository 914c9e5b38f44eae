// The pieces of the testbed processes that the lockstep run shares with them
// (so both build the same world and write the same logs): the true model of
// a configured vehicle, the camera's view of a state, and the rows of the
// plant, camera and radio logs.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <ostream>

#include "common/sim/plant.h"
#include "common/sim/vision.h"
#include "common/testbed/settings.h"

namespace drhc {

// The vehicle's true model: nominal parameters perturbed within the thesis's
// bounds by its parameter seed; wheeled with discontinuous Coulomb friction.
VehicleModel TrueModel(const VehicleConfig& v);
// Its actuators as configured (fan maps of its own, by the same seed).
Actuators TrueActuators(const VehicleConfig& v);

// The pose the camera sees in a state of a kind (its ModelFacts pose rows; a
// row it does not see is 0). False when the kind is not seen at all (a bench
// fan) or the state has the wrong size.
bool PoseOfState(ModelKind kind, const double* state, std::size_t size, Pose* pose);

// plant.csv: one row per vehicle per Truth, the state padded to 6 columns,
// the applied input padded to 2; synced 0 when the plant ran on its last
// known clock offset (its process had lost sync), failsafe 1 while the
// vehicle's receiver holds neutral because radio frames stopped.
inline constexpr const char* kPlantLogHeader =
    "t_us,vehicle,s0,s1,s2,s3,s4,s5,u0,u1,synced,failsafe";
void WritePlantRow(std::ostream& log, std::int64_t t_us, int vehicle, const Eigen::VectorXd& x,
                   const Eigen::VectorXd& u, bool synced, bool failsafe);

// vision.csv: one row per frame released.
inline constexpr const char* kVisionLogHeader =
    "vehicle,capture_us,release_us,injected_delay_s,x,y,theta,vx,vy,vtheta";
void WriteVisionRow(std::ostream& log, int vehicle, const VisionFrame& f);

// radio.csv: one row per radio frame and channel (up to 4 voltages);
// radio_commands.csv: one row per decoded Command.
inline constexpr const char* kRadioLogHeader = "t_us,vehicle,neutral,armed,lost,v0,v1,v2,v3";
inline constexpr const char* kRadioCommandsHeader = "t_us,vehicle,start_us,valid";
void WriteRadioRow(std::ostream& log, std::int64_t t_us, int vehicle, bool neutral, bool armed,
                   bool lost, const Eigen::VectorXd& v);

}  // namespace drhc
