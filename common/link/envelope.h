// The one wiring of every process, socket-free: who a message is for (a
// Party), when it leaves (global µs), what it carries (a wire payload). A core
// returns its messages in an Outbox; a driver routes them: the Asio driver
// (common/app/process_driver.h) to UDP endpoints from the scenario, the
// lockstep scheduler (common/app/lockstep_fleet.h) through the seeded link
// model (common/link/seeded_network.h). Both see the same envelopes in the
// same order, so a fault model added at the link sees the same traffic in
// both.
#pragma once

#include <optional>

#include <compare>
#include <cstdint>
#include <string>
#include <vector>

#include "common/wire/messages.h"

namespace drhc {

// A party on the wire: one of the testbed processes, a vehicle's node, or
// the viewer (which only listens: Truth, Measurements, StatePlans and
// NodeStatus reach it when the scenario gives it an address).
struct Party {
  enum class Kind : std::uint8_t { kPlant, kVision, kRadio, kNode, kViewer };
  Kind kind = Kind::kNode;
  int node = 0;  // the vehicle id, for kNode (0 otherwise)

  static constexpr Party Plant() { return {Kind::kPlant, 0}; }
  static constexpr Party Vision() { return {Kind::kVision, 0}; }
  static constexpr Party Radio() { return {Kind::kRadio, 0}; }
  static constexpr Party Node(int id) { return {Kind::kNode, id}; }
  static constexpr Party Viewer() { return {Kind::kViewer, 0}; }
  auto operator<=>(const Party&) const = default;
};
std::string ToString(const Party& p);  // "plant_sim", "node_3", "viewer", ...

// Sender ids on the wire: the testbed processes' own, and for a node its
// vehicle id (below 0xFF00; the loader rejects larger vehicle ids).
inline constexpr std::uint16_t kPlantSimSender = 0xFF01;
inline constexpr std::uint16_t kVisionEmulatorSender = 0xFF02;
inline constexpr std::uint16_t kRadioBridgeSender = 0xFF03;
inline constexpr std::uint16_t kViewerSender = 0xFF04;
inline constexpr std::uint16_t kFirstTestbedSender = 0xFF00;
// The party that sends with this id: none for clock_master (0xFFFF) and the
// other reserved ids.
std::optional<Party> PartyOfSender(std::uint16_t sender);
// The sender id a party sends with.
std::uint16_t SenderOf(const Party& p);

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
// synced is false when now_us is a holdover (a core on its own clock, see
// CoreTime, after its process lost sync).
struct Arrival {
  const wire::Payload& payload;
  std::int64_t sent_us = 0;
  std::int64_t now_us = 0;
  std::int64_t clock_offset_us = 0;
  // Who sent it: the datagram's sender id in a process (authenticated when
  // the run is signed), the sending party in lockstep; none if unknown.
  std::optional<Party> from = std::nullopt;
  bool synced = true;
  std::int64_t local_us() const { return now_us - clock_offset_us; }
};

// The time a core on its own clock (the plant, the radio) is driven at:
// global µs and the local monotonic µs it was read at. After its process
// lost sync, global_us carries on from local time with the last trusted
// offset and synced is false. In lockstep: one exact clock, always synced.
struct CoreTime {
  std::int64_t global_us = 0;
  std::int64_t local_us = 0;
  bool synced = true;
  static CoreTime Exact(std::int64_t t_us) { return {t_us, t_us, true}; }
};

}  // namespace drhc
