#include "common/models/kind.h"

#include "common/models/angle.h"
#include "common/models/fan_bench.h"
#include "common/models/hovercraft.h"
#include "common/models/motor.h"
#include "common/models/wheeled.h"

namespace drhc {
namespace {

// Wheeled [x y θ ω_L ω_R] (42); hovercraft [u v r x y θ] (51); angle-only
// [r θ] (31); rig motor [ω φ] (43); bench fan [V̄] (48).
constexpr std::array<ModelFacts, 5> kFacts = {{
    {ModelKind::kWheeled, "wheeled", WheeledModel::kNx, WheeledModel::kNu, {"", ""}, 0, 1, 2, 0, 1, false, StateFilter::kOffsetFree},
    {ModelKind::kHovercraft, "hovercraft", HovercraftModel::kNx, HovercraftModel::kNu, {"", ""},
     HovercraftModel::kX, HovercraftModel::kY, HovercraftModel::kTheta, HovercraftModel::kX,
     HovercraftModel::kY, false, StateFilter::kKalman},
    {ModelKind::kAngle, "angle", AngleModel::kNx, AngleModel::kNu, {"", ""}, -1, -1,
     AngleModel::kTheta, AngleModel::kTheta, -1, false, StateFilter::kNone},
    {ModelKind::kMotor, "motor", MotorModel::kNx, MotorModel::kNu, {"left", "right"}, -1, -1, 1, 1, -1, true, StateFilter::kNone},
    {ModelKind::kFan, "fan", FanBenchModel::kNx, FanBenchModel::kNu, {"tail", "main"}, -1, -1, -1, 0, -1, true, StateFilter::kNone},
}};

}  // namespace

const ModelFacts& Facts(ModelKind kind) { return kFacts[static_cast<std::size_t>(kind)]; }

const char* ToString(ModelKind kind) { return Facts(kind).name; }

std::optional<ModelKind> ModelKindNamed(std::string_view name) {
  for (const ModelFacts& f : kFacts) {
    if (name == f.name) return f.kind;
  }
  return std::nullopt;
}

std::string ModelKindNames() {
  std::string s;
  for (const ModelFacts& f : kFacts) s += (s.empty() ? "" : " | ") + std::string(f.name);
  return s;
}

}  // namespace drhc
