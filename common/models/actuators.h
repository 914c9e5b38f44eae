// What a vehicle's drive does to the voltage it is commanded that the
// controllers' models leave out. (42)/(43) and (54) take the commanded volts
// as the motors' input, linearly; a plant with real actuators (the scenario's
// `actuators:`, ideal by default) maps them first, so the model's structure is
// wrong as it is on hardware:
//
// - Hovercraft, `fan_maps`: each fan through its duty-cycle map (47)-(49),
//   (53), U_hMotor = 7 V · K_ratio(U_h), with K_ratio saturated at ±1 (a duty
//   cycle is a ratio; the thesis's own polynomials pass 1 at 0.67 V tail and
//   0.48 V main), thrust ∝ U_hMotor as the thesis assumes. The maps are the
//   vehicle's own: Tables 4/5 perturbed within their bounds by its seed.
//   (54) was identified with the FM voltages as regressors, from step tests
//   that saturate the maps (IC#10/IC#11 main 1.5 and 1.7 V, IC#12/IC#13 tail
//   ±1.2 V), so the plant's thrust gains are set to reproduce those tests:
//   the dynamics (54) see U_eff = U_step · sat(K_ratio(U_h)), U_step 1.6 V
//   main (their mean), 1.2 V tail. A fifth-order fit holds only over the
//   range it was fitted on (its b5 < 0 turns it back beyond ≈ 1.5 V), so
//   the map stays at ±1 from the first voltage on each side where it reaches
//   it. Below saturation the fans are weaker or
//   stronger than the model says (main: 0.3 V acts as 0.55 V; tail: +0.3 V
//   as 0.33 V, −0.3 V as −0.41 V, the asymmetry of Fig.49), above it they
//   give no more thrust at all (the model believes in 3 V).
// - Wheeled, `dead_band_v`: the amplifier passes nothing below it and
//   sign(U)(|U| − dead band) above it (a continuous dead band).
// - Wheeled, `battery_sag_per_min`: the motor voltage is the amplifier's
//   output times the battery's gain, which falls by this fraction for every
//   minute of drive at the voltage limit (charge drawn ∝ ∫ mean|U| dt), down
//   to at most half.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "common/models/fan_map.h"
#include "common/models/kind.h"

namespace drhc {

struct ActuatorSettings {
  bool fan_maps = false;           // hovercraft only
  double dead_band_v = 0.0;        // wheeled only, V
  double battery_sag_per_min = 0;  // wheeled only, fraction of gain per minute at the limit
  bool ideal() const { return !fan_maps && dead_band_v == 0.0 && battery_sag_per_min == 0.0; }
  // `actuators: real` for a kind: what it has of the above. Not in the
  // thesis: a 0.05 V dead band (0.5 % of the ±10 V range; an eighth of the
  // thesis's 0.4 V step tests) and 5 % of gain per
  // minute at 10 V (a pack losing a tenth of its voltage in a few minutes of
  // hard driving).
  static ActuatorSettings Real(ModelKind kind);
};

class Actuators {
 public:
  static constexpr double kMainStepV = 1.6;  // U_step main: mean of IC#10/IC#11
  static constexpr double kTailStepV = 1.2;  // U_step tail: IC#12/IC#13

  Actuators() = default;  // ideal: U_eff = U
  // settings for a vehicle of kind with true-parameter seed (its fan maps);
  // voltage_limit_v is the wheeled drive's limit (the battery's reference).
  Actuators(ModelKind kind, const ActuatorSettings& settings, std::uint64_t seed,
            double voltage_limit_v);

  // The input the dynamics see while commanded u for dt_s; draws the
  // battery's charge over dt_s.
  void Apply(const Eigen::VectorXd& commanded, double dt_s, Eigen::VectorXd* effective);

  const ActuatorSettings& settings() const { return settings_; }
  double battery_gain() const;  // 1 when full (or no sag)

  // One fan: its map saturated where it first reaches ±1, and U_eff.
  class Fan {
   public:
    Fan(const FanMap& map, double step_v);
    double Input(double u_h_v) const;  // U_eff (V) for FM voltage u_h
    // The FM voltage whose U_eff is u_eff_v (bisection on the side of its
    // sign, to 1 µV; its saturation voltage beyond what the fan gives; 0 for 0).
    double VoltageFor(double u_eff_v) const;
    double saturation_low_v() const { return lo_; }   // ≤ 0: K = −1 from here down
    double saturation_high_v() const { return hi_; }  // ≥ 0: K = +1 from here up

   private:
    FanMap map_;
    double step_v_, lo_, hi_;
  };
  static Fan MainFan(const FanMap& map = FanMap::Main()) { return Fan(map, kMainStepV); }
  static Fan TailFan(const FanMap& map = FanMap::Tail()) { return Fan(map, kTailStepV); }

 private:
  ModelKind kind_ = ModelKind::kWheeled;
  ActuatorSettings settings_;
  std::array<Fan, 2> fans_{MainFan(FanMap::Main()), TailFan(FanMap::Tail())};  // as the inputs
  double voltage_limit_v_ = 10.0;
  double drawn_limit_s_ = 0.0;  // ∫ mean|U| / U_limit dt, s at the limit
};

}  // namespace drhc
