// Coulomb stiction of the plants' motors (their discontinuous friction),
// applied after an integration step: a wheel whose speed crossed zero in the
// step, or sat at zero, stops at zero unless its drive a1·U beats the
// Coulomb term a3 (both rad/s²).
#pragma once

#include <cmath>

namespace drhc {

inline bool HeldByStiction(double w_before, double w_after, double drive, double coulomb) {
  const bool crossed =
      (w_before > 0.0 && w_after < 0.0) || (w_before < 0.0 && w_after > 0.0) || w_before == 0.0;
  return crossed && std::abs(drive) <= coulomb;
}

}  // namespace drhc
