// Least-squares identification from step tests (thesis chapters 3-4), from
// the logs of an open-loop run: the camera's frames (pose and its central
// finite-difference velocities, as the thesis measured) and the voltages the
// radio played out.
//
//   hovercraft (55):
//     ṙ           = p1 U_hT − p2 r − p3 U_hM
//     u̇ − v r     = p4 U_hM − p5 u
//     v̇ + u r     = −p6 v
//   wheeled (44)-(46), per wheel, and one motor on the rig (43):
//     ω̇ = a1 U − a2 ω − a3 sgn(ω)
//
// Two forms of the same linear equations:
//   derivative (the thesis): one row per frame, the derivatives by central
//     differences of the camera's (already finite-difference) velocities
//     (body velocities u, v from the world ones rotated by θ; wheel speeds
//     through the kinematics (39) with the known R and l_w). The regressors
//     carry the camera's noise too, and least squares then shrinks every
//     estimate towards zero (errors in variables): 40-95 % low on the
//     committed step tests with the default camera.
//   integral (the default): each equation multiplied by a modulating
//     function g(τ) = sin⁴(π τ / L) over a window of L = kernel_frames
//     frames and integrated by parts until no derivative of the data is
//     left (g and g' vanish at the window's ends), e.g. for an angle φ with
//     φ̈ = a1 U − a2 φ̇ − a3 sgn φ̇:
//       ∫ g'' φ = a1 (−∫ g' ∫U) − a2 (−∫ g' φ) − a3 (−∫ g' ∫sgn U).
//     Still linear in the parameters, but every term an integral of the
//     camera's poses (white noise) or of the radio's inputs (exact at the
//     frames). The yaw, a rig motor and each wheel (its angle from the
//     poses) take this form; surge and sway are turned to the world frame
//     first (ModulatedPlanarEquation in identify.cc), which needs no yaw
//     rate. Windows overlap by three quarters; the standard errors are those
//     of the correlated residuals this gives, from each row's weights on
//     the camera's white noise (σ's from IdOptions), not the textbook ones.
// Each equation is its own linear least-squares problem A θ = b. A
// parameter whose regressor column is (nearly) zero in a data set (no tail
// input in IC#10, say) is not identifiable from it and is left out, as
// Table 6's zeros. Samples whose difference stencil straddles an input step
// are dropped (the derivative is undefined there).
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/models/kind.h"
#include "common/models/fan_bench.h"
#include "common/models/hovercraft.h"
#include "common/models/motor.h"
#include "common/models/wheeled.h"

namespace drhc {

// The solution of min ‖Aθ − b‖ with its standard errors, √(σ² diag(AᵀA)⁻¹)
// with σ² = RSS / (rows − columns).
struct LsFit {
  Eigen::VectorXd theta, std_error;
  double residual_rms = 0.0;
  int rows = 0;
};
LsFit SolveLeastSquares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);

// One camera frame of one vehicle (capture time, pose, finite-difference
// velocities) with the input the vehicle was getting at that instant (V).
struct IdSample {
  double t_s = 0.0;
  double x = 0, y = 0, theta = 0, vx = 0, vy = 0, vtheta = 0;
  Eigen::Vector2d u = Eigen::Vector2d::Zero();
  Eigen::Vector2d u_integral = Eigen::Vector2d::Zero();      // ∫ u dt from the first frame (V s)
  Eigen::Vector2d sgn_u_integral = Eigen::Vector2d::Zero();  // ∫ sgn(u) dt (s)
};
using IdDataSet = std::vector<IdSample>;  // one vehicle, in time order

// Named parameter estimates of one data set (or of all stacked): value and
// standard error; a parameter the data set cannot identify is absent.
struct ParamEstimate {
  double value = 0.0, std_error = 0.0;
};
using ParamSet = std::map<std::string, ParamEstimate>;

enum class IdForm { kDerivative, kIntegral };
struct IdOptions {
  IdForm form = IdForm::kIntegral;
  // The integral form: the support of its modulating function (8 s at
  // 25 Hz), windows a quarter of it apart. Shorter
  // kernels pass more of the camera's noise into the a2 column, which
  // biases the estimates low (errors in variables): for the rig motors over
  // vision seeds 1-7, the worst a1 error was 0.76 with 2 s, 0.32 with 4 s,
  // 0.16 with 8 s.
  int kernel_frames = 200;
  // The camera's noise (its σ's), whose ratio weighs position against angle
  // noise in the hovercraft's standard errors.
  double sigma_position_m = 0.002, sigma_angle_rad = 0.01;
};

// p1..p6 of (54)/(55) from one or more data sets (stacked).
ParamSet IdentifyHovercraft(const std::vector<IdDataSet>& sets, const IdOptions& opt = {});
// a1_left, a2_left, a3_left, a1_right, ... of (43) from one or more data
// sets, with the vehicle's wheel radius R and half axle l_w (m).
ParamSet IdentifyWheeled(const std::vector<IdDataSet>& sets, double wheel_radius_m,
                         double half_axle_m, const IdOptions& opt = {});

// a1, a2, a3 of (43) for one motor on the rig (MotorModel) from its step
// tests, the wheel's angle φ seen by the camera (unwrapped here).
// In the integral form sgn ω is taken as sgn U of the radio's output (the
// wheels' too): in a step test from rest the wheel turns with the input's
// sign from the moment the input arrives (a1 U ≈ 12 rad/s² at 0.2 V against
// a3 ≈ 0.06 rad/s²; even the D/A's half-LSB at zero, 2.4 mV, beats a3 within
// Tables 1-3's bounds, and the wheel creeps at about 0.02 rad/s, as the
// plant shows). A data set whose input swings through zero (both signs past
// 0.05 V) is refused (std::invalid_argument): that is no step test, and
// sgn ω is unknown near its zero crossings.
ParamSet IdentifyMotor(const std::vector<IdDataSet>& sets, const IdOptions& opt = {});

// One fan's bench test (FanBenchModel) from the plant log: per sample the
// FM voltage U_h the plant applied and the meter's reading of the motor's
// average voltage (V). The bench is not seen by the camera.
struct BenchSample {
  double t_s = 0.0, u_h_v = 0.0, motor_v = 0.0;
};
using BenchDataSet = std::vector<BenchSample>;
// Throws std::runtime_error naming a missing file, column or vehicle.
BenchDataSet LoadBenchDataSet(const std::string& plant_csv, int vehicle);

// b1..b5 of the duty-cycle polynomial (48) by (52)-(53): one row
// [U_h U_h² … U_h⁵] b = U_hMotor / U_level per sample whose input has held
// for settle_s (10 meter time constants: settled to 5·10⁻⁵ of the step),
// U_level = 7 V with K_ratio signed (fan_map.h), textbook standard errors. Nothing when the
// data hold fewer than five distinct nonzero input levels: a step test holds
// one, and five coefficients are then not identifiable from it.
ParamSet IdentifyFanMap(const std::vector<BenchDataSet>& sets, double settle_s = 0.2);

// The data set of one vehicle from a run folder's camera log (vision.csv)
// and radio log (radio.csv): each frame with the radio's output for the
// vehicle as the plant had it at the capture time (the frame in force
// delay_s earlier: the link's latency and the plant's step). Throws
// std::runtime_error naming a missing file or a malformed row.
IdDataSet LoadDataSet(const std::string& vision_csv, const std::string& radio_csv, int vehicle,
                      double delay_s);

}  // namespace drhc

namespace drhc {

// The identifiable parameters of each model by name, as (55) and (44)
// identify them and as parameter files and reports name them.
template <class Params>
using ParamFields = std::vector<std::pair<std::string, double Params::*>>;
const ParamFields<HovercraftParams>& IdentifiedFields(const HovercraftParams*);
const ParamFields<WheeledParams>& IdentifiedFields(const WheeledParams*);
const ParamFields<MotorParams>& IdentifiedFields(const MotorParams*);
const ParamFields<FanBenchParams>& IdentifiedFields(const FanBenchParams*);
// Their names for a model kind; empty for the angle-only model.
std::vector<std::string> IdentifiedNames(ModelKind kind);

// The nominal parameters with the identified ones in their place (the rest,
// R, l_w and the voltage limits, stay nominal).
template <class Params>
Params WithIdentified(Params p, const ParamSet& id) {
  for (const auto& [name, field] : IdentifiedFields(&p)) {
    if (const auto it = id.find(name); it != id.end()) p.*field = it->second.value;
  }
  return p;
}

// Simulated against measured response of a held-out run: the model started
// from the run's first frame (at rest) and driven by the run's inputs, RK4 at
// 1 ms; RMS over the frames of the position error (m), the heading error
// (rad; a rig motor's wheel angle φ) and the yaw-rate error (rad/s, against
// the camera's finite-difference rate; a rig motor's ω, as Fig.39-40).
// `trace` gets one row per frame: t, measured x y θ (θ unwrapped),
// simulated x y θ, measured and simulated rate.
struct ValidationResult {
  double position_rms_m = 0.0, heading_rms_rad = 0.0, rate_rms_rad_s = 0.0;
  std::vector<std::array<double, 9>> trace;
};
template <class Model>
ValidationResult Validate(const Model& model, const IdDataSet& run);

}  // namespace drhc
