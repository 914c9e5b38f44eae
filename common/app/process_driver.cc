#include "common/app/process_driver.h"

#include <iostream>
#include <stdexcept>

#include "common/clock/time_grid.h"
#include "common/util/log_file.h"

namespace drhc {
namespace {

net::EndpointConfig EndpointFor(const TestbedConfig& cfg, const std::string& bind,
                                std::uint16_t sender_id) {
  net::EndpointConfig ec;
  net::SetBind(&ec, bind);
  ec.sender_id = sender_id;
  ec.key = cfg.key;
  return ec;
}

}  // namespace

ProcessDriver::ProcessDriver(const TestbedConfig& cfg, const std::string& bind,
                             std::uint16_t sender_id, WhenUnsynced when_unsynced,
                             const std::string& link_log)
    : ep(loop.io(), EndpointFor(cfg, bind, sender_id)),
      clock(&loop, &ep, net::ParseEndpoint(cfg.clock_master_address), 10.0, cfg.clock_master_sender),
      name_(PartyOfSender(sender_id) ? ToString(*PartyOfSender(sender_id))
                                     : "sender " + std::to_string(sender_id)),
      master_address_(cfg.clock_master_address),
      cfg_(cfg),
      when_unsynced_(when_unsynced),
      faults_(cfg.link_faults, sender_id, name_,
              cfg.link_faults.active() && !link_log.empty() ? &link_log_ : nullptr) {
  if (cfg.link_faults.active() && !link_log.empty()) {
    link_log_ = OpenLog(link_log);
    LogHeader(link_log_, kLinkLogHeader);
  }
  ep.SetFaults(&faults_);
  address_[Party::Plant()] = net::ParseEndpoint(cfg.plant.address);
  address_[Party::Vision()] = net::ParseEndpoint(cfg.vision.address);
  address_[Party::Radio()] = net::ParseEndpoint(cfg.radio.address);
  for (const auto& [id, a] : cfg.vision.nodes) address_[Party::Node(id)] = net::ParseEndpoint(a);
  if (cfg.viewer.on()) address_[Party::Viewer()] = net::ParseEndpoint(cfg.viewer.address);
}

void ProcessDriver::AlsoSpeakAs(const std::string& bind, std::uint16_t sender_id) {
  auto e = std::make_unique<net::UdpEndpoint>(loop.io(), EndpointFor(cfg_, bind, sender_id));
  e->SetFaults(&faults_);
  also_[sender_id] = std::move(e);
}

void ProcessDriver::Receive(std::function<void(const Arrival&)> fn) {
  const auto handler = [this, fn = std::move(fn)](const wire::Message& m,
                                                  const net::udp::endpoint& from, std::int64_t rx) {
    if (clock.Handle(m, from, rx) != net::SyncReply::kNotAReply) return;
    // rx is the kernel's arrival stamp (local µs), earlier than now by the
    // time the datagram waited for the loop (a solve, say). The core's time
    // is read now (it never runs backwards); the arrival is stamped that
    // wait earlier, in global time.
    const std::int64_t read_us = net::MonotonicNowUs();
    const auto now = TimeAt(read_us);
    if (!now) return;
    const std::int64_t offset_us = now->global_us - read_us;
    fn(Arrival{m.payload, m.header.send_time_us, rx + offset_us, offset_us,
               PartyOfSender(m.header.sender), now->synced});
  };
  ep.Start(handler);
  for (auto& [id, e] : also_) e->Start(handler);
}

net::UdpEndpoint& ProcessDriver::From(const wire::Payload& payload) {
  if (const auto* c = std::get_if<wire::Command>(&payload)) {
    if (const auto e = also_.find(c->vehicle); e != also_.end()) return *e->second;
  }
  return ep;
}

std::optional<CoreTime> ProcessDriver::TimeAt(std::int64_t local_us) {
  std::optional<CoreTime> t;
  if (const auto g = clock.ToGlobal(local_us)) {
    t = CoreTime{*g, local_us, true};
  } else if (when_unsynced_ == WhenUnsynced::kHoldover) {
    if (const auto h = clock.HoldoverToGlobal(local_us)) t = CoreTime{*h, local_us, false};
  }
  WatchSync(local_us);
  return t;
}

void ProcessDriver::WatchSync(std::int64_t local_us) {
  const SyncHealth& h = clock.health();
  if (h.synced && !printed_synced_) {
    std::cout << name_ << ": synced to clock_master (local t " << local_us * 1e-6 << " s)"
              << std::endl;
  }
  printed_synced_ = h.synced;
  if (h.losses == printed_losses_) return;
  printed_losses_ = h.losses;
  std::cerr << name_ << ": lost sync at local t " << local_us * 1e-6 << " s: " << h.last_loss
            << (when_unsynced_ == WhenUnsynced::kHoldover
                    ? "; running on with the last known offset"
                    : "; waiting")
            << std::endl;
}

int ProcessDriver::ExitCode() const {
  const SyncHealth& h = clock.health();
  if (!h.ever_synced) {
    std::cerr << name_ << ": never synced to clock_master at " << master_address_ << std::endl;
    return 3;
  }
  if (h.losses > 0 || h.master_stepped) {
    std::cerr << name_ << ": lost sync " << h.losses << " time(s), last: " << h.last_loss
              << std::endl;
    return 3;
  }
  return 0;
}

void ProcessDriver::Send(Outbox box) {
  const auto now = TimeAt(net::MonotonicNowUs());
  if (!now) return;
  for (Envelope& e : box) {
    const auto to = address_.find(e.to);
    if (to == address_.end()) continue;
    net::UdpEndpoint& from = From(e.payload);
    if (e.send_us <= now->global_us) {
      // Stamped as it leaves: each datagram's own read of the clock, so the
      // ones sent before it (and any preemption) are not in its delay.
      const auto sent = TimeAt(net::MonotonicNowUs());
      from.Send(e.payload, sent ? sent->global_us : now->global_us, to->second);
      continue;
    }
    // Later (the radio link's latency): stamped when it leaves.
    loop.After(std::chrono::microseconds(e.send_us - now->global_us),
               [this, &from, endpoint = to->second, payload = std::move(e.payload)] {
                 if (const auto sent = TimeAt(net::MonotonicNowUs())) {
                   from.Send(payload, sent->global_us, endpoint);
                 }
               });
  }
}

void ProcessDriver::Every(std::chrono::microseconds period,
                          std::function<void(std::int64_t, Outbox*)> fn) {
  EveryWithTime(period, [fn = std::move(fn)](const CoreTime& t, Outbox* out) {
    fn(t.global_us, out);
  });
}

void ProcessDriver::EveryWithTime(std::chrono::microseconds period,
                                  std::function<void(const CoreTime&, Outbox*)> fn) {
  loop.Every(period, [this, fn = std::move(fn)] {
    if (const auto now = TimeAt(net::MonotonicNowUs())) RunAndSend(fn, *now);
  });
}

void ProcessDriver::RunAndSend(const std::function<void(const CoreTime&, Outbox*)>& fn,
                               const CoreTime& now) {
  Outbox box;
  fn(now, &box);
  if (!box.empty()) Send(std::move(box));
}

void ProcessDriver::OnGlobalGrid(std::int64_t period_us, std::int64_t phase_us,
                                 std::function<void(const CoreTime&, Outbox*)> fn) {
  grid_.push_back({period_us, phase_us, std::move(fn), boost::asio::steady_timer(loop.io())});
  OnGrid(&grid_.back());
}

void ProcessDriver::OnGrid(GridTask* g) {
  std::int64_t wait_us = g->period_us;
  if (const auto now = TimeAt(net::MonotonicNowUs())) {
    const std::int64_t rel = now->global_us - g->phase_us;
    // The next grid point: after the nearest one when this call is for a
    // grid point (a timer may fire a little early or late); after now on
    // the first call, which only reaches the grid.
    std::int64_t next = FloorDiv(rel, g->period_us) + 1;
    if (g->on_grid) {
      RunAndSend(g->fn, *now);
      next = FloorDiv(rel + g->period_us / 2, g->period_us) + 1;
    }
    g->on_grid = true;
    wait_us = std::max<std::int64_t>(0, next * g->period_us + g->phase_us - now->global_us);
  } else {
    g->on_grid = false;
  }
  g->timer.expires_after(std::chrono::microseconds(wait_us));
  g->timer.async_wait([this, g](const boost::system::error_code& ec) {
    if (!ec) OnGrid(g);
  });
}

}  // namespace drhc
