#include <gtest/gtest.h>

#include <random>

#include "common/models/wheeled.h"
#include "common/rhc/shooting.h"
#include "common/spline/cubic_spline.h"

namespace drhc {
namespace {

Eigen::VectorXd RandomPoints(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  Eigen::VectorXd c(n);
  for (int i = 0; i < n; ++i) c[i] = U(rng);
  return c;
}

TEST(SplineTest, PassesThroughItsControlPoints) {
  for (int n : {2, 3, 4, 7, 10}) {
    const SplineBasis b(n, 1.0);
    const Eigen::VectorXd c = RandomPoints(n, n);
    for (int j = 0; j < n; ++j) EXPECT_NEAR(b.Row(b.knot_time_s(j)).dot(c), c[j], 1e-12);
  }
}

TEST(SplineTest, HasNaturalEndsAndContinuousCurvature) {
  const SplineBasis b(5, 1.0);
  const Eigen::VectorXd c = RandomPoints(5, 3);
  EXPECT_NEAR(b.Row(0.0, 2).dot(c), 0.0, 1e-10);
  EXPECT_NEAR(b.Row(1.0, 2).dot(c), 0.0, 1e-10);
  for (int j = 1; j < 4; ++j) {  // first and second derivative continuous at interior knots
    const double t = b.knot_time_s(j);
    for (int d : {0, 1, 2}) {
      EXPECT_NEAR(b.Row(t - 1e-9, d).dot(c), b.Row(t + 1e-9, d).dot(c), 1e-6) << "d=" << d;
    }
  }
}

TEST(SplineTest, SampleMatrixEqualsDirectEvaluation) {
  const SplineBasis b(4, 1.0);
  const Eigen::VectorXd c = RandomPoints(4, 5);
  Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(50, 0.0, 0.98);
  const Eigen::VectorXd samples = b.SampleMatrix(times) * c;
  // Direct evaluation: the spline built by SplineTrajectory from the values.
  Eigen::MatrixXd values = c.transpose();
  const SplineTrajectory traj(b, 3.0, values);
  for (int k = 0; k < times.size(); ++k) {
    EXPECT_NEAR(samples[k], traj.At(3.0 + times[k])[0], 1e-12);
    // And against a textbook natural-spline evaluation from the second derivatives.
    const Eigen::VectorXd M = b.SecondDerivativeMap() * c;
    const double h = b.knot_spacing_s();
    const int i = std::min(static_cast<int>(times[k] / h), 2);
    const double a = ((i + 1) * h - times[k]) / h, bb = 1 - a;
    const double direct = a * c[i] + bb * c[i + 1] +
                          ((a * a * a - a) * M[i] + (bb * bb * bb - bb) * M[i + 1]) * h * h / 6;
    EXPECT_NEAR(samples[k], direct, 1e-12);
  }
}

TEST(SplineTest, DerivativeRowsMatchFiniteDifferences) {
  const SplineBasis b(6, 1.0);
  const Eigen::VectorXd c = RandomPoints(6, 9);
  const double h = 1e-5;
  for (double t = 0.05; t < 0.97; t += 0.1) {  // away from the knots (0.2 apart)
    for (int d = 1; d <= 3; ++d) {
      const double fd = (b.Row(t + h, d - 1).dot(c) - b.Row(t - h, d - 1).dot(c)) / (2 * h);
      EXPECT_NEAR(b.Row(t, d).dot(c), fd, 1e-4 * std::max(1.0, std::abs(fd))) << "d=" << d;
    }
  }
}

TEST(SplineTest, ReproducesALineExactly) {
  const SplineBasis b(5, 2.0);
  Eigen::VectorXd c(5);
  for (int j = 0; j < 5; ++j) c[j] = 1.0 + 3.0 * b.knot_time_s(j);
  for (double t = 0.0; t <= 2.0; t += 0.13) {
    EXPECT_NEAR(b.Row(t).dot(c), 1.0 + 3.0 * t, 1e-12);
    EXPECT_NEAR(b.Row(t, 1).dot(c), 3.0, 1e-12);
  }
}

TEST(SplineTest, NotAKnotEndsReproduceACubicExactly) {
  // With not-a-knot ends the spline is exact for cubics (natural ends are
  // not: they force zero curvature at both ends).
  const auto cubic = [](double t) { return 0.5 - t + 2.0 * t * t - 1.5 * t * t * t; };
  for (int n : {4, 5, 8}) {
    const SplineBasis b(n, 1.0, SplineEnds::kNotAKnot);
    Eigen::VectorXd c(n);
    for (int j = 0; j < n; ++j) c[j] = cubic(b.knot_time_s(j));
    for (double t = 0.0; t <= 1.0; t += 0.05) {
      EXPECT_NEAR(b.Row(t).dot(c), cubic(t), 1e-12) << "n=" << n;
      EXPECT_NEAR(b.Row(t, 2).dot(c), 4.0 - 9.0 * t, 1e-9) << "n=" << n;
    }
  }
  const SplineBasis parabola(3, 2.0, SplineEnds::kNotAKnot);
  const Eigen::Vector3d c(1.0, 2.0, 5.0);  // 1 + 0 t + 1 t² at t = 0, 1, 2
  EXPECT_NEAR(parabola.Row(0.5).dot(c), 1.25, 1e-12);
}

TEST(SplineTest, HoldsEndValuesOutsideTheHorizon) {
  const SplineBasis b(4, 1.0);
  const Eigen::VectorXd c = RandomPoints(4, 2);
  EXPECT_DOUBLE_EQ(b.Row(-0.5).dot(c), c[0]);
  EXPECT_DOUBLE_EQ(b.Row(1.5).dot(c), c[3]);
  EXPECT_DOUBLE_EQ(b.Row(1.5, 1).dot(c), 0.0);
}

TEST(SplineTest, ShiftedTrajectoryAgreesWithTheOriginalOnTheOverlap) {
  const SplineBasis b(11, 1.0);
  Eigen::MatrixXd values(2, 11);
  for (int j = 0; j < 11; ++j) {
    const double t = b.knot_time_s(j);
    values(0, j) = std::sin(2 * t);
    values(1, j) = t * t;
  }
  const SplineTrajectory traj(b, 5.0, values);
  const SplineTrajectory shifted = traj.ShiftedBy(0.1);
  EXPECT_DOUBLE_EQ(shifted.start_time_s(), 5.1);
  for (double t = 5.1; t <= 6.0; t += 0.1) {
    EXPECT_NEAR(shifted.At(t)[0], traj.At(t)[0], 1e-3);
    EXPECT_NEAR(shifted.At(t)[1], traj.At(t)[1], 1e-3);
  }
}

TEST(SplineTest, RejectsBadArguments) {
  EXPECT_THROW(SplineBasis(1, 1.0), std::invalid_argument);
  EXPECT_THROW(SplineBasis(4, 0.0), std::invalid_argument);
  EXPECT_THROW(SplineBasis(4, 1.0).Row(0.5, 4), std::invalid_argument);
  EXPECT_THROW(SplineTrajectory(SplineBasis(4, 1.0), 0.0, Eigen::MatrixXd::Zero(2, 3)),
               std::invalid_argument);
}

// The warm-start shift as one matrix per channel (ShootingParameterization::
// Shift) is the spline re-anchored δ later, as SplineTrajectory::ShiftedBy
// computes it, for a period, two, one just off a period (the cached matrix),
// and shifts past the horizon's end.
TEST(SplineTest, TheWarmStartShiftIsTheSplineShiftedByDelta) {
  const ShootingParameterization<WheeledModel> param(WheeledModel(), HorizonConfig{});
  const int nc = HorizonConfig{}.control_points;
  const Eigen::VectorXd p = RandomPoints(param.num_variables(), 7);
  for (const double delta : {0.1, 0.2, 0.1 + 1e-12, 0.1, 0.95, 1.3}) {
    Eigen::VectorXd shifted;
    param.Shift(p, delta, &shifted);
    const Eigen::MatrixXd expected = param.ToTrajectory(p, 5.0).ShiftedBy(delta).values();
    ASSERT_EQ(shifted.size(), p.size());
    for (int c = 0; c < WheeledModel::kNu; ++c) {
      EXPECT_LT((shifted.segment(c * nc, nc) - expected.row(c).transpose()).cwiseAbs().maxCoeff(),
                1e-9)
          << "delta " << delta << " channel " << c;
    }
  }
}

}  // namespace
}  // namespace drhc
