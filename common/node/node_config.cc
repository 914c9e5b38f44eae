#include "common/node/node_config.h"

namespace drhc {

const char* ToString(Actuation a) { return a == Actuation::kOnTheFly ? "on_the_fly" : "retarded"; }

const char* ToString(NeighbourPrediction p) {
  switch (p) {
    case NeighbourPrediction::kSharedPlan:
      return "shared_plan";
    case NeighbourPrediction::kConstantVelocity:
      return "constant_velocity";
    case NeighbourPrediction::kSigmaShift:
      return "sigma_shift";
  }
  return "?";
}

const char* ToString(Role r) {
  switch (r) {
    case Role::kLeader:
      return "leader";
    case Role::kFollower:
      return "follower";
    case Role::kOpenLoop:
      break;
  }
  return "open_loop";
}

}  // namespace drhc
