// The one wiring of every process, socket-free: who a message is for (a
// Party), when it leaves (global µs), what it carries (a wire payload). A core
// returns its messages in an Outbox; a driver routes them: the Asio driver
// (common/app/process_driver.h) to UDP endpoints from the scenario, the
// lockstep scheduler (common/app/lockstep_fleet.h) through the seeded link
// model (common/link/seeded_network.h). Both see the same envelopes in the
// same order, so a fault model added at the link sees the same traffic in
// both.
#pragma once

#include <compare>
#include <cstdint>
#include <string>
#include <vector>

#include "common/wire/messages.h"

namespace drhc {

// A party on the wire: one of the testbed processes, or a vehicle's node.
struct Party {
  enum class Kind : std::uint8_t { kPlant, kVision, kRadio, kNode };
  Kind kind = Kind::kNode;
  int node = 0;  // the vehicle id, for kNode (0 otherwise)

  static constexpr Party Plant() { return {Kind::kPlant, 0}; }
  static constexpr Party Vision() { return {Kind::kVision, 0}; }
  static constexpr Party Radio() { return {Kind::kRadio, 0}; }
  static constexpr Party Node(int id) { return {Kind::kNode, id}; }
  auto operator<=>(const Party&) const = default;
};
std::string ToString(const Party& p);  // "plant_sim", "node_3", ...

// One message to send. send_us is when it leaves, in global µs: now for most,
// later for a frame that crosses the radio link's latency first.
struct Envelope {
  Party to;
  std::int64_t send_us = 0;
  wire::Payload payload;
};
using Outbox = std::vector<Envelope>;

// One message as it reaches a core: its payload, the sender's stamp and the
// arrival (both global µs), and the receiver's clock offset (global − local,
// µs; 0 in lockstep, where there is one exact clock) at the arrival.
struct Arrival {
  const wire::Payload& payload;
  std::int64_t sent_us = 0;
  std::int64_t now_us = 0;
  std::int64_t clock_offset_us = 0;
};

}  // namespace drhc
