// Global time inside a process: sends sync requests to clock_master at a
// fixed rate on the process's endpoint, feeds the replies to GlobalTime
// (common/clock/global_time.h: never backwards, lost for good when the
// master's time steps, a holdover for the plant). A reply counts only if it
// comes from the master's address with the master's sender id and answers an
// outstanding request (sync_requests.h).
#pragma once

#include <optional>

#include "common/clock/global_time.h"
#include "common/clock/sync_requests.h"
#include "common/net/event_loop.h"
#include "common/net/udp_endpoint.h"

namespace drhc::net {

// What Handle made of a datagram.
enum class SyncReply { kNotAReply, kAccepted, kRejected };

class SyncedClock {
 public:
  SyncedClock(EventLoop* loop, UdpEndpoint* ep, udp::endpoint master, double rate_hz = 10.0)
      : ep_(ep), master_(master) {
    loop->Every(std::chrono::microseconds(static_cast<std::int64_t>(1e6 / rate_hz)), [this] {
      const std::int64_t now = MonotonicNowUs();
      requests_.Sent(now);
      ep_->Send(wire::TimeSyncRequest{now}, GlobalNow().value_or(0), master_);
    });
  }
  // Consumes TimeSyncReplies (from is the datagram's source). One from
  // anyone but the master, or answering no outstanding request, is dropped
  // and counted.
  SyncReply Handle(const wire::Message& m, const udp::endpoint& from,
                   std::int64_t receive_local_us) {
    const auto* r = std::get_if<wire::TimeSyncReply>(&m.payload);
    if (r == nullptr) return SyncReply::kNotAReply;
    if (from != master_ || m.header.sender != wire::kClockMasterSender ||
        !requests_.Match(r->t1_us)) {
      ++rejected_replies_;
      return SyncReply::kRejected;
    }
    time_.AddSample({r->t1_us, r->t2_us, r->t3_us, receive_local_us});
    return SyncReply::kAccepted;
  }
  std::int64_t rejected_replies() const { return rejected_replies_; }
  // Global µs for a local µs; nullopt unless synced (GlobalTime::Synced).
  std::optional<std::int64_t> ToGlobal(std::int64_t local_us) { return time_.Synced(local_us); }
  std::optional<std::int64_t> GlobalNow() { return ToGlobal(MonotonicNowUs()); }
  // Synced time, or the last known offset after a loss (GlobalTime::Holdover).
  std::optional<std::int64_t> HoldoverToGlobal(std::int64_t local_us) {
    return time_.Holdover(local_us);
  }
  const ClockEstimator& estimator() const { return time_.estimator(); }
  const SyncHealth& health() const { return time_.health(); }

 private:
  UdpEndpoint* ep_;
  udp::endpoint master_;
  GlobalTime time_;
  OutstandingSyncRequests requests_;
  std::int64_t rejected_replies_ = 0;
};

}  // namespace drhc::net
