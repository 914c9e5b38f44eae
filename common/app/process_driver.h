// The Asio driver of one core, the same for every process: an event loop,
// one UDP endpoint bound to the process's address from the scenario (signed
// when the scenario has a key), global time from clock_master, and the one
// wiring of processes: every datagram but the clock's reaches the core as an
// Arrival in global time, every envelope of a core's outbox goes to its
// party's address from the scenario at its send time. Nothing runs before
// the clock is synced (the world waits at rest; no global time, no stamps).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "common/link/envelope.h"
#include "common/net/synced_clock.h"
#include "common/testbed/settings.h"

namespace drhc {

class ProcessDriver {
 public:
  ProcessDriver(const TestbedConfig& cfg, const std::string& bind, std::uint16_t sender_id);
  ProcessDriver(const ProcessDriver&) = delete;
  ProcessDriver& operator=(const ProcessDriver&) = delete;

  // fn for every message that is not a clock reply, once synced.
  void Receive(std::function<void(const Arrival&)> fn);
  // Every envelope to its party (one due later by a timer); envelopes to a
  // party without an address in the scenario are dropped.
  void Send(Outbox box);
  // fn(global now, outbox) every period once synced; the outbox is sent.
  void Every(std::chrono::microseconds period, std::function<void(std::int64_t, Outbox*)> fn);
  // Runs until a signal, Stop() or duration_s of wall time (0: no limit).
  void Run(double duration_s) { loop.Run(duration_s); }

  net::EventLoop loop;
  net::UdpEndpoint ep;
  net::SyncedClock clock;

 private:
  std::map<Party, net::udp::endpoint> address_;
};

}  // namespace drhc
