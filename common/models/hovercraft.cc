#include "common/models/hovercraft.h"

#include <cmath>

namespace drhc {

HovercraftModel::State HovercraftModel::f(const State& x, const Input& in) const {
  const Params& p = params_;
  const double u = x[kU], v = x[kV], r = x[kR], th = x[kTheta];
  const double c = std::cos(th), s = std::sin(th);
  State dx;
  dx[kU] = p.p4 * in[0] - p.p5 * u + v * r;
  dx[kV] = -p.p6 * v - u * r;
  dx[kR] = p.p1 * in[1] - p.p2 * r - p.p3 * in[0];
  dx[kX] = u * c - v * s;
  dx[kY] = u * s + v * c;
  dx[kTheta] = r;
  return dx;
}

void HovercraftModel::Jacobians(const State& x, const Input& /*in*/, StateJacobian* A,
                                InputJacobian* B) const {
  const Params& p = params_;
  const double u = x[kU], v = x[kV], r = x[kR], th = x[kTheta];
  const double c = std::cos(th), s = std::sin(th);
  A->setZero();
  (*A)(kU, kU) = -p.p5;
  (*A)(kU, kV) = r;
  (*A)(kU, kR) = v;
  (*A)(kV, kU) = -r;
  (*A)(kV, kV) = -p.p6;
  (*A)(kV, kR) = -u;
  (*A)(kR, kR) = -p.p2;
  (*A)(kX, kU) = c;
  (*A)(kX, kV) = -s;
  (*A)(kX, kTheta) = -u * s - v * c;
  (*A)(kY, kU) = s;
  (*A)(kY, kV) = c;
  (*A)(kY, kTheta) = u * c - v * s;
  (*A)(kTheta, kR) = 1.0;
  B->setZero();
  (*B)(kU, 0) = p.p4;
  (*B)(kR, 0) = -p.p3;
  (*B)(kR, 1) = p.p1;
}

}  // namespace drhc
