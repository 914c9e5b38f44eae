// The one percentile of the project (C++ summaries, benchmarks and
// scripts/runreport.py's _pct agree on it): the order statistic at index
// ⌊q·n⌋ of the n sorted values, clamped to n − 1. No interpolation: every
// reported p50/p99 is a value that was observed (the p99 of 100 steps is
// the largest, of 1000 steps the 991st smallest).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

namespace drhc {

// The index ⌊q·n⌋ of n > 0 sorted values, clamped to n − 1.
inline std::size_t PercentileIndex(std::size_t n, double q) {
  return std::min(n - 1, static_cast<std::size_t>(std::floor(q * static_cast<double>(n))));
}

// nullopt for no values.
inline std::optional<double> Percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::nullopt;
  const std::size_t k = PercentileIndex(values.size(), q);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

}  // namespace drhc
