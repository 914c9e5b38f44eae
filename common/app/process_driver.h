// The Asio driver of one core, the same for every process: an event loop,
// one UDP endpoint bound to the process's address from the scenario (signed
// when the scenario has a key), global time from clock_master, and the one
// wiring of processes: every datagram but the clock's reaches the core as an
// Arrival in global time, every envelope of a core's outbox goes to its
// party's address from the scenario at its send time. Nothing runs before
// the clock is synced (the world waits at rest; no global time, no stamps).
//
// After a loss of sync (common/clock/global_time.h) a kWait core gets
// nothing until sync returns (a node stops; the radio's timeout then puts
// its vehicle to neutral), while a kHoldover core runs on at global time
// carried from its last trusted offset, told it is unsynced (CoreTime): the
// plant's physics never stop because a time server died. Every change of
// sync is printed as it happens; ExitCode() is non-zero if the process ever
// lost sync or never had it.
//
// Every datagram the endpoint sends passes through the scenario's seeded
// fault layer (common/link/link_faults.h), logged to link_log when given.
#pragma once

#include <chrono>
#include <cstdint>
#include <fstream>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "common/link/envelope.h"
#include "common/net/synced_clock.h"
#include "common/testbed/settings.h"

namespace drhc {

// What a core's time does once its process has lost sync.
enum class WhenUnsynced { kWait, kHoldover };

class ProcessDriver {
 public:
  // link_log: where the fault layer logs what it did to datagrams (written
  // only when the scenario has link faults); empty: nowhere.
  ProcessDriver(const TestbedConfig& cfg, const std::string& bind, std::uint16_t sender_id,
                WhenUnsynced when_unsynced = WhenUnsynced::kWait,
                const std::string& link_log = "");
  ProcessDriver(const ProcessDriver&) = delete;
  ProcessDriver& operator=(const ProcessDriver&) = delete;

  // A second address this process also speaks from, as sender_id: the
  // centralized controller is every vehicle's node at once, so each
  // vehicle's frames reach it at that vehicle's node address and each
  // vehicle's Command leaves from there (the radio takes vehicle v's
  // Commands only from node v). Call before Receive.
  void AlsoSpeakAs(const std::string& bind, std::uint16_t sender_id);
  // fn for every message that is not a clock reply, once synced (on the
  // main endpoint and every AlsoSpeakAs one).
  void Receive(std::function<void(const Arrival&)> fn);
  // Every envelope to its party (one due later by a timer); envelopes to a
  // party without an address in the scenario are dropped.
  void Send(Outbox box);
  // fn(global now, outbox) every period once synced; the outbox is sent.
  void Every(std::chrono::microseconds period, std::function<void(std::int64_t, Outbox*)> fn);
  // The same with the core's whole time (synced or holdover, and local).
  void EveryWithTime(std::chrono::microseconds period,
                     std::function<void(const CoreTime&, Outbox*)> fn);
  // fn(core time, outbox) at the global times k·period_us + phase_us, each
  // on a timer set from the global time of the last (so no drift gathers,
  // and the grid is the one lockstep runs on); a period at a time until the
  // process has a global time.
  void OnGlobalGrid(std::int64_t period_us, std::int64_t phase_us,
                    std::function<void(const CoreTime&, Outbox*)> fn);
  // The core's time at local µs: nullopt when it has none (before the first
  // sync; unsynced, for a kWait core).
  std::optional<CoreTime> TimeAt(std::int64_t local_us);
  // 0, or 3 (printed with the reason) if sync was ever lost or never came.
  int ExitCode() const;
  const LinkFaultLayer& faults() const { return faults_; }
  // Runs until a signal, Stop() or duration_s of wall time (0: no limit).
  void Run(double duration_s) { loop.Run(duration_s); }

  net::EventLoop loop;
  net::UdpEndpoint ep;
  net::SyncedClock clock;

 private:
  void WatchSync(std::int64_t local_us);
  struct GridTask {
    std::int64_t period_us, phase_us;
    std::function<void(const CoreTime&, Outbox*)> fn;
    boost::asio::steady_timer timer;
    bool on_grid = false;  // the first wait only reaches the grid
  };
  void OnGrid(GridTask* g);
  // fn(now, outbox), and the outbox sent.
  void RunAndSend(const std::function<void(const CoreTime&, Outbox*)>& fn, const CoreTime& now);
  // The endpoint a payload leaves from: a Command for vehicle v from node
  // v's (AlsoSpeakAs), everything else from ep.
  net::UdpEndpoint& From(const wire::Payload& payload);

  std::map<Party, net::udp::endpoint> address_;
  std::string name_, master_address_;
  TestbedConfig cfg_;  // for AlsoSpeakAs's endpoints (the key)
  std::map<std::uint16_t, std::unique_ptr<net::UdpEndpoint>> also_;  // by sender id
  WhenUnsynced when_unsynced_;
  std::ofstream link_log_;  // before faults_, which writes to it
  LinkFaultLayer faults_;
  std::list<GridTask> grid_;
  bool printed_synced_ = false;
  int printed_losses_ = 0;
};

}  // namespace drhc
