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
    case Party::Kind::kViewer:
      return "viewer";
    case Party::Kind::kNode:
      break;
  }
  return "node_" + std::to_string(p.node);
}

std::uint16_t SenderOf(const Party& p) {
  switch (p.kind) {
    case Party::Kind::kPlant:
      return kPlantSimSender;
    case Party::Kind::kVision:
      return kVisionEmulatorSender;
    case Party::Kind::kRadio:
      return kRadioBridgeSender;
    case Party::Kind::kViewer:
      return kViewerSender;
    case Party::Kind::kNode:
      break;
  }
  return static_cast<std::uint16_t>(p.node);
}

std::optional<Party> PartyOfSender(std::uint16_t sender) {
  switch (sender) {
    case kPlantSimSender:
      return Party::Plant();
    case kVisionEmulatorSender:
      return Party::Vision();
    case kRadioBridgeSender:
      return Party::Radio();
    case kViewerSender:
      return Party::Viewer();
    default:
      break;
  }
  if (sender >= kFirstTestbedSender) return std::nullopt;
  return Party::Node(sender);
}

}  // namespace drhc
