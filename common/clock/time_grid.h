// Times on a grid of global µs: the nodes' steps (k·δ), the radio's frames
// (k / frame_hz + phase). Before a run's t = 0 global time is negative, so
// the division rounds towards −∞, not towards zero.
#pragma once

#include <cstdint>

namespace drhc {

// ⌊a / b⌋ for b > 0.
constexpr std::int64_t FloorDiv(std::int64_t a, std::int64_t b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

}  // namespace drhc
