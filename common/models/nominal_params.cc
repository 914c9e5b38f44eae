#include "common/models/nominal_params.h"

#include <random>

#include "common/models/perturb.h"

namespace drhc {
namespace {

double Uniform(std::mt19937_64& rng, double nominal, double bound) {
  return std::uniform_real_distribution<double>(nominal - bound, nominal + bound)(rng);
}

}  // namespace

WheeledParams PerturbWithinBounds(const WheeledParams& nominal, std::uint64_t seed,
                                  const WheeledParamBounds& b) {
  std::mt19937_64 rng(seed);
  WheeledParams p = nominal;
  p.a1_left = Uniform(rng, nominal.a1_left, b.a1_left);
  p.a2_left = Uniform(rng, nominal.a2_left, b.a2_left);
  p.a3_left = Uniform(rng, nominal.a3_left, b.a3_left);
  p.a1_right = Uniform(rng, nominal.a1_right, b.a1_right);
  p.a2_right = Uniform(rng, nominal.a2_right, b.a2_right);
  p.a3_right = Uniform(rng, nominal.a3_right, b.a3_right);
  return p;
}

HovercraftParams PerturbWithinBounds(const HovercraftParams& nominal, std::uint64_t seed,
                                     double relative_bound) {
  std::mt19937_64 rng(seed);
  HovercraftParams p = nominal;
  for (double* v : {&p.p1, &p.p2, &p.p3, &p.p4, &p.p5, &p.p6}) {
    *v = Uniform(rng, *v, relative_bound * *v);
  }
  return p;
}

MotorParams PerturbWithinBounds(const MotorParams& nominal, std::uint64_t seed,
                                const MotorParamBounds& b) {
  std::mt19937_64 rng(seed);
  MotorParams p = nominal;
  p.a1 = Uniform(rng, nominal.a1, b.a1);
  p.a2 = Uniform(rng, nominal.a2, b.a2);
  p.a3 = Uniform(rng, nominal.a3, b.a3);
  return p;
}

FanBenchParams PerturbWithinBounds(const FanBenchParams& nominal, std::uint64_t seed,
                                   const FanBenchParamBounds& b) {
  std::mt19937_64 rng(seed);
  FanBenchParams p = nominal;
  p.b1 = Uniform(rng, nominal.b1, b.b1);
  p.b2 = Uniform(rng, nominal.b2, b.b2);
  p.b3 = Uniform(rng, nominal.b3, b.b3);
  p.b4 = Uniform(rng, nominal.b4, b.b4);
  p.b5 = Uniform(rng, nominal.b5, b.b5);
  return p;
}

AngleParams PerturbWithinBounds(const AngleParams& nominal, std::uint64_t seed,
                                double relative_bound) {
  std::mt19937_64 rng(seed);
  AngleParams p = nominal;
  p.a = Uniform(rng, p.a, relative_bound * p.a);
  p.b = Uniform(rng, p.b, relative_bound * p.b);
  return p;
}

}  // namespace drhc
