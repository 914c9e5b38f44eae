// Per-peer link statistics from the sequence numbers of accepted datagrams
// and the decoder's rejections (socket-free, so it is testable on its own).
#pragma once

#include <array>
#include <cstdint>
#include <map>

#include "common/wire/codec.h"

namespace drhc::net {

struct PeerStats {
  std::uint64_t sent = 0;
  std::uint64_t received = 0;  // accepted
  std::array<std::uint64_t, wire::kRejectReasons> rejected{};
  std::uint64_t lost = 0;             // sequence numbers skipped and not seen since
  std::uint64_t reordered = 0;        // arrived after a later one
  std::int64_t last_receive_us = -1;  // local clock
  std::uint64_t epoch = 0;
  std::uint64_t highest_sequence = 0;
  std::uint64_t duplicates() const { return rejected[static_cast<int>(wire::Reject::kReplay)]; }
  // Age of the last accepted datagram at local time now_us (-1: never).
  std::int64_t age_us(std::int64_t now_us) const {
    return last_receive_us < 0 ? -1 : now_us - last_receive_us;
  }
};

class PeerStatsTable {
 public:
  // An accepted datagram from sender (its header), received at local time now_us.
  void OnAccepted(const wire::Header& h, std::int64_t now_us);
  // A rejected one; sender is known only when the header was readable.
  void OnRejected(std::uint16_t sender, wire::Reject reason);
  void OnSent(std::uint16_t peer) { ++table_[peer].sent; }
  const std::map<std::uint16_t, PeerStats>& peers() const { return table_; }

 private:
  std::map<std::uint16_t, PeerStats> table_;
};

}  // namespace drhc::net
