#include "common/models/fan_map.h"

namespace drhc {

FanMap FanMap::Of(const FanBenchParams& p) { return FanMap({p.b1, p.b2, p.b3, p.b4, p.b5}); }

FanMap FanMap::Tail() { return Of(FanBenchParams::Tail()); }

FanMap FanMap::Main() { return Of(FanBenchParams::Main()); }

double FanMap::DutyRatio(double u) const {
  // Horner form of Σ b_i u^i, i = 1..5.
  double acc = 0.0;
  for (int i = 4; i >= 0; --i) acc = acc * u + b_[i];
  return acc * u;
}

double FanMap::MotorVoltage(double u) const { return kLevelV * DutyRatio(u); }

double FanMap::MotorVoltageDerivative(double u) const {
  double acc = 0.0;
  for (int i = 4; i >= 0; --i) acc = acc * u + (i + 1) * b_[i];
  return kLevelV * acc;
}

}  // namespace drhc
