#include "common/models/nominal_params.h"

#include <initializer_list>
#include <random>
#include <utility>

#include "common/models/perturb.h"

namespace drhc {
namespace {

double Uniform(std::mt19937_64& rng, double nominal, double bound) {
  return std::uniform_real_distribution<double>(nominal - bound, nominal + bound)(rng);
}

// Each field drawn in turn within its own bound (same seed, same draws).
template <class P, class B>
P PerturbFields(P p, std::uint64_t seed, const B& bounds,
                std::initializer_list<std::pair<double P::*, double B::*>> fields) {
  std::mt19937_64 rng(seed);
  for (const auto& [field, bound] : fields) p.*field = Uniform(rng, p.*field, bounds.*bound);
  return p;
}

// Each field drawn in turn within ± relative_bound of itself.
template <class P>
P PerturbRelative(P p, std::uint64_t seed, double relative_bound,
                  std::initializer_list<double P::*> fields) {
  std::mt19937_64 rng(seed);
  for (double P::*field : fields) p.*field = Uniform(rng, p.*field, relative_bound * p.*field);
  return p;
}

}  // namespace

WheeledParams PerturbWithinBounds(const WheeledParams& nominal, std::uint64_t seed,
                                  const WheeledParamBounds& b) {
  using P = WheeledParams;
  using B = WheeledParamBounds;
  return PerturbFields(nominal, seed, b,
                       {{&P::a1_left, &B::a1_left},
                        {&P::a2_left, &B::a2_left},
                        {&P::a3_left, &B::a3_left},
                        {&P::a1_right, &B::a1_right},
                        {&P::a2_right, &B::a2_right},
                        {&P::a3_right, &B::a3_right}});
}

HovercraftParams PerturbWithinBounds(const HovercraftParams& nominal, std::uint64_t seed,
                                     double relative_bound) {
  using P = HovercraftParams;
  return PerturbRelative(nominal, seed, relative_bound,
                         {&P::p1, &P::p2, &P::p3, &P::p4, &P::p5, &P::p6});
}

MotorParams PerturbWithinBounds(const MotorParams& nominal, std::uint64_t seed,
                                const MotorParamBounds& b) {
  using P = MotorParams;
  using B = MotorParamBounds;
  return PerturbFields(nominal, seed, b, {{&P::a1, &B::a1}, {&P::a2, &B::a2}, {&P::a3, &B::a3}});
}

FanBenchParams PerturbWithinBounds(const FanBenchParams& nominal, std::uint64_t seed,
                                   const FanBenchParamBounds& b) {
  using P = FanBenchParams;
  using B = FanBenchParamBounds;
  return PerturbFields(
      nominal, seed, b,
      {{&P::b1, &B::b1}, {&P::b2, &B::b2}, {&P::b3, &B::b3}, {&P::b4, &B::b4}, {&P::b5, &B::b5}});
}

AngleParams PerturbWithinBounds(const AngleParams& nominal, std::uint64_t seed,
                                double relative_bound) {
  return PerturbRelative(nominal, seed, relative_bound, {&AngleParams::a, &AngleParams::b});
}

}  // namespace drhc
