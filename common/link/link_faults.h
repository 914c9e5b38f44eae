// The seeded fault layer of every link, socket-free: for each datagram a
// sender puts on the wire, whether it is lost (independently, in a
// Gilbert–Elliott burst, or in a blackout window), how much later it leaves
// (delay with jitter, and a held-back one arrives behind later ones:
// reordering), whether it is sent twice, and whether its bytes are
// corrupted. One implementation for both drivers: a process's endpoint
// (common/net/udp_endpoint.h) applies the outcome to the encoded bytes (a
// corrupted copy really has a byte flipped; the receiver's CRC or tag
// rejects it, a duplicate carries the same sequence number and the
// receiver's replay window rejects it), the lockstep link
// (seeded_network.h) to the envelope (a corrupted one is lost, as the CRC
// would have it).
//
// Links are told apart by what they carry (LinkKind). The scenario sets
// faults for `all` links or per kind (docs/scenarios.md, `link_faults:`);
// each sender draws from its own stream, seeded from the scenario's fault
// seed and its sender id, in the order it sends. Every datagram lost,
// corrupted, duplicated or reordered is logged (a process's LOG_link.csv,
// lockstep's link.csv), and every fate counted. No draw is made while no
// link has a fault, so a run without faults is unchanged.
// Times are global µs.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <ostream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "common/wire/messages.h"

namespace drhc {

enum class LinkKind { kPlans, kCommands, kMeasurements, kClock, kActuation, kOther };
inline constexpr int kLinkKinds = 6;
LinkKind KindOf(const wire::Payload& p);
std::string ToString(LinkKind k);  // "plans", "commands", ...

struct LinkFaultConfig {
  double loss = 0.0;  // independent, per datagram
  // Gilbert–Elliott bursts: per datagram the link goes bad with burst_enter
  // (from good) and good again with burst_exit (from bad); while bad a
  // datagram is lost with burst_loss.
  double burst_enter = 0.0, burst_exit = 1.0, burst_loss = 1.0;
  // Extra one-way delay, uniform in [delay_s, delay_s + jitter_s].
  double delay_s = 0.0, jitter_s = 0.0;
  // Held back by reorder_s more, so later datagrams overtake it.
  double reorder = 0.0, reorder_s = 0.02;
  double duplicate = 0.0;  // a second copy, with its own delay
  double corrupt = 0.0;    // per copy: one byte flipped
  std::vector<std::pair<double, double>> blackouts_s;  // [from, to) global s: all lost

  bool active() const;
};

struct LinkFaultSettings {
  std::array<LinkFaultConfig, kLinkKinds> links;  // by LinkKind
  std::uint64_t seed = 1;
  bool active() const;
};

// What becomes of one datagram: lost, or one or two copies, each with its
// extra delay (µs) and whether it is corrupted.
struct FaultOutcome {
  enum class Fate { kSent, kLost, kBurstLost, kBlackout };
  Fate fate = Fate::kSent;
  int copies = 1;
  std::array<std::int64_t, 2> extra_delay_us{0, 0};
  std::array<bool, 2> corrupt{false, false};
};

struct LinkFaultCounts {
  std::int64_t datagrams = 0, lost = 0, burst_lost = 0, blackout = 0, delayed = 0,
               reordered = 0, duplicated = 0, corrupted = 0;
  // Field by field: the counts of several senders summed.
  LinkFaultCounts& operator+=(const LinkFaultCounts& o) {
    datagrams += o.datagrams;
    lost += o.lost;
    burst_lost += o.burst_lost;
    blackout += o.blackout;
    delayed += o.delayed;
    reordered += o.reordered;
    duplicated += o.duplicated;
    corrupted += o.corrupted;
    return *this;
  }
  bool operator==(const LinkFaultCounts&) const = default;
};

class LinkFaultLayer {
 public:
  // from: the sender's name in the log; log: rows of kLinkLogHeader (the
  // caller writes the header once per file), or null.
  LinkFaultLayer(const LinkFaultSettings& s, std::uint16_t sender_id, std::string from,
                 std::ostream* log);

  // The fate of a datagram of this kind sent at now_us to `to` (for the log).
  FaultOutcome Decide(LinkKind kind, std::int64_t now_us, const std::string& to);
  // Flips one byte of a copy Decide marked corrupt (the drawn position).
  void Corrupt(std::vector<std::uint8_t>* bytes);

  const LinkFaultCounts& counts() const { return counts_; }
  bool active() const { return active_; }

 private:
  void Log(std::int64_t now_us, LinkKind kind, const std::string& to, const char* what,
           std::int64_t delay_us);

  LinkFaultSettings s_;
  bool active_;
  std::string from_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> u_{0.0, 1.0};
  std::array<bool, kLinkKinds> bad_{};  // Gilbert–Elliott state per link
  std::ostream* log_;
  LinkFaultCounts counts_;
};

inline constexpr const char* kLinkLogHeader = "t_us,from,link,to,what,extra_delay_us";

}  // namespace drhc
