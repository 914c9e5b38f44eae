#include "common/link/link_faults.h"

#include <algorithm>
#include <cmath>
#include <variant>

namespace drhc {

LinkKind KindOf(const wire::Payload& p) {
  if (std::holds_alternative<wire::StatePlan>(p)) return LinkKind::kPlans;
  if (std::holds_alternative<wire::Command>(p)) return LinkKind::kCommands;
  if (std::holds_alternative<wire::Measurement>(p) || std::holds_alternative<wire::Truth>(p)) {
    return LinkKind::kMeasurements;
  }
  if (std::holds_alternative<wire::TimeSyncRequest>(p) ||
      std::holds_alternative<wire::TimeSyncReply>(p) ||
      std::holds_alternative<wire::TimeBeacon>(p)) {
    return LinkKind::kClock;
  }
  if (std::holds_alternative<wire::Actuation>(p)) return LinkKind::kActuation;
  return LinkKind::kOther;
}

std::string ToString(LinkKind k) {
  switch (k) {
    case LinkKind::kPlans:
      return "plans";
    case LinkKind::kCommands:
      return "commands";
    case LinkKind::kMeasurements:
      return "measurements";
    case LinkKind::kClock:
      return "clock";
    case LinkKind::kActuation:
      return "actuation";
    case LinkKind::kOther:
      return "other";
  }
  return "?";
}

bool LinkFaultConfig::active() const {
  return loss > 0 || burst_enter > 0 || delay_s > 0 || jitter_s > 0 || reorder > 0 ||
         duplicate > 0 || corrupt > 0 || !blackouts_s.empty();
}

bool LinkFaultSettings::active() const {
  for (const LinkFaultConfig& l : links) {
    if (l.active()) return true;
  }
  return false;
}

namespace {

// SplitMix64: one well-mixed stream seed per sender from the run's seed.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

LinkFaultLayer::LinkFaultLayer(const LinkFaultSettings& s, std::uint16_t sender_id,
                               std::string from, std::ostream* log)
    : s_(s),
      active_(s.active()),
      from_(std::move(from)),
      rng_(Mix(s.seed * 65537 + sender_id)),
      log_(log) {}

FaultOutcome LinkFaultLayer::Decide(LinkKind kind, std::int64_t now_us, const std::string& to) {
  FaultOutcome out;
  ++counts_.datagrams;
  if (!active_) return out;
  const LinkFaultConfig& c = s_.links[static_cast<int>(kind)];
  if (!c.active()) return out;
  const double t_s = now_us * 1e-6;
  // Every draw is made whatever the outcome, so one datagram's fate does not
  // shift the next one's draws.
  bool& bad = bad_[static_cast<int>(kind)];
  bad = bad ? u_(rng_) >= c.burst_exit : u_(rng_) < c.burst_enter;
  const bool burst_lost = bad && u_(rng_) < c.burst_loss;
  const bool lost = u_(rng_) < c.loss;
  const bool duplicate = u_(rng_) < c.duplicate;
  std::array<bool, 2> held{};
  for (int k = 0; k < 2; ++k) {
    held[k] = u_(rng_) < c.reorder;
    out.extra_delay_us[k] = std::llround((c.delay_s + c.jitter_s * u_(rng_) +
                                          (held[k] ? c.reorder_s : 0.0)) * 1e6);
    out.corrupt[k] = u_(rng_) < c.corrupt;
  }
  for (const auto& [from, until] : c.blackouts_s) {
    if (t_s >= from && t_s < until) {
      out.fate = FaultOutcome::Fate::kBlackout;
      ++counts_.blackout;
      Log(now_us, kind, to, "blackout", 0);
      return out;
    }
  }
  if (burst_lost || lost) {
    out.fate = burst_lost ? FaultOutcome::Fate::kBurstLost : FaultOutcome::Fate::kLost;
    ++(burst_lost ? counts_.burst_lost : counts_.lost);
    Log(now_us, kind, to, burst_lost ? "burst_lost" : "lost", 0);
    return out;
  }
  out.copies = duplicate ? 2 : 1;
  if (duplicate) {
    ++counts_.duplicated;
    Log(now_us, kind, to, "duplicated", out.extra_delay_us[1]);
  }
  for (int k = 0; k < out.copies; ++k) {
    if (out.extra_delay_us[k] > 0) ++counts_.delayed;
    if (held[k]) {
      ++counts_.reordered;
      Log(now_us, kind, to, "reordered", out.extra_delay_us[k]);
    }
    if (out.corrupt[k]) {
      ++counts_.corrupted;
      Log(now_us, kind, to, "corrupted", out.extra_delay_us[k]);
    }
  }
  return out;
}

void LinkFaultLayer::Corrupt(std::vector<std::uint8_t>* bytes) {
  if (bytes->empty()) return;
  const auto at = static_cast<std::size_t>(u_(rng_) * static_cast<double>(bytes->size()));
  const auto bit = static_cast<int>(u_(rng_) * 8.0);
  (*bytes)[std::min(at, bytes->size() - 1)] ^= static_cast<std::uint8_t>(1u << std::min(bit, 7));
}

void LinkFaultLayer::Log(std::int64_t now_us, LinkKind kind, const std::string& to,
                         const char* what, std::int64_t delay_us) {
  if (log_) {
    *log_ << now_us << ',' << from_ << ',' << ToString(kind) << ',' << to << ',' << what << ','
          << delay_us << '\n';
  }
}

}  // namespace drhc
