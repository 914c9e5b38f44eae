// A UDP socket over Boost.Asio that speaks the wire protocol: asynchronous
// receive into a buffer one byte larger than the largest valid datagram (a
// full buffer, or MSG_TRUNC, means the kernel truncated it), decode,
// per-peer statistics, send to one or many peers. The receive buffer size is
// configurable; the kernel drops silently when it overflows.
//
// Every datagram's receive time is the kernel's (SO_TIMESTAMPNS: when the
// packet reached the socket), in the local monotonic clock, not the time the
// process got round to reading it: a node busy in a solve, or a master
// waking from idle, no longer adds its own latency to one-way delays and
// clock exchanges. Where the kernel gives no stamp the read time is used
// (kernel_stamps() says which, and unstamped() how many datagrams lacked
// one: every process's summary has both).
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <utility>  // Boost 1.74's Asio uses std::exchange without including <utility>
#include <vector>

#include <boost/asio.hpp>

#include "common/link/link_faults.h"
#include "common/net/peer_stats.h"
#include "common/wire/codec.h"

namespace drhc::net {

using boost::asio::ip::udp;

struct EndpointConfig {
  std::string bind_address = "127.0.0.1";
  std::uint16_t port = 0;  // 0: any free port
  int receive_buffer_bytes = 1 << 20;
  std::uint16_t sender_id = 0;
  std::optional<wire::Key> key;
  std::vector<std::uint16_t> known_senders;
};

// Local monotonic time in µs (CLOCK_MONOTONIC): the local clock of every process.
inline std::int64_t MonotonicNowUs() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

class UdpEndpoint {
 public:
  using Handler = std::function<void(const wire::Message&, const udp::endpoint& from,
                                     std::int64_t receive_local_us)>;

  UdpEndpoint(boost::asio::io_context& io, EndpointConfig cfg);
  std::uint16_t local_port() const { return socket_.local_endpoint().port(); }

  // Encodes with this endpoint's sender id, sequence and key, and sends.
  void Send(const wire::Payload& payload, std::int64_t send_time_us, const udp::endpoint& to,
            std::uint16_t peer_id = 0);
  void SendToAll(const wire::Payload& payload, std::int64_t send_time_us,
                 const std::vector<udp::endpoint>& to);
  // Starts the receive loop; handler runs on the io_context for every
  // accepted message.
  void Start(Handler handler);
  // Every datagram sent from now on passes through the seeded fault layer
  // (common/link/link_faults.h): lost, delayed (a timer), duplicated or
  // corrupted as it decides. Not owned; null: none.
  void SetFaults(LinkFaultLayer* faults) { faults_ = faults; }

  const PeerStatsTable& stats() const { return stats_; }
  const wire::DecodeStats& decode_stats() const { return decoder_.stats(); }
  // Whether the kernel stamps arrivals (SO_TIMESTAMPNS took), and how many
  // datagrams came without a stamp (read time used).
  bool kernel_stamps() const { return kernel_stamps_; }
  std::uint64_t unstamped() const { return unstamped_; }

 private:
  void Receive();
  // Reads every datagram waiting (non-blocking), each with its arrival time.
  void Drain();
  void OnDatagram(std::size_t n, bool truncated, std::int64_t rx_local_us);
  bool Transmit(const std::vector<std::uint8_t>& bytes, const udp::endpoint& to);
  // Through the fault layer, if any, then Transmit.
  bool Emit(const wire::Payload& payload, const std::vector<std::uint8_t>& bytes,
            std::int64_t send_time_us, const udp::endpoint& to);

  udp::socket socket_;
  wire::Encoder encoder_;
  wire::Decoder decoder_;
  PeerStatsTable stats_;
  Handler handler_;
  std::vector<std::uint8_t> buffer_;
  udp::endpoint from_;
  LinkFaultLayer* faults_ = nullptr;
  bool kernel_stamps_ = false;
  std::uint64_t unstamped_ = 0;
};

// Resolves "host:port" (numeric IPv4). Throws std::invalid_argument naming it.
udp::endpoint ParseEndpoint(const std::string& host_port);
// Sets cfg's bind address and port from "host:port".
inline void SetBind(EndpointConfig* cfg, const udp::endpoint& e) {
  cfg->bind_address = e.address().to_string();
  cfg->port = e.port();
}
inline void SetBind(EndpointConfig* cfg, const std::string& host_port) {
  SetBind(cfg, ParseEndpoint(host_port));
}

}  // namespace drhc::net
