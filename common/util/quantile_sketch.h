// The quantiles of a run-long series in bounded memory: what a node's
// summary keeps of every step's solve time and every received plan's delay,
// so a process that runs for hours grows by no more than a few hundred kB
// (docs/faults.md "Soak").
//
// The first kExactValues values are kept as they are, and while a series is
// no longer than that every quantile is Percentile's order statistic (an
// observed value; scripts/runreport.py's, read from the logs, agree). Past it
// the values move into logarithmic bins (DDSketch: Masson, Rim and Lee, "A
// fast and fully-mergeable quantile sketch with relative-error guarantees",
// VLDB 2019): bin i holds the magnitudes in (γ^(i−1), γ^i], γ = 1 + α, so
// any value in a quantile's bin is within α = 0.5 % of it (relative). A
// quantile reads its bin as the mean of the values in it (DDSketch reads the
// bin's midpoint and halves the bins): the value itself where the bin holds
// one distinct value, as integer microseconds below 200 µs do. The min
// (q = 0) and the max (q = 1) stay exact. Magnitudes under kZeroBelow count
// as 0. Non-finite values are not counted. Memory: kExactValues doubles,
// then a count and a sum per bin between the smallest and the largest
// magnitude seen (460 bins a decade, 7.4 kB). Written here: Debian packages
// no C or C++ DDSketch or HdrHistogram (only Java's and Go's HdrHistogram).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "common/util/percentile.h"

namespace drhc {

class QuantileSketch {
 public:
  static constexpr std::size_t kExactValues = 4096;
  static constexpr double kRelativeAccuracy = 0.005;  // α
  static constexpr double kZeroBelow = 1e-12;         // |x| under it is 0

  void Add(double x) {
    if (!std::isfinite(x)) return;
    ++count_;
    min_ = std::min(min_, x);
    max_ = std::max(max_, x);
    if (binned_) {
      Bin(x);
      return;
    }
    exact_.push_back(x);
    if (exact_.size() > kExactValues) {
      for (const double v : exact_) Bin(v);
      std::vector<double>().swap(exact_);  // frees the storage
      binned_ = true;
    }
  }

  std::size_t count() const { return count_; }
  bool empty() const { return count_ == 0; }
  // Bins held (0 while exact): the memory the sketch uses past the cap.
  std::size_t bins() const { return positive_.counts.size() + negative_.counts.size(); }

  // The order statistic at index ⌊q·n⌋ (clamped to n − 1), as Percentile;
  // nullopt for no values.
  std::optional<double> Quantile(double q) const {
    if (count_ == 0) return std::nullopt;
    if (!binned_) return Percentile(exact_, q);
    const std::size_t k = PercentileIndex(count_, q);
    if (k == 0) return min_;
    if (k == count_ - 1) return max_;
    // Ascending: the negatives from the largest magnitude, the zeros, the
    // positives from the smallest.
    std::size_t below = 0;  // values before the bin looked at
    for (std::size_t j = negative_.counts.size(); j-- > 0;) {
      below += static_cast<std::size_t>(negative_.counts[j]);
      if (below > k) return -negative_.Mean(j);
    }
    below += static_cast<std::size_t>(zeros_);
    if (below > k) return 0.0;
    for (std::size_t j = 0; j < positive_.counts.size(); ++j) {
      below += static_cast<std::size_t>(positive_.counts[j]);
      if (below > k) return positive_.Mean(j);
    }
    return max_;
  }

 private:
  // The bins offset, offset + 1, … of one sign (magnitudes): how many
  // values each holds and their sum, contiguous, grown at either end to the
  // bins used.
  struct Store {
    int offset = 0;
    std::vector<std::int64_t> counts;
    std::vector<double> sums;
    void Add(int i, double magnitude) {
      if (counts.empty()) {
        offset = i;
        counts.assign(1, 0);
        sums.assign(1, 0.0);
      } else if (i < offset) {
        counts.insert(counts.begin(), static_cast<std::size_t>(offset - i), 0);
        sums.insert(sums.begin(), static_cast<std::size_t>(offset - i), 0.0);
        offset = i;
      } else if (i >= offset + static_cast<int>(counts.size())) {
        counts.resize(static_cast<std::size_t>(i - offset + 1), 0);
        sums.resize(counts.size(), 0.0);
      }
      ++counts[static_cast<std::size_t>(i - offset)];
      sums[static_cast<std::size_t>(i - offset)] += magnitude;
    }
    double Mean(std::size_t j) const { return sums[j] / static_cast<double>(counts[j]); }
  };

  // The bin of a magnitude: ⌈log_γ(magnitude)⌉, γ = 1 + α.
  static int Index(double magnitude) {
    static const double log_gamma = std::log1p(kRelativeAccuracy);
    return static_cast<int>(std::ceil(std::log(magnitude) / log_gamma));
  }

  void Bin(double x) {
    if (std::abs(x) < kZeroBelow) {
      ++zeros_;
    } else if (x > 0) {
      positive_.Add(Index(x), x);
    } else {
      negative_.Add(Index(-x), -x);
    }
  }

  std::size_t count_ = 0;
  double min_ = std::numeric_limits<double>::infinity();
  double max_ = -std::numeric_limits<double>::infinity();
  bool binned_ = false;
  std::vector<double> exact_;  // until binned_
  Store positive_, negative_;
  std::int64_t zeros_ = 0;
};

}  // namespace drhc
