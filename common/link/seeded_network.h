// The link model of a lockstep run: every datagram gets a seeded uniform
// one-way delay in [min, max], and datagrams between the same two parties are
// never reordered by it (loopback UDP does not reorder). Then the scenario's
// seeded fault layer (link_faults.h), one per sending party as in the
// processes: loss, extra delay and reordering, duplicates; a corrupted copy
// is lost (the receiver's CRC would reject it). Every envelope of every core
// passes through Send, in the order the cores emitted them.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <queue>
#include <random>
#include <utility>
#include <vector>

#include "common/link/envelope.h"
#include "common/link/link_faults.h"

namespace drhc {

// A datagram in flight.
struct Datagram {
  Party from, to;
  std::int64_t sent_us = 0;  // the sender's stamp (global µs)
  std::int64_t at_us = 0;    // when it arrives
  std::uint64_t order = 0;   // ties keep send order
  wire::Payload payload;
  bool operator>(const Datagram& o) const {
    return at_us != o.at_us ? at_us > o.at_us : order > o.order;
  }
};

class SeededNetwork {
 public:
  // faults: the scenario's link faults (none by default); log: their rows
  // (kLinkLogHeader, written by the caller), or null.
  SeededNetwork(double delay_min_s, double delay_max_s, std::uint64_t seed,
                LinkFaultSettings faults = {}, std::ostream* log = nullptr)
      : rng_(seed), delay_s_(delay_min_s, delay_max_s), faults_(std::move(faults)), log_(log) {}

  // Puts e (from `from`) on the wire.
  void Send(const Party& from, Envelope e) {
    const std::int64_t delay = std::llround(delay_s_(rng_) * 1e6);
    // The latest arrival between these two parties so far; none yet, no
    // floor (a run starts at negative global time, before its first step).
    std::int64_t& last =
        last_.try_emplace({from, e.to}, std::numeric_limits<std::int64_t>::min()).first->second;
    const std::int64_t at_us = std::max(e.send_us + delay, last);
    last = at_us;
    if (!faults_.active()) {
      queue_.push({from, e.to, e.send_us, at_us, order_++, std::move(e.payload)});
      return;
    }
    auto layer = layers_.find(from);
    if (layer == layers_.end()) {
      layer = layers_.try_emplace(from, faults_, SenderOf(from), ToString(from), log_).first;
    }
    const FaultOutcome f = layer->second.Decide(KindOf(e.payload), e.send_us, ToString(e.to));
    if (f.fate != FaultOutcome::Fate::kSent) return;
    for (int k = 0; k < f.copies; ++k) {
      if (f.corrupt[k]) continue;  // the receiver's CRC drops it
      queue_.push({from, e.to, e.send_us, at_us + f.extra_delay_us[k], order_++, e.payload});
    }
  }
  // What the fault layer did, summed over every sender.
  LinkFaultCounts fault_counts() const {
    LinkFaultCounts sum;
    for (const auto& [party, l] : layers_) sum += l.counts();
    return sum;
  }
  bool faults_active() const { return faults_.active(); }
  // The next datagram due by t_us, if any.
  std::optional<Datagram> Due(std::int64_t t_us) {
    if (queue_.empty() || queue_.top().at_us > t_us) return std::nullopt;
    Datagram d = queue_.top();
    queue_.pop();
    return d;
  }

 private:
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> delay_s_;
  std::map<std::pair<Party, Party>, std::int64_t> last_;
  std::priority_queue<Datagram, std::vector<Datagram>, std::greater<>> queue_;
  std::uint64_t order_ = 0;
  LinkFaultSettings faults_;
  std::ostream* log_;
  std::map<Party, LinkFaultLayer> layers_;
};

}  // namespace drhc
