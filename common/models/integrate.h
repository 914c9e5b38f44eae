// One classical Runge-Kutta (RK4) step of ẋ = f(x, u) with u held over the
// step, and optionally its exact derivatives A = ∂x⁺/∂x, B = ∂x⁺/∂u (the
// chain rule through the four stages). Works for any model with the
// State/Input types and f/Jacobians of common/models.
#pragma once

namespace drhc {

template <class Model>
typename Model::State Rk4Step(const Model& m, const typename Model::State& x,
                              const typename Model::Input& u, double h,
                              typename Model::StateJacobian* A = nullptr,
                              typename Model::InputJacobian* B = nullptr) {
  using State = typename Model::State;
  const State k1 = m.f(x, u);
  const State x2 = x + 0.5 * h * k1;
  const State k2 = m.f(x2, u);
  const State x3 = x + 0.5 * h * k2;
  const State k3 = m.f(x3, u);
  const State x4 = x + h * k3;
  const State k4 = m.f(x4, u);
  if (A != nullptr) {
    using SJ = typename Model::StateJacobian;
    using IJ = typename Model::InputJacobian;
    SJ a1, a2, a3, a4;
    IJ b1, b2, b3, b4;
    m.Jacobians(x, u, &a1, &b1);
    m.Jacobians(x2, u, &a2, &b2);
    m.Jacobians(x3, u, &a3, &b3);
    m.Jacobians(x4, u, &a4, &b4);
    const SJ I = SJ::Identity();
    const SJ dk1 = a1;
    const SJ dk2 = a2 * (I + 0.5 * h * dk1);
    const SJ dk3 = a3 * (I + 0.5 * h * dk2);
    const SJ dk4 = a4 * (I + h * dk3);
    *A = I + h / 6.0 * (dk1 + 2.0 * dk2 + 2.0 * dk3 + dk4);
    const IJ ek1 = b1;
    const IJ ek2 = a2 * (0.5 * h * ek1) + b2;
    const IJ ek3 = a3 * (0.5 * h * ek2) + b3;
    const IJ ek4 = a4 * (h * ek3) + b4;
    *B = h / 6.0 * (ek1 + 2.0 * ek2 + 2.0 * ek3 + ek4);
  }
  return x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace drhc
