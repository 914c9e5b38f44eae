// Which TimeSyncReplies a client accepts: only the master's, each answering
// one of the client's own recent requests, once. A reply is matched by the
// t1 it echoes (the client's send time, local µs), so a forged or replayed
// reply, or one for a request long given up, never reaches the estimator;
// without this, a few forged replies could step the estimate (and the
// monotonic global clock would then hold still).
#pragma once

#include <array>
#include <cstdint>

namespace drhc {

// The t1 of the last kSize requests sent; a reply's t1 matches one of them
// at most once. 16 requests at the nodes' 10 Hz is 1.6 s, and 0.32 s at the
// 50 Hz of acquisition (synced_clock.h), far longer than any reply takes on
// a LAN or through the fault layer's jitter.
class OutstandingSyncRequests {
 public:
  static constexpr int kSize = 16;

  void Sent(std::int64_t t1_us) {
    sent_[next_] = t1_us;
    live_[next_] = true;
    next_ = (next_ + 1) % kSize;
  }
  // Whether t1_us is an outstanding request; it is not any more afterwards.
  bool Match(std::int64_t t1_us) {
    for (int i = 0; i < kSize; ++i) {
      if (live_[i] && sent_[i] == t1_us) {
        live_[i] = false;
        return true;
      }
    }
    return false;
  }

 private:
  std::array<std::int64_t, kSize> sent_{};
  std::array<bool, kSize> live_{};
  int next_ = 0;
};

}  // namespace drhc
