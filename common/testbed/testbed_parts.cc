#include "common/testbed/testbed_parts.h"

#include "common/models/perturb.h"

namespace drhc {

VehicleModel TrueModel(const VehicleConfig& v) {
  const bool first_side = v.side == 0;
  switch (v.model) {
    case ModelKind::kWheeled:
      return WheeledModel(PerturbWithinBounds(WheeledParams{}, v.parameter_seed),
                          Friction::kDiscontinuous);
    case ModelKind::kHovercraft:
      return HovercraftModel(PerturbWithinBounds(HovercraftParams{}, v.parameter_seed));
    case ModelKind::kAngle:
      return AngleModel(PerturbWithinBounds(AngleParams{}, v.parameter_seed));
    case ModelKind::kMotor:
      return MotorModel(PerturbWithinBounds(
          first_side ? MotorParams::Left() : MotorParams::Right(), v.parameter_seed,
          first_side ? MotorParamBounds::Left() : MotorParamBounds::Right()));
    case ModelKind::kFan:
      break;
  }
  return FanBenchModel(PerturbWithinBounds(
      first_side ? FanBenchParams::Tail() : FanBenchParams::Main(), v.parameter_seed,
      first_side ? FanBenchParamBounds::Tail() : FanBenchParamBounds::Main()));
}

Actuators TrueActuators(const VehicleConfig& v) {
  return Actuators(v.model, v.actuators, v.parameter_seed, WheeledParams{}.voltage_limit_v);
}

bool PoseOfState(ModelKind kind, const double* s, std::size_t size, Pose* pose) {
  const ModelFacts& f = Facts(kind);
  if (f.pose_theta < 0 || size != static_cast<std::size_t>(f.nx)) return false;
  *pose = {f.pose_x >= 0 ? s[f.pose_x] : 0.0, f.pose_y >= 0 ? s[f.pose_y] : 0.0, s[f.pose_theta]};
  return true;
}

void WritePlantRow(std::ostream& log, std::int64_t t_us, int vehicle, const Eigen::VectorXd& x,
                   const Eigen::VectorXd& u, bool synced, bool failsafe) {
  log << t_us << ',' << vehicle;
  for (Eigen::Index k = 0; k < 6; ++k) {
    log << ',';
    if (k < x.size()) log << x[k];
  }
  for (Eigen::Index k = 0; k < 2; ++k) {
    log << ',';
    if (k < u.size()) log << u[k];
  }
  log << ',' << synced << ',' << failsafe << '\n';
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
