#include <gtest/gtest.h>

#include <random>

#include "common/models/actuators.h"
#include "common/models/angle.h"
#include "common/models/fan_bench.h"
#include "common/models/fan_map.h"
#include "common/models/hovercraft.h"
#include "common/models/integrate.h"
#include "common/models/motor.h"
#include "common/models/perturb.h"
#include "common/models/wheeled.h"
#include "tests/test_util.h"

namespace drhc {
namespace {

using testing::NumericJacobian;
using testing::RelativeError;

template <class Model>
void CheckJacobians(const Model& m, std::uint64_t seed, double state_scale) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    typename Model::State x;
    typename Model::Input u;
    for (int i = 0; i < Model::kNx; ++i) x[i] = state_scale * U(rng);
    for (int i = 0; i < Model::kNu; ++i) u[i] = 2.0 * U(rng);
    typename Model::StateJacobian A;
    typename Model::InputJacobian B;
    m.Jacobians(x, u, &A, &B);
    const auto fx = [&](const Eigen::VectorXd& xv) {
      return Eigen::VectorXd(m.f(typename Model::State(xv), u));
    };
    const auto fu = [&](const Eigen::VectorXd& uv) {
      return Eigen::VectorXd(m.f(x, typename Model::Input(uv)));
    };
    EXPECT_LT(RelativeError(A, NumericJacobian(fx, x)), 1e-7) << "trial " << trial;
    EXPECT_LT(RelativeError(B, NumericJacobian(fu, u)), 1e-7) << "trial " << trial;

    // The RK4 step's exact sensitivities.
    const double h = 0.02;
    Rk4Step(m, x, u, h, &A, &B);
    const auto sx = [&](const Eigen::VectorXd& xv) {
      return Eigen::VectorXd(Rk4Step(m, typename Model::State(xv), u, h));
    };
    const auto su = [&](const Eigen::VectorXd& uv) {
      return Eigen::VectorXd(Rk4Step(m, x, typename Model::Input(uv), h));
    };
    EXPECT_LT(RelativeError(A, NumericJacobian(sx, x)), 1e-7) << "trial " << trial;
    EXPECT_LT(RelativeError(B, NumericJacobian(su, u)), 1e-7) << "trial " << trial;
  }
}

TEST(ModelsTest, WheeledJacobiansMatchFiniteDifferences) {
  CheckJacobians(WheeledModel(), 11, 3.0);
}

TEST(ModelsTest, HovercraftJacobiansMatchFiniteDifferences) {
  CheckJacobians(HovercraftModel(), 12, 2.0);
}

TEST(ModelsTest, AngleJacobiansMatchFiniteDifferences) { CheckJacobians(AngleModel(), 13, 2.0); }

TEST(ModelsTest, FanBenchJacobiansMatchFiniteDifferences) {
  CheckJacobians(FanBenchModel(FanBenchParams::Main()), 14, 5.0);
}

TEST(ModelsTest, RigMotorHoldsBelowItsCoulombTermAndSettlesAtItsSteadySpeed) {
  const MotorModel m(MotorParams::Left());
  const MotorParams& p = m.params();
  const auto run = [&](double volts, double seconds) {
    MotorModel::State x = MotorModel::State::Zero();
    const MotorModel::Input u(volts);
    for (int k = 0; k < static_cast<int>(seconds / 1e-3); ++k) {
      const MotorModel::State before = x;
      x = Rk4Step(m, x, u, 1e-3);
      m.ApplyStiction(before, u, &x);
    }
    return x;
  };
  // A drive of half the Coulomb term does not turn the wheel at all.
  const MotorModel::State held = run(0.5 * p.a3 / p.a1, 1.0);
  EXPECT_EQ(held[MotorModel::kOmega], 0.0);
  EXPECT_EQ(held[MotorModel::kPhi], 0.0);
  // IC#1's 0.2 V: after 15 time constants the speed is (a1 U − a3) / a2.
  const MotorModel::State moving = run(0.2, 15.0 / p.a2);
  EXPECT_NEAR(moving[MotorModel::kOmega], (p.a1 * 0.2 - p.a3) / p.a2, 1e-5);
}

TEST(ModelsTest, FanMapDerivativeMatchesFiniteDifferences) {
  for (const FanMap& fan : {FanMap::Tail(), FanMap::Main()}) {
    for (double u = -1.5; u <= 1.5; u += 0.1) {
      const double h = 1e-6;
      const double fd = (fan.MotorVoltage(u + h) - fan.MotorVoltage(u - h)) / (2 * h);
      EXPECT_NEAR(fan.MotorVoltageDerivative(u), fd, 1e-6 * std::max(1.0, std::abs(fd)));
    }
  }
}

TEST(ModelsTest, FanMapEvaluatesThePolynomialOfTable5) {
  // IC#9's step of 0.45 V on the main motor: K = Σ b_i 0.45^i with Table 5's means.
  const double u = 0.45;
  const double k = -0.07804 * u + 3.3995 * u * u + 1.9155 * std::pow(u, 3) +
                   1.385 * std::pow(u, 4) - 0.30785 * std::pow(u, 5);
  EXPECT_NEAR(FanMap::Main().DutyRatio(u), k, 1e-12);
  EXPECT_NEAR(FanMap::Main().MotorVoltage(u), 7.0 * k, 1e-12);
  EXPECT_DOUBLE_EQ(FanMap::Tail().DutyRatio(0.0), 0.0);
}

TEST(ActuatorsTest, IdealActuatorsPassTheCommandedVoltages) {
  Actuators ideal;
  Eigen::VectorXd eff;
  ideal.Apply(Eigen::Vector2d(0.1, -7.0), 1e-3, &eff);
  EXPECT_EQ(eff, Eigen::VectorXd(Eigen::Vector2d(0.1, -7.0)));
  EXPECT_DOUBLE_EQ(ideal.battery_gain(), 1.0);
}

TEST(ActuatorsTest, FanMapsSaturateAtTheStepTestsAndAreAsymmetricBelow) {
  const Actuators::Fan tail = Actuators::TailFan(FanMap::Tail());
  const Actuators::Fan main = Actuators::MainFan(FanMap::Main());
  // Table 4's map reaches ±1 at 0.67 V and -0.59 V, Table 5's at 0.48 V.
  EXPECT_NEAR(tail.saturation_high_v(), 0.67, 0.01);
  EXPECT_NEAR(tail.saturation_low_v(), -0.59, 0.01);
  EXPECT_NEAR(main.saturation_high_v(), 0.48, 0.01);
  // The step tests (54) was identified from saturate the maps: the plant
  // gives there what the model believes, U_eff = U_step.
  EXPECT_DOUBLE_EQ(tail.Input(1.2), 1.2);
  EXPECT_DOUBLE_EQ(tail.Input(-1.2), -1.2);
  EXPECT_DOUBLE_EQ(main.Input(1.5), 1.6);
  // Beyond, no more thrust: 3 V acts as the step's voltage.
  EXPECT_DOUBLE_EQ(tail.Input(3.0), 1.2);
  EXPECT_DOUBLE_EQ(main.Input(3.0), 1.6);
  // Below, the polynomial's shape: the tail pushes harder backwards (Fig.49),
  // the main fan's map is near quadratic (0.3 V acts as about 0.55 V).
  const double plus = tail.Input(0.3);
  const double minus = tail.Input(-0.3);
  EXPECT_NEAR(plus, 0.335, 0.005);
  EXPECT_NEAR(minus, -0.405, 0.005);
  EXPECT_NEAR(main.Input(0.3), 0.55, 0.01);
  EXPECT_DOUBLE_EQ(main.Input(0.0), 0.0);
  // A hovercraft's actuators with fan maps apply its own (perturbed) maps.
  Actuators a(ModelKind::kHovercraft, ActuatorSettings::Real(ModelKind::kHovercraft), 3, 10.0);
  Eigen::VectorXd eff;
  a.Apply(Eigen::Vector2d(2.0, -2.0), 1e-3, &eff);
  EXPECT_DOUBLE_EQ(eff[0], 1.6);
  EXPECT_DOUBLE_EQ(eff[1], -1.2);
  a.Apply(Eigen::Vector2d(0.3, 0.3), 1e-3, &eff);
  EXPECT_GT(eff[0], 0.3);
  EXPECT_NE(eff[1], plus);  // not Table 4's mean map
  EXPECT_NEAR(eff[1], plus, 0.05);
}

TEST(ActuatorsTest, AFansInverseGivesTheVoltageForAnEffectiveInput) {
  // The main fans push forward only (0 to 1.6 V effective), the tail both ways.
  const struct {
    Actuators::Fan fan;
    double lo, hi;
  } cases[] = {{Actuators::MainFan(), 0.0, Actuators::kMainStepV},
               {Actuators::TailFan(), -Actuators::kTailStepV, Actuators::kTailStepV}};
  for (const auto& c : cases) {
    for (double u = c.lo; u <= c.hi + 1e-9; u += 0.05) {
      EXPECT_NEAR(c.fan.Input(c.fan.VoltageFor(u)), u, 1e-4) << u;
    }
    // Beyond what it gives: its saturation voltage.
    EXPECT_DOUBLE_EQ(c.fan.VoltageFor(c.hi + 0.5), c.fan.saturation_high_v());
    EXPECT_DOUBLE_EQ(c.fan.VoltageFor(0.0), 0.0);
  }
}

TEST(ActuatorsTest, WheeledDeadBandAndBatterySag) {
  ActuatorSettings s;
  s.dead_band_v = 0.3;
  s.battery_sag_per_min = 0.05;
  Actuators a(ModelKind::kWheeled, s, 1, 10.0);
  Eigen::VectorXd eff;
  a.Apply(Eigen::Vector2d(0.2, -0.25), 1e-3, &eff);
  EXPECT_EQ(eff, Eigen::VectorXd(Eigen::Vector2d::Zero()));  // inside the dead band
  a.Apply(Eigen::Vector2d(5.0, -5.3), 1e-3, &eff);
  EXPECT_NEAR(eff[0], 4.7, 1e-6);
  EXPECT_NEAR(eff[1], -5.0, 1e-6);
  // A minute at the limit (both wheels) costs 5 % of the gain.
  for (int k = 0; k < 60000; ++k) a.Apply(Eigen::Vector2d(10.3, -10.3), 1e-3, &eff);
  EXPECT_NEAR(a.battery_gain(), 0.95, 0.002);
  a.Apply(Eigen::Vector2d(5.3, 5.3), 1e-3, &eff);
  EXPECT_NEAR(eff[0], 5.0 * a.battery_gain(), 1e-3);
  // It never falls below half.
  for (int k = 0; k < 1200000; ++k) a.Apply(Eigen::Vector2d(10.3, 10.3), 1e-3, &eff);
  EXPECT_DOUBLE_EQ(a.battery_gain(), 0.5);
}

TEST(ModelsTest, CircleReferenceIsFeasibleWithinTheVoltageLimit) {
  // (59)/(76): 0.75 m/s at 1 rad/s. The steady-state voltage of each motor
  // (ω̇ = 0 in (43)) must leave headroom under the limit for transients.
  const WheeledParams p;
  const double v = 0.75, w = 1.0;
  const double omega_r = (v + p.half_axle_m * w) / p.wheel_radius_m;
  const double omega_l = (v - p.half_axle_m * w) / p.wheel_radius_m;
  const double u_r = (p.a2_right * omega_r + p.a3_right) / p.a1_right;
  const double u_l = (p.a2_left * omega_l + p.a3_left) / p.a1_left;
  EXPECT_LT(u_r, 0.8 * p.voltage_limit_v);
  EXPECT_LT(u_l, 0.8 * p.voltage_limit_v);
  // And the model agrees: at those wheel speeds and voltages ω̇ = 0, and the
  // vehicle moves at v and turns at w.
  const WheeledModel m(p);
  WheeledModel::State x;
  x << 0, 0, 0.3, omega_l, omega_r;
  const WheeledModel::State dx = m.f(x, WheeledModel::Input(u_l, u_r));
  EXPECT_NEAR(dx[WheeledModel::kOmegaL], 0.0, 0.01);  // smooth sgn ≈ 1 here
  EXPECT_NEAR(dx[WheeledModel::kOmegaR], 0.0, 0.01);
  EXPECT_NEAR(std::hypot(dx[0], dx[1]), v, 1e-12);
  EXPECT_NEAR(dx[WheeledModel::kTheta], w, 1e-12);
}

TEST(ModelsTest, HovercraftReference91NeedsAboutOneVolt) {
  // The settled Table 6 set: (91)'s 0.1414 m/s needs U_hM = u p5 / p4 ≈ 1 V,
  // inside the thesis's step-test range and the 3 V limit.
  const HovercraftParams p;
  const double u_needed = 0.1 * std::sqrt(2.0) * p.p5 / p.p4;
  EXPECT_GT(u_needed, 0.5);
  EXPECT_LT(u_needed, 1.5);
  EXPECT_LT(u_needed, p.main_max_v);
}

TEST(ModelsTest, StictionHoldsAWheelAtRestUnderSmallVoltage) {
  const WheeledModel plant(WheeledParams{}, Friction::kDiscontinuous);
  WheeledModel::State x = WheeledModel::State::Zero();
  // a1·U = 59.3 · 1e-4 < a3 = 0.0094: the motor cannot break away.
  const WheeledModel::Input u(1e-4, 1e-4);
  for (int i = 0; i < 1000; ++i) {
    const WheeledModel::State before = x;
    x = Rk4Step(plant, x, u, 1e-3);
    plant.ApplyStiction(before, u, &x);
  }
  EXPECT_EQ(x[WheeledModel::kOmegaL], 0.0);
  EXPECT_EQ(x[WheeledModel::kOmegaR], 0.0);
  // A real voltage moves it.
  const WheeledModel::Input go(0.4, 0.4);
  const WheeledModel::State before = x;
  x = Rk4Step(plant, x, go, 1e-3);
  plant.ApplyStiction(before, go, &x);
  EXPECT_GT(x[WheeledModel::kOmegaL], 0.0);
}

TEST(ModelsTest, PerturbationIsSeededAndWithinBounds) {
  const WheeledParams n;
  const WheeledParamBounds b;
  const WheeledParams p1 = PerturbWithinBounds(n, 7), p2 = PerturbWithinBounds(n, 7);
  const WheeledParams p3 = PerturbWithinBounds(n, 8);
  EXPECT_EQ(p1.a1_right, p2.a1_right);
  EXPECT_NE(p1.a1_right, p3.a1_right);
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    const WheeledParams p = PerturbWithinBounds(n, seed);
    EXPECT_LE(std::abs(p.a1_left - n.a1_left), b.a1_left);
    EXPECT_LE(std::abs(p.a2_left - n.a2_left), b.a2_left);
    EXPECT_LE(std::abs(p.a3_left - n.a3_left), b.a3_left);
    EXPECT_LE(std::abs(p.a1_right - n.a1_right), b.a1_right);
    EXPECT_LE(std::abs(p.a2_right - n.a2_right), b.a2_right);
    EXPECT_LE(std::abs(p.a3_right - n.a3_right), b.a3_right);
    const HovercraftParams h = PerturbWithinBounds(HovercraftParams{}, seed);
    EXPECT_LE(std::abs(h.p5 - HovercraftParams{}.p5), 0.05 * HovercraftParams{}.p5 + 1e-15);
  }
}

}  // namespace
}  // namespace drhc
