// Ducted-fan map of the hovercraft's servo amplifier, (47)-(49) and (53):
//
//   K_ratio = Σ_{i=1..5} b_i U_h^i        (48): duty cycle from FM voltage U_h
//   U_hMotor = U_level · K_ratio          (47), U_level = ±7 V (53)
//
// The sign of U_level follows the sign of the average motor voltage (53), so
// U_hMotor = 7 V · K_ratio with K_ratio signed. Coefficients: Tables 4 and 5,
// mean of their two columns. The thesis assumes thrust ∝ U_hMotor.
#pragma once

#include <array>

#include "common/models/nominal_params.h"

namespace drhc {

class FanMap {
 public:
  static constexpr double kLevelV = 7.0;  // |U_level| (53)

  // b[0] = b_1 ... b[4] = b_5.
  explicit FanMap(std::array<double, 5> b) : b_(b) {}
  static FanMap Of(const FanBenchParams& p);  // b_1..b_5 of a bench fan
  static FanMap Tail();                       // Table 4
  static FanMap Main();                       // Table 5

  double DutyRatio(double u_h_v) const;               // K_ratio (48), signed
  double MotorVoltage(double u_h_v) const;            // U_hMotor (49), V
  double MotorVoltageDerivative(double u_h_v) const;  // dU_hMotor/dU_h, V/V

 private:
  std::array<double, 5> b_;
};

}  // namespace drhc
