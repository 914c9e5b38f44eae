// The one place where the vehicles' nominal parameters are settled.
//
// Every number here is either taken from the thesis (table and column named)
// or chosen because the thesis does not give it; each choice says why. The
// controllers use these nominal values; the simulated plants perturb them by a
// seeded amount within the bounds below (model mismatch, as on the testbed).
#pragma once

namespace drhc {

// Wheeled vehicle (42)/(43): per motor dω/dt = a1·U − a2·ω − a3·sgn(ω).
struct WheeledParams {
  // Table 3, mean of the IC#3 and IC#4 columns (motors mounted on the vehicle).
  double a1_left = 59.3325;   // rad/s² per V
  double a2_left = 21.533;    // 1/s
  double a3_left = 0.0094;    // rad/s²
  double a1_right = 52.6285;  // rad/s² per V
  double a2_right = 21.5575;  // 1/s
  double a3_right = 0.00965;  // rad/s²
  // Not in the thesis. R_wheel = 5 cm and half axle l_w = 10 cm (a 20 cm track)
  // fit the vehicle of Fig.12-16 and make the fastest thesis reference, the
  // circle (59)/(76) at 0.75 m/s and 1 rad/s, need about 7.0 V on the outer
  // motor in steady state: inside the ±10 V we choose for the D/A output with
  // 30 % left for transients. The step tests (0.2-0.7 V) then move the vehicle
  // a few cm/s, which is what a 5 m × 5 m camera area can record for 20 s.
  double wheel_radius_m = 0.05;
  double half_axle_m = 0.10;  // l_w in (39): θ̇ = R (ω_R − ω_L) / (2 l_w)
  double voltage_limit_v = 10.0;
};

// Error bounds for the plant's true wheeled parameters: Table 3, the larger of
// the two columns' stated bounds.
struct WheeledParamBounds {
  double a1_left = 0.946, a2_left = 3.792, a3_left = 0.0002;
  double a1_right = 2.9932, a2_right = 1.758, a3_right = 0.0001;
};

// One motor off the vehicle, on the rig of section 3.2.1 (MotorModel, (43)):
// Tables 1 (left) and 2 (right), the mean of the IC#1 and IC#2 columns, as
// the thesis takes its nominal values. On the vehicle the inertia and the
// friction grow (section 3.2.2), so WheeledParams (Table 3) differ.
struct MotorParams {
  double a1 = 60.51825;           // rad/s² per V (left: (60.0045 + 61.0320)/2)
  double a2 = 5.184;              // 1/s
  double a3 = 0.0605;             // rad/s²
  double voltage_limit_v = 10.0;  // the D/A range, as on the vehicle

  static MotorParams Left() { return {}; }
  static MotorParams Right() { return {61.6235, 4.971, 0.077}; }
};

// Error bounds of a rig motor's true parameters: the larger of the two
// columns' stated bounds in Tables 1 and 2.
struct MotorParamBounds {
  double a1 = 0.3083, a2 = 1.073, a3 = 0.003;
  static MotorParamBounds Left() { return {}; }
  static MotorParamBounds Right() { return {0.2973, 0.2535, 0.032}; }
};

// One fan's motor on the bench of section 4.2.1 (FanBenchModel): the duty
// cycle polynomial (48), K_ratio = Σ b_i U_h^i. Tables 4 (tail) and 5
// (main), the mean of their two columns, as fan_map.h has them. The
// thesis's own map gives duty ratios above 1 at its step magnitudes (tail
// K_ratio(1.25 V) = 3.8, main 11.4); the bench reproduces (49) as written.
struct FanBenchParams {
  double b1 = 0.84485, b2 = -0.33593, b3 = 2.0569, b4 = 0.082515, b5 = -0.306065;
  // Not in the thesis: the meter averages the PWM over τ = 20 ms (its
  // readings settle within 0.1 s of a step).
  double meter_tau_s = 0.02;
  double input_limit_v = 3.0;  // the fans' ±3 V, as HovercraftParams

  static FanBenchParams Tail() { return {}; }
  static FanBenchParams Main() { return {-0.07804, 3.3995, 1.9155, 1.385, -0.30785}; }
};

// Error bounds of a bench fan's true coefficients: the larger of the two
// columns' stated bounds in Tables 4 and 5.
struct FanBenchParamBounds {
  double b1 = 0.02907, b2 = 0.229, b3 = 0.0973, b4 = 0.0475, b5 = 0.06265;
  static FanBenchParamBounds Tail() { return {}; }
  static FanBenchParamBounds Main() { return {0.0074, 1.5391, 0.2753, 0.3173, 0.0595}; }
};

// Hovercraft (54), state (83) [u v r x y θ], inputs [U_hM U_hT] in volts.
//   ṙ = p1·U_hT − p2·r − p3·U_hM,  u̇ = p4·U_hM − p5·u + v·r,  v̇ = −p6·v − u·r.
// The regressors of (55) are the input voltages, so the fan maps (48)/(53)
// are folded into p1, p3 and p4 (they stay available in fan_map.h).
//
// Table 6 does not give one consistent set, so we settle it as follows:
// - p1 = 1.568: mean of IC#12/IC#13, the only sets with tail input.
// - p2 = 2.556, p6 = 2.650: means of all four columns (they agree within 15 %).
// - p3 = 0.4: IC#10/IC#11 (the only sets with main input).
// - p4 = 0.1523 m/s² per V: the mean of the four columns, 15.23, read as
//   cm/s² per V. Read as m/s² the step tests IC#10/IC#11 (1.5 V and 1.7 V)
//   would settle at 18-190 m/s, leaving a 5 m arena in well under a second;
//   in cm/s² they settle at 0.2 m/s, a plausible hovercraft speed.
// - p5 = 1.0891 1/s: IC#10. The other columns (~0.13) give a 7 s surge time
//   constant and with any p4 above a speed ten times that of IC#10's step; only
//   1.0891 makes the reference (91) (0.14 m/s) need ≈ 1 V, inside the range of
//   the thesis's own step tests.
struct HovercraftParams {
  double p1 = 1.568;   // rad/s² per V
  double p2 = 2.556;   // 1/s
  double p3 = 0.4;     // rad/s² per V
  double p4 = 0.1523;  // m/s² per V
  double p5 = 1.0891;  // 1/s
  double p6 = 2.650;   // 1/s
  // Not in the thesis. The main fans only push forward (section 4.2.1); 3 V
  // gives a top speed of 0.42 m/s, the tail fan ±3 V a top yaw rate of 1.8 rad/s.
  double main_min_v = 0.0;
  double main_max_v = 3.0;
  double tail_limit_v = 3.0;
};

// The thesis gives no error bounds for Table 6; we use ±5 % of each value, about
// the spread of p2 and p6 across its columns.
inline constexpr double kHovercraftRelativeBound = 0.05;

// Angle-only hovercraft (31): ṙ = a·F − b·r, θ̇ = r. Section 2.5 gives no
// numbers; a and b are the yaw parameters of the full hovercraft (p1, p2).
struct AngleParams {
  double a = 1.568;  // rad/s² per V
  double b = 2.556;  // 1/s
  double input_limit_v = 3.0;
};
inline constexpr double kAngleRelativeBound = 0.05;

}  // namespace drhc
