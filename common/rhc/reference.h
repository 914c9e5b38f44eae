// Reference position trajectories of the thesis, in global time t (s).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>

namespace drhc {

using PositionReference = std::function<Eigen::Vector2d(double t_s)>;

// (59)/(76): centre (1.6, 1.2) m, radius 0.75 m, 1 rad/s.
PositionReference ThesisCircle76();
// A circle c + r (cos ωt, sin ωt); (92) is centre (2.5, 2.5), r 1.5, ω 0.01.
PositionReference CircleReference(Eigen::Vector2d center_m, double radius_m, double rate_rad_s);
// (63): (0.25 + 0.05 t, 0.6 + 0.05 t) until 25 s, then y held.
PositionReference ThesisLine63();
// (91): (2.5 + 0.1 t, 2.75 + 0.1 t) until 20 s, then x held and y + (t − 20).
// hold_after_20s: held at its 20 s point instead (a 1 m/s climb leaves a 5 m
// arena in two seconds).
PositionReference ThesisLine91(bool hold_after_20s = false);
PositionReference ConstantReference(Eigen::Vector2d position_m);

struct ReferenceSpec {
  // circle76 (76), line63 (63), line91 (91), line91_hold ((91) held at its
  // 20 s point), circle92 (92), circle (center, radius_m, rate_rad_s),
  // constant (position).
  std::string type = "circle76";
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double radius_m = 1.0, rate_rad_s = 0.0;
  // Beyond the thesis: a start from rest. With ramp_s = T > 0 the reference
  // runs at its own time τ(t) = t²/(2T) for 0 ≤ t < T and t − T/2 after
  // (τ = 0 before 0): its speed ramps up linearly from 0 over T seconds,
  // and from T on it is the thesis's path, T/2 late.
  double ramp_s = 0.0;
};
PositionReference MakeReference(const ReferenceSpec& spec);
// τ(t) of ReferenceSpec::ramp_s.
double RampedTime(double t_s, double ramp_s);

// Beyond the thesis: a vehicle that starts late rejoins its reference rather
// than chase it. A leader whose controller was restarted mid-run (or synced
// late) stood while its reference ran on; from its first step t1 it reads
// the reference at τ(t) = τ0 + RampedTime(t − t1, ramp_s), τ0 the reference
// time of the point nearest where it stands: the reference waits there and
// speeds up from rest over ramp_s, as a start's ramp does, and stays
// t1 − τ0 + ramp_s / 2 behind from then on.
struct ReferenceRejoin {
  double t1_s = 0.0, tau0_s = 0.0, ramp_s = 0.0;
  double TimeAt(double t_s) const { return tau0_s + RampedTime(t_s - t1_s, ramp_s); }
  double lag_s() const { return t1_s - tau0_s + 0.5 * ramp_s; }  // once ramped
};

// The τ in [from_s, to_s] whose reference point is nearest p, sampled every
// step_s (the latest of equally near ones).
double NearestReferenceTime(const PositionReference& ref, const Eigen::Vector2d& p, double from_s,
                            double to_s, double step_s = 0.01);



// A full state of any model (at most 8 entries), held without the heap, so
// that evaluating a reference N times a step allocates nothing.
using ReferenceState = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 8, 1>;

// A full-state reference x_D(t) of num_states entries with only the position
// (at pos_x, pos_y) filled in from ref, the rest zero, as (59)/(76)/(84).
std::function<ReferenceState(double)> PositionStateReference(PositionReference ref, int num_states,
                                                             int pos_x = 0, int pos_y = 1);

}  // namespace drhc
