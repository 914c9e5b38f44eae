// True (plant) parameters: nominal values perturbed by a seeded uniform amount
// within the error bounds of nominal_params.h. Same seed, same parameters.
#pragma once

#include <cstdint>

#include "common/models/nominal_params.h"

namespace drhc {

WheeledParams PerturbWithinBounds(const WheeledParams& nominal, std::uint64_t seed,
                                  const WheeledParamBounds& bounds = {});
HovercraftParams PerturbWithinBounds(const HovercraftParams& nominal, std::uint64_t seed,
                                     double relative_bound = kHovercraftRelativeBound);
MotorParams PerturbWithinBounds(const MotorParams& nominal, std::uint64_t seed,
                                const MotorParamBounds& bounds);
FanBenchParams PerturbWithinBounds(const FanBenchParams& nominal, std::uint64_t seed,
                                   const FanBenchParamBounds& bounds);
AngleParams PerturbWithinBounds(const AngleParams& nominal, std::uint64_t seed,
                                double relative_bound = kAngleRelativeBound);

}  // namespace drhc
