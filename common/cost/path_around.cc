#include "common/cost/path_around.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace drhc {
namespace {

PathAround Straight(const Eigen::Vector2d& p, const Eigen::Vector2d& g) {
  PathAround r;
  const Eigen::Vector2d e = p - g;
  r.length_m = e.norm();
  if (r.length_m > 0) r.gradient = e / r.length_m;
  r.waypoint = g;
  return r;
}

// 2-D cross product a × b.
double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

PathAround PathLength(const Eigen::Vector2d& p, const Eigen::Vector2d& g, const Disk& d) {
  const double rho = d.radius_m;
  const Eigen::Vector2d a = p - d.center, b = g - d.center;
  const double na = a.norm(), nb = b.norm();
  if (rho <= 0 || na <= rho || nb <= rho) return Straight(p, g);
  // Does the segment p→g pass within ρ of the centre?
  const Eigen::Vector2d s = g - p;
  const double len2 = s.squaredNorm();
  const double t = len2 > 0 ? std::clamp(-a.dot(s) / len2, 0.0, 1.0) : 0.0;
  if ((a + t * s).norm() >= rho) return Straight(p, g);
  // Round the disk: the angle from a to b, the tangents' half-angles.
  const double angle = std::atan2(std::abs(Cross(a, b)), a.dot(b));  // in [0, π]
  const double alpha = std::acos(rho / na), beta = std::acos(rho / nb);
  const double arc = std::max(0.0, angle - alpha - beta);
  PathAround r;
  r.around = true;
  const double ta = std::sqrt(na * na - rho * rho), tb = std::sqrt(nb * nb - rho * rho);
  r.length_m = ta + tb + rho * arc;
  // The side: the shorter arc goes the way a turns towards b; a tie (b
  // straight behind, cross = 0) goes counter-clockwise.
  const double side = Cross(a, b) >= 0 ? 1.0 : -1.0;  // +1: counter-clockwise from a
  const double phi = std::atan2(a.y(), a.x()) + side * alpha;
  const Eigen::Vector2d tangent = d.center + rho * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  r.waypoint = tangent;
  const Eigen::Vector2d leg = p - tangent;
  if (leg.norm() > 0) r.gradient = leg / leg.norm();
  return r;
}

PathAround PathLength(const Eigen::Vector2d& p, const Eigen::Vector2d& g,
                      const std::vector<Disk>& disks) {
  PathAround best = Straight(p, g);
  for (const Disk& d : disks) {
    const PathAround r = PathLength(p, g, d);
    if (r.length_m > best.length_m) best = r;
  }
  return best;
}

}  // namespace drhc
