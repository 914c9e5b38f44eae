// The model kinds a scenario can name, and one table of their facts: the
// only place a model's name, sizes, sides, camera-visible pose rows and
// default state filter are written. Everything else asks Facts(kind).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace drhc {

enum class ModelKind { kWheeled, kHovercraft, kAngle, kMotor, kFan };

// How a node estimates its own state from the camera (common/node/
// state_estimate.h): each measurement as it is, a Kalman filter on the poses,
// or the same with an input disturbance estimated (offset-free).
enum class StateFilter { kNone, kKalman, kOffsetFree };

struct ModelFacts {
  ModelKind kind;
  const char* name;  // as in scenario files
  int nx, nu;        // state and input sizes
  // The two sides of a test stand (`side:` in a scenario): a rig motor's
  // left (Table 1) or right (Table 2) one, a bench fan's tail (Table 4) or
  // main (Table 5) one; empty for a vehicle. The first is the default.
  std::array<const char*, 2> sides;
  // The state rows the camera sees as x, y, θ (-1: not seen, reported 0).
  // A rig motor's cross bar angle φ is its θ; a bench fan is not seen.
  int pose_x, pose_y, pose_theta;
  // The state rows the reports track as the vehicle's "position" (-1: none,
  // reported 0): x and y for a vehicle, θ for the angle-only hovercraft, a
  // rig motor's φ, a bench fan's V̄.
  int track_x, track_y;
  // A test stand (rig motor, bench fan): one input, open loop only, run on
  // the angle-only node.
  bool test_stand;
  StateFilter default_filter;
};

const ModelFacts& Facts(ModelKind kind);
const char* ToString(ModelKind kind);
// The kind of a scenario name; nullopt for anything else.
std::optional<ModelKind> ModelKindNamed(std::string_view name);
// "wheeled | hovercraft | ..." for error messages.
std::string ModelKindNames();

}  // namespace drhc
