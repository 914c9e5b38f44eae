#include <gtest/gtest.h>

#include <random>

#include "common/models/angle.h"
#include "common/models/integrate.h"
#include "common/rhc/flat_wheeled.h"
#include "tests/test_util.h"

namespace drhc {
namespace {

using testing::NumericJacobian;
using testing::RelativeError;

TEST(FlatTest, WheeledStateInputRoundTripsThroughTheFlatOutputs) {
  const WheeledModel m;
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    WheeledModel::State x;
    // Forward motion (v > 0), any heading, turning either way.
    x << U(rng), U(rng), 3.0 * U(rng), 8.0 + 4.0 * U(rng), 8.0 + 4.0 * U(rng);
    const WheeledModel::Input u(3.0 * U(rng), 3.0 * U(rng));
    const WheeledFlatOutputs z = WheeledStateInputToFlat(m, x, u, 0.7 * U(rng));
    WheeledModel::State x2;
    WheeledModel::Input u2;
    WheeledFlatToStateInput(m, z, &x2, &u2);
    EXPECT_NEAR(std::remainder(x2[2] - x[2], 2 * M_PI), 0.0, 1e-9);
    x2[2] = x[2];
    EXPECT_LT((x2 - x).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
    EXPECT_LT((u2 - u).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
  }
}

TEST(FlatTest, AngleStateInputRoundTripsThroughTheFlatOutput) {
  const AngleModel m;
  for (double r = -1.0; r <= 1.0; r += 0.25) {
    for (double f = -2.0; f <= 2.0; f += 0.5) {
      const AngleModel::State x(r, 0.3 + r);
      const AngleModel::Input u(f);
      double z, zd, zdd;
      m.StateInputToFlat(x, u, &z, &zd, &zdd);
      AngleModel::State x2;
      AngleModel::Input u2;
      m.FlatToStateInput(z, zd, zdd, &x2, &u2);
      EXPECT_NEAR((x2 - x).norm(), 0.0, 1e-12);
      EXPECT_NEAR(u2[0], f, 1e-12);
      // (35) agrees with the dynamics (31): z̈ = ṙ = a F − b r.
      EXPECT_NEAR(zdd, m.f(x, u)[AngleModel::kR], 1e-12);
    }
  }
}

class FlatParamTest : public ::testing::Test {
 protected:
  FlatParamTest() : param_(WheeledModel(), FlatWheeledConfig{{1.0, 5, 50}}) {
    x0_ << 1.0, 0.5, 0.7, 9.0, 11.0;
    param_.set_initial_state(x0_, 4.0);
    p_ = param_.StraightLineGuess();
    std::mt19937_64 rng(43);
    std::uniform_real_distribution<double> U(-0.05, 0.05);
    for (int i = 0; i < p_.size(); ++i) p_[i] += U(rng);
  }
  FlatWheeledParameterization param_;
  WheeledModel::State x0_;
  Eigen::VectorXd p_;
};

TEST_F(FlatParamTest, SensitivitiesMatchFiniteDifferences) {
  TrajectorySamples s;
  param_.Evaluate(p_, true, &s);
  for (int k : {0, 7, 25, 49}) {
    const auto xk = [&](const Eigen::VectorXd& p) {
      TrajectorySamples t;
      param_.Evaluate(p, false, &t);
      return t.x[k];
    };
    const auto uk = [&](const Eigen::VectorXd& p) {
      TrajectorySamples t;
      param_.Evaluate(p, false, &t);
      return t.u[k];
    };
    EXPECT_LT(RelativeError(s.dx_dp[k], NumericJacobian(xk, p_)), 1e-6) << "k=" << k;
    EXPECT_LT(RelativeError(s.du_dp[k], NumericJacobian(uk, p_)), 1e-6) << "k=" << k;
  }
  Eigen::VectorXd g;
  Eigen::MatrixXd G;
  param_.Constraints(p_, &g, &G);
  const auto gf = [&](const Eigen::VectorXd& p) {
    Eigen::VectorXd gv;
    param_.Constraints(p, &gv, nullptr);
    return gv;
  };
  EXPECT_LT(RelativeError(G, NumericJacobian(gf, p_)), 1e-6);
}

TEST_F(FlatParamTest, TrajectoryStartsAtTheStateAndObeysTheDynamics) {
  TrajectorySamples s;
  param_.Evaluate(p_, false, &s);
  EXPECT_NEAR(s.x[0][0], x0_[0], 1e-12);
  EXPECT_NEAR(s.x[0][1], x0_[1], 1e-12);
  // The flat inputs integrated through the model reproduce the flat states
  // (up to the hold of each input over a 20 ms sample).
  const WheeledModel m;
  WheeledModel::State x = s.x[0];
  for (int k = 0; k < 50; ++k) {
    for (int j = 0; j < 20; ++j) {
      // Interpolate the input inside the sample for a fair comparison.
      const double a = j / 20.0;
      const Eigen::VectorXd u =
          k + 1 < 50 ? Eigen::VectorXd((1 - a) * s.u[k] + a * s.u[k + 1]) : s.u[k];
      x = Rk4Step(m, x, WheeledModel::Input(u), s.dt_s / 20);
    }
  }
  EXPECT_NEAR(x[0], s.x[50][0], 0.02);
  EXPECT_NEAR(x[1], s.x[50][1], 0.02);
}

TEST_F(FlatParamTest, ConstraintsEncodeTheInitialVelocityAndYawRate) {
  Eigen::VectorXd lo, hi;
  param_.ConstraintBounds(&lo, &hi);
  const WheeledParams p;
  const double v0 = 0.5 * p.wheel_radius_m * (x0_[3] + x0_[4]);
  EXPECT_NEAR(lo[0], v0 * std::cos(x0_[2]), 1e-12);
  EXPECT_NEAR(hi[1], v0 * std::sin(x0_[2]), 1e-12);
  EXPECT_DOUBLE_EQ(lo(lo.size() - 1), -p.voltage_limit_v);
  EXPECT_DOUBLE_EQ(hi(hi.size() - 1), p.voltage_limit_v);
}

}  // namespace
}  // namespace drhc
