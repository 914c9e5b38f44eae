#include "common/net/peer_stats.h"

namespace drhc::net {

void PeerStatsTable::OnAccepted(const wire::Header& h, std::int64_t now_us) {
  PeerStats& p = table_[h.sender];
  ++p.received;
  p.last_receive_us = now_us;
  if (h.epoch != p.epoch) {  // first contact or a restart: start counting afresh
    p.epoch = h.epoch;
    p.highest_sequence = h.sequence;
    return;
  }
  if (h.sequence > p.highest_sequence) {
    p.lost += h.sequence - p.highest_sequence - 1;
    p.highest_sequence = h.sequence;
  } else {
    // Late, not a duplicate (the decoder rejects those): it was counted lost.
    ++p.reordered;
    if (p.lost > 0) --p.lost;
  }
}

void PeerStatsTable::OnRejected(std::uint16_t sender, wire::Reject reason) {
  ++table_[sender].rejected[static_cast<int>(reason)];
}

}  // namespace drhc::net
