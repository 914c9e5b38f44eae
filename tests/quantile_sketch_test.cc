#include "common/util/quantile_sketch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace drhc {
namespace {

constexpr double kQs[] = {0.0, 0.01, 0.25, 0.5, 0.9, 0.99, 0.999, 1.0};

// Delays in µs as a loaded link has them: mostly 100-300 µs, a tail to tens
// of ms, a few exact zeros and (an offset estimate's error) a few negatives.
std::vector<double> Delays(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::lognormal_distribution<double> body(std::log(180.0), 0.4);
  std::exponential_distribution<double> tail(1.0 / 5000.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> v;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = u(rng);
    v.push_back(r < 0.01 ? 0.0 : r < 0.03 ? -body(rng) * 0.1 : r < 0.08 ? tail(rng) : body(rng));
  }
  return v;
}

TEST(QuantileSketchTest, UpToItsCapEveryQuantileIsPercentilesOrderStatistic) {
  const std::vector<double> v = Delays(QuantileSketch::kExactValues, 1);
  QuantileSketch s;
  EXPECT_FALSE(s.Quantile(0.5).has_value());
  for (const double x : v) s.Add(x);
  EXPECT_EQ(s.count(), v.size());
  EXPECT_EQ(s.bins(), 0u);
  for (const double q : kQs) EXPECT_EQ(*s.Quantile(q), *Percentile(v, q)) << "q " << q;
}

TEST(QuantileSketchTest, PastItsCapEachQuantileIsWithinItsRelativeAccuracyInBoundedMemory) {
  for (const unsigned seed : {2u, 3u}) {
    const std::vector<double> v = Delays(1'000'000, seed);
    QuantileSketch s;
    for (const double x : v) s.Add(x);
    EXPECT_EQ(s.count(), v.size());
    for (const double q : kQs) {
      const double exact = *Percentile(v, q);
      const double bound = QuantileSketch::kRelativeAccuracy * std::abs(exact) + 1e-12;
      EXPECT_NEAR(*s.Quantile(q), exact, bound) << "q " << q << " seed " << seed;
    }
    EXPECT_EQ(*s.Quantile(1.0), *std::max_element(v.begin(), v.end()));
    EXPECT_EQ(*s.Quantile(0.0), *std::min_element(v.begin(), v.end()));
    // One bin per factor γ between the smallest and largest magnitude of
    // each sign (460 a decade), whatever the count: memory bounded by the
    // span of the values, not by how many there are.
    double pos_lo = 1e300, pos_hi = 0, neg_lo = 1e300, neg_hi = 0;
    for (const double x : v) {
      if (x > 0) pos_lo = std::min(pos_lo, x), pos_hi = std::max(pos_hi, x);
      if (x < 0) neg_lo = std::min(neg_lo, -x), neg_hi = std::max(neg_hi, -x);
    }
    const double per_factor = 1.0 / std::log1p(QuantileSketch::kRelativeAccuracy);
    const double span = std::log(pos_hi / pos_lo) + std::log(neg_hi / neg_lo);
    EXPECT_LE(s.bins(), static_cast<std::size_t>(span * per_factor) + 4) << "seed " << seed;
    EXPECT_LT(s.bins(), v.size() / 200) << "seed " << seed;
  }
}

TEST(QuantileSketchTest, PastItsCapIntegerMicrosecondsStillReadAsObservedValues) {
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> us(0, 150);  // one integer per bin up to 200
  std::vector<double> v;
  QuantileSketch s;
  for (int i = 0; i < 100'000; ++i) {
    v.push_back(us(rng));
    s.Add(v.back());
  }
  ASSERT_GT(s.bins(), 0u);
  for (const double q : kQs) EXPECT_EQ(*s.Quantile(q), *Percentile(v, q)) << "q " << q;
}

TEST(QuantileSketchTest, NonFiniteValuesAreNotCounted) {
  QuantileSketch s;
  s.Add(std::numeric_limits<double>::quiet_NaN());
  s.Add(std::numeric_limits<double>::infinity());
  EXPECT_TRUE(s.empty());
  s.Add(2.5);
  EXPECT_EQ(s.count(), 1u);
  EXPECT_EQ(*s.Quantile(0.99), 2.5);
}

}  // namespace
}  // namespace drhc
