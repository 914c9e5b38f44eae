// What every testbed process and every node has: an event loop, one UDP
// endpoint bound to its address from the scenario (signed when the scenario
// has a key), and global time from the clock master.
#pragma once

#include <cstdint>
#include <string>

#include "common/config/testbed_config.h"
#include "common/net/synced_clock.h"

namespace drhc {

// Sender ids of the testbed processes (nodes use their vehicle id).
inline constexpr std::uint16_t kPlantSimSender = 0xFF01;
inline constexpr std::uint16_t kVisionEmulatorSender = 0xFF02;
inline constexpr std::uint16_t kRadioBridgeSender = 0xFF03;

struct SyncedProcess {
  SyncedProcess(const TestbedConfig& cfg, const std::string& bind, std::uint16_t sender_id)
      : ep(loop.io(), EndpointFor(cfg, bind, sender_id)),
        clock(&loop, &ep, net::ParseEndpoint(cfg.clock_master_address)) {}

  net::EventLoop loop;
  net::UdpEndpoint ep;
  net::SyncedClock clock;

 private:
  static net::EndpointConfig EndpointFor(const TestbedConfig& cfg, const std::string& bind,
                                         std::uint16_t sender_id) {
    net::EndpointConfig ec;
    net::SetBind(&ec, bind);
    ec.sender_id = sender_id;
    ec.key = cfg.key;
    return ec;
  }
};

}  // namespace drhc
