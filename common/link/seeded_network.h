// The link model of a lockstep run: every datagram gets a seeded uniform
// one-way delay in [min, max], and datagrams between the same two parties are
// never reordered (loopback UDP does not reorder). This is the seam where a
// seeded fault model (loss, duplication, blackouts) sits: every envelope of
// every core passes through Send, in the order the cores emitted them.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <queue>
#include <random>
#include <utility>
#include <vector>

#include "common/link/envelope.h"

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
  SeededNetwork(double delay_min_s, double delay_max_s, std::uint64_t seed)
      : rng_(seed), delay_s_(delay_min_s, delay_max_s) {}

  // Puts e (from `from`) on the wire.
  void Send(const Party& from, Envelope e) {
    const std::int64_t delay = std::llround(delay_s_(rng_) * 1e6);
    std::int64_t& last = last_[{from, e.to}];
    Datagram d{from, e.to, e.send_us, std::max(e.send_us + delay, last), order_++,
               std::move(e.payload)};
    last = d.at_us;
    queue_.push(std::move(d));
  }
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
};

}  // namespace drhc
