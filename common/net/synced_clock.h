// Global time inside a process: sends sync requests to the time source
// (clock_master, or the leader's node with `clock: leader`) at a fixed rate
// on the process's endpoint, feeds the replies to GlobalTime
// (common/clock/global_time.h: never backwards, lost for good when the
// master's time steps, a holdover for the plant). A reply counts only if it
// comes from the master's address with the master's sender id and answers an
// outstanding request (sync_requests.h).
//
// ServeTime makes this process the time source itself (the thesis's leader
// clock, Fig.103): global time is its own monotonic clock plus an offset, it
// sends no requests, and it answers every TimeSyncRequest that reaches its
// endpoint (T2: the request's kernel arrival, T3: when the reply leaves).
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
  SyncedClock(EventLoop* loop, UdpEndpoint* ep, udp::endpoint master, double rate_hz = 10.0,
              std::uint16_t master_sender = wire::kClockMasterSender)
      : ep_(ep), master_(master), master_sender_(master_sender) {
    // Until synced, requests go out kAcquireFactor times faster: the
    // estimate needs a few low-delay exchanges near its present, and over a
    // jittery link those are rare (requests jittered by 0-30 ms, 20 % loss:
    // first sync by 3.8 s in ten seeds instead of 8.6 s at 10 Hz,
    // ClockTest.TheBoundHoldsWhenOnlyTheRequestsAreDelayed).
    const auto period = std::chrono::microseconds(
        static_cast<std::int64_t>(1e6 / (rate_hz * kAcquireFactor)));
    loop->Every(period, [this] {
      if (serve_offset_us_) return;  // the source asks nobody
      if (time_.health().synced && ++ticks_ % kAcquireFactor != 0) return;
      const std::int64_t now = MonotonicNowUs();
      requests_.Sent(now);
      ep_->Send(wire::TimeSyncRequest{now}, GlobalNow().value_or(0), master_);
    });
  }
  // From now on this process is the time source: global = local + offset_us.
  void ServeTime(std::int64_t offset_us) {
    serve_offset_us_ = offset_us;
    source_health_.ever_synced = source_health_.synced = true;
  }
  std::int64_t answered() const { return answered_; }
  // Consumes TimeSyncReplies (from is the datagram's source). One from
  // anyone but the master, or answering no outstanding request, is dropped
  // and counted.
  SyncReply Handle(const wire::Message& m, const udp::endpoint& from,
                   std::int64_t receive_local_us) {
    if (serve_offset_us_) {
      if (const auto* q = std::get_if<wire::TimeSyncRequest>(&m.payload)) {
        const std::int64_t t2 = receive_local_us + *serve_offset_us_;
        const std::int64_t t3 = MonotonicNowUs() + *serve_offset_us_;
        ep_->Send(wire::TimeSyncReply{q->t1_us, t2, t3}, t3, from, m.header.sender);
        ++answered_;
        return SyncReply::kAccepted;
      }
    }
    const auto* r = std::get_if<wire::TimeSyncReply>(&m.payload);
    if (r == nullptr) return SyncReply::kNotAReply;
    if (serve_offset_us_ || from != master_ || m.header.sender != master_sender_ ||
        !requests_.Match(r->t1_us)) {
      ++rejected_replies_;
      return SyncReply::kRejected;
    }
    time_.AddSample({r->t1_us, r->t2_us, r->t3_us, receive_local_us});
    return SyncReply::kAccepted;
  }
  std::int64_t rejected_replies() const { return rejected_replies_; }
  // Global µs for a local µs; nullopt unless synced (GlobalTime::Synced).
  std::optional<std::int64_t> ToGlobal(std::int64_t local_us) {
    if (serve_offset_us_) return local_us + *serve_offset_us_;
    return time_.Synced(local_us);
  }
  std::optional<std::int64_t> GlobalNow() { return ToGlobal(MonotonicNowUs()); }
  // Synced time, or the last known offset after a loss (GlobalTime::Holdover).
  std::optional<std::int64_t> HoldoverToGlobal(std::int64_t local_us) {
    if (serve_offset_us_) return local_us + *serve_offset_us_;
    return time_.Holdover(local_us);
  }
  const ClockEstimator& estimator() const { return time_.estimator(); }
  const SyncHealth& health() const { return serve_offset_us_ ? source_health_ : time_.health(); }
  // The bound on |estimate − master| at local_us (µs): 0 for the source.
  double ErrorBoundUs(std::int64_t local_us) const {
    return serve_offset_us_ ? 0.0 : time_.estimator().ErrorBound(local_us);
  }

 private:
  UdpEndpoint* ep_;
  udp::endpoint master_;
  std::uint16_t master_sender_;
  std::optional<std::int64_t> serve_offset_us_;  // set: this process is the time source
  SyncHealth source_health_;                      // the source's: always synced
  std::int64_t answered_ = 0;
  static constexpr int kAcquireFactor = 5;
  int ticks_ = 0;
  GlobalTime time_;
  OutstandingSyncRequests requests_;
  std::int64_t rejected_replies_ = 0;
};

}  // namespace drhc::net
