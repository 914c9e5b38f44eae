// The length of the shortest path from p to a goal g that goes round circular
// obstacles, and its gradient in p: a cost-to-go that sees past the horizon.
//
// For one disk (centre c, radius ρ) and p, g outside it: if the segment pg
// clears the disk, L = ‖p − g‖; otherwise the path is the tangent from p, the
// arc between the tangent points, and the tangent to g, on the side with the
// shorter arc:
//   L = √(‖p−c‖² − ρ²) + √(‖g−c‖² − ρ²) + ρ·(∠(p−c, g−c) − acos(ρ/‖p−c‖) − acos(ρ/‖g−c‖)).
// L is C¹ across the switch (at tangency both forms agree, as do their
// gradients), and ∂L/∂p is the unit vector from the first waypoint to p (the
// tangent point on p's side, or g when in sight). On the line through c and
// g, behind the disk, the two sides tie; the tie goes to the
// counter-clockwise side (seen from c, from p towards g), so the gradient is
// defined there too and the vehicle is sent one way.
//
// With several disks: the largest of the single-disk lengths (a lower bound of
// the true shortest path, exact while one disk at a time is in the way). A p
// or g inside a disk is measured straight (the obstacle's own barrier term
// keeps vehicles out).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace drhc {

struct Disk {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius_m = 0.0;
};

struct PathAround {
  double length_m = 0.0;
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();  // ∂L/∂p, a unit vector (0 at g)
  Eigen::Vector2d waypoint = Eigen::Vector2d::Zero();  // where the path's first leg from p ends
  bool around = false;                                 // a disk is in the way
};

PathAround PathLength(const Eigen::Vector2d& p, const Eigen::Vector2d& g, const Disk& d);
PathAround PathLength(const Eigen::Vector2d& p, const Eigen::Vector2d& g,
                      const std::vector<Disk>& disks);

}  // namespace drhc
