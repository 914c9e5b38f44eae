#include "common/rhc/reference.h"

#include <algorithm>
#include <cmath>

namespace drhc {

PositionReference CircleReference(Eigen::Vector2d c, double r, double w) {
  return [c, r, w](double t) {
    return Eigen::Vector2d(c.x() + r * std::cos(w * t), c.y() + r * std::sin(w * t));
  };
}

PositionReference ThesisCircle76() { return CircleReference({1.6, 1.2}, 0.75, 1.0); }

PositionReference ThesisLine63() {
  return [](double t) { return Eigen::Vector2d(0.25 + 0.05 * t, 0.6 + 0.05 * std::min(t, 25.0)); };
}

PositionReference ThesisLine91(bool hold_after_20s) {
  return [hold_after_20s](double t) {
    const double tc = std::min(t, 20.0);
    const double climb = hold_after_20s ? 0.0 : std::max(t - 20.0, 0.0);
    return Eigen::Vector2d(2.5 + 0.1 * tc, 2.75 + 0.1 * tc + climb);
  };
}

PositionReference ConstantReference(Eigen::Vector2d p) {
  return [p](double) { return p; };
}

std::function<ReferenceState(double)> PositionStateReference(PositionReference ref, int num_states,
                                                             int pos_x, int pos_y) {
  return [ref = std::move(ref), num_states, pos_x, pos_y](double t) {
    ReferenceState x = ReferenceState::Zero(num_states);
    const Eigen::Vector2d p = ref(t);
    x[pos_x] = p.x();
    x[pos_y] = p.y();
    return x;
  };
}

double RampedTime(double t, double ramp_s) {
  if (!(ramp_s > 0)) return t;
  if (t <= 0) return 0.0;
  return t < ramp_s ? t * t / (2 * ramp_s) : t - 0.5 * ramp_s;
}

double NearestReferenceTime(const PositionReference& ref, const Eigen::Vector2d& p, double from_s,
                            double to_s, double step_s) {
  double best_tau = to_s, best = (ref(to_s) - p).squaredNorm();
  const int n = static_cast<int>(std::ceil((to_s - from_s) / step_s));
  for (int k = 1; k <= n; ++k) {  // from to_s backwards: a tie keeps the later
    const double tau = std::max(from_s, to_s - k * step_s);
    const double d = (ref(tau) - p).squaredNorm();
    if (d < best) {
      best = d;
      best_tau = tau;
    }
  }
  return best_tau;
}

namespace {

PositionReference Path(const ReferenceSpec& s) {
  if (s.type == "circle76") return ThesisCircle76();
  if (s.type == "line63") return ThesisLine63();
  if (s.type == "line91") return ThesisLine91();
  if (s.type == "line91_hold") return ThesisLine91(true);
  if (s.type == "circle92") return CircleReference({2.5, 2.5}, 1.5, 0.01);
  if (s.type == "circle") return CircleReference(s.center_m, s.radius_m, s.rate_rad_s);
  return ConstantReference(s.position_m);
}

}  // namespace

PositionReference MakeReference(const ReferenceSpec& s) {
  PositionReference path = Path(s);
  if (!(s.ramp_s > 0)) return path;
  return [path = std::move(path), ramp = s.ramp_s](double t) { return path(RampedTime(t, ramp)); };
}


}  // namespace drhc
