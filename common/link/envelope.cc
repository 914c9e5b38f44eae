#include "common/link/envelope.h"

namespace drhc {

std::string ToString(const Party& p) {
  switch (p.kind) {
    case Party::Kind::kPlant:
      return "plant_sim";
    case Party::Kind::kVision:
      return "vision_emulator";
    case Party::Kind::kRadio:
      return "radio_bridge";
    case Party::Kind::kNode:
      break;
  }
  return "node_" + std::to_string(p.node);
}

}  // namespace drhc
