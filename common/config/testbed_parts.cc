#include "common/config/testbed_parts.h"

#include "common/models/perturb.h"

namespace drhc {

VehicleModel TrueModel(const VehicleConfig& v) {
  if (v.model == "wheeled") {
    return WheeledModel(PerturbWithinBounds(WheeledParams{}, v.parameter_seed),
                        Friction::kDiscontinuous);
  }
  if (v.model == "motor") {
    const bool left = v.motor_side != "right";
    return MotorModel(
        PerturbWithinBounds(left ? MotorParams::Left() : MotorParams::Right(), v.parameter_seed,
                            left ? MotorParamBounds::Left() : MotorParamBounds::Right()));
  }
  if (v.model == "fan") {
    const bool tail = v.motor_side != "main";
    return FanBenchModel(PerturbWithinBounds(
        tail ? FanBenchParams::Tail() : FanBenchParams::Main(), v.parameter_seed,
        tail ? FanBenchParamBounds::Tail() : FanBenchParamBounds::Main()));
  }
  if (v.model == "angle") return AngleModel(PerturbWithinBounds(AngleParams{}, v.parameter_seed));
  return HovercraftModel(PerturbWithinBounds(HovercraftParams{}, v.parameter_seed));
}

int NumInputs(const VehicleConfig& v) {
  return std::visit([](const auto& m) { return std::decay_t<decltype(m)>::kNu; }, TrueModel(v));
}

bool PoseOfState(const double* s, std::size_t size, Pose* pose) {
  if (size == 5) {
    *pose = {s[0], s[1], s[2]};
  } else if (size == 2) {  // angle-only [r θ], a rig motor [ω φ]
    *pose = {0.0, 0.0, s[1]};
  } else if (size == 6) {
    *pose = {s[3], s[4], s[5]};
  } else {
    return false;
  }
  return true;
}

void WritePlantRow(std::ostream& log, std::int64_t t_us, int vehicle, const Eigen::VectorXd& x,
                   const Eigen::VectorXd& u) {
  log << t_us << ',' << vehicle;
  for (Eigen::Index k = 0; k < 6; ++k) {
    log << ',';
    if (k < x.size()) log << x[k];
  }
  for (Eigen::Index k = 0; k < u.size(); ++k) log << ',' << u[k];
  log << '\n';
}

void WriteVisionRow(std::ostream& log, int vehicle, const VisionFrame& f) {
  log << vehicle << ',' << f.capture_us << ',' << f.release_us << ',' << f.injected_delay_s << ','
      << f.pose.x << ',' << f.pose.y << ',' << f.pose.theta << ',' << f.velocity.x << ','
      << f.velocity.y << ',' << f.velocity.theta << '\n';
}

void WriteRadioRow(std::ostream& log, std::int64_t t_us, int vehicle, bool neutral, bool armed,
                   bool lost, const Eigen::VectorXd& v) {
  log << t_us << ',' << vehicle << ',' << neutral << ',' << armed << ',' << lost;
  for (Eigen::Index k = 0; k < 4; ++k) {
    log << ',';
    if (k < v.size()) log << v[k];
  }
  log << '\n';
}

}  // namespace drhc
