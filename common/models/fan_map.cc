#include "common/models/fan_map.h"

namespace drhc {

FanMap FanMap::Tail() { return FanMap({0.84485, -0.33593, 2.0569, 0.082515, -0.306065}); }

FanMap FanMap::Main() { return FanMap({-0.07804, 3.3995, 1.9155, 1.385, -0.30785}); }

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
