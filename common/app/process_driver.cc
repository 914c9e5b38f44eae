#include "common/app/process_driver.h"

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
                             std::uint16_t sender_id)
    : ep(loop.io(), EndpointFor(cfg, bind, sender_id)),
      clock(&loop, &ep, net::ParseEndpoint(cfg.clock_master_address)) {
  address_[Party::Plant()] = net::ParseEndpoint(cfg.plant.address);
  address_[Party::Vision()] = net::ParseEndpoint(cfg.vision.address);
  address_[Party::Radio()] = net::ParseEndpoint(cfg.radio.address);
  for (const auto& [id, a] : cfg.vision.nodes) address_[Party::Node(id)] = net::ParseEndpoint(a);
}

void ProcessDriver::Receive(std::function<void(const Arrival&)> fn) {
  ep.Start([this, fn = std::move(fn)](const wire::Message& m, const net::udp::endpoint& from,
                                      std::int64_t rx) {
    if (clock.Handle(m, from, rx) != net::SyncReply::kNotAReply) return;
    const auto now = clock.ToGlobal(rx);
    if (!now) return;
    fn(Arrival{m.payload, m.header.send_time_us, *now, *now - rx,
               PartyOfSender(m.header.sender)});
  });
}

void ProcessDriver::Send(Outbox box) {
  const auto now = clock.GlobalNow();
  if (!now) return;
  for (Envelope& e : box) {
    const auto to = address_.find(e.to);
    if (to == address_.end()) continue;
    if (e.send_us <= *now) {
      ep.Send(e.payload, *now, to->second);
      continue;
    }
    // Later (the radio link's latency): stamped when it leaves.
    loop.After(std::chrono::microseconds(e.send_us - *now),
               [this, endpoint = to->second, payload = std::move(e.payload)] {
                 if (const auto sent = clock.GlobalNow()) ep.Send(payload, *sent, endpoint);
               });
  }
}

void ProcessDriver::Every(std::chrono::microseconds period,
                          std::function<void(std::int64_t, Outbox*)> fn) {
  loop.Every(period, [this, fn = std::move(fn)] {
    const auto now = clock.GlobalNow();
    if (!now) return;
    Outbox box;
    fn(*now, &box);
    if (!box.empty()) Send(std::move(box));
  });
}

}  // namespace drhc
