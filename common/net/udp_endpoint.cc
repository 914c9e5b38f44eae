#include "common/net/udp_endpoint.h"

#include <sys/socket.h>
#include <netinet/in.h>
#include <time.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace drhc::net {

UdpEndpoint::UdpEndpoint(boost::asio::io_context& io, EndpointConfig cfg)
    : socket_(io),
      encoder_(cfg.sender_id,
               static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                              std::chrono::system_clock::now().time_since_epoch())
                                              .count()),
               cfg.key),
      decoder_(wire::DecoderConfig{cfg.key, cfg.known_senders}),
      buffer_(wire::kMaxDatagramSize + 1) {
  const udp::endpoint local(boost::asio::ip::make_address(cfg.bind_address), cfg.port);
  socket_.open(local.protocol());
  socket_.set_option(boost::asio::socket_base::receive_buffer_size(cfg.receive_buffer_bytes));
  socket_.bind(local);
  const int on = 1;
  kernel_stamps_ =
      setsockopt(socket_.native_handle(), SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) == 0;
}

void UdpEndpoint::Send(const wire::Payload& payload, std::int64_t send_time_us,
                       const udp::endpoint& to, std::uint16_t peer_id) {
  if (Emit(payload, encoder_.Encode(payload, send_time_us), send_time_us, to)) {
    stats_.OnSent(peer_id);
  }
}

bool UdpEndpoint::Emit(const wire::Payload& payload, const std::vector<std::uint8_t>& bytes,
                       std::int64_t send_time_us, const udp::endpoint& to) {
  if (faults_ == nullptr || !faults_->active()) return Transmit(bytes, to);
  const FaultOutcome f = faults_->Decide(KindOf(payload), send_time_us,
                                         to.address().to_string() + ":" + std::to_string(to.port()));
  if (f.fate != FaultOutcome::Fate::kSent) return true;  // lost on the link, not here
  for (int k = 0; k < f.copies; ++k) {
    std::vector<std::uint8_t> copy = bytes;  // only a faulted datagram is copied
    if (f.corrupt[k]) faults_->Corrupt(&copy);
    if (f.extra_delay_us[k] <= 0) {
      Transmit(copy, to);
      continue;
    }
    auto timer = std::make_shared<boost::asio::steady_timer>(socket_.get_executor());
    timer->expires_after(std::chrono::microseconds(f.extra_delay_us[k]));
    timer->async_wait([this, timer, copy = std::move(copy), to](const boost::system::error_code& ec) {
      if (!ec) Transmit(copy, to);
    });
  }
  return true;
}

void UdpEndpoint::SendToAll(const wire::Payload& payload, std::int64_t send_time_us,
                            const std::vector<udp::endpoint>& to) {
  // One encoding (one sequence number) for every destination.
  const std::vector<std::uint8_t> bytes = encoder_.Encode(payload, send_time_us);
  for (const udp::endpoint& e : to) Emit(payload, bytes, send_time_us, e);
}

bool UdpEndpoint::Transmit(const std::vector<std::uint8_t>& bytes, const udp::endpoint& to) {
  boost::system::error_code ec;
  socket_.send_to(boost::asio::buffer(bytes), to, 0, ec);  // UDP: never assume delivery
  return !ec;
}

void UdpEndpoint::Start(Handler handler) {
  handler_ = std::move(handler);
  Receive();
}

void UdpEndpoint::Receive() {
  socket_.async_wait(udp::socket::wait_read, [this](const boost::system::error_code& ec) {
    if (ec == boost::asio::error::operation_aborted) return;
    if (!ec) Drain();
    Receive();
  });
}

namespace {

std::int64_t ClockUs(clockid_t c) {
  timespec ts{};
  clock_gettime(c, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000 + ts.tv_nsec / 1000;
}

}  // namespace

void UdpEndpoint::Drain() {
  // At most this many per wake-up, so that one flooding peer cannot keep the
  // loop from its timers.
  constexpr int kMaxPerWake = 256;
  for (int k = 0; k < kMaxPerWake; ++k) {
    sockaddr_storage from{};
    iovec iov{buffer_.data(), buffer_.size()};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
    msghdr msg{};
    msg.msg_name = &from;
    msg.msg_namelen = sizeof from;
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = recvmsg(socket_.native_handle(), &msg, MSG_DONTWAIT);
    if (n < 0) return;  // EAGAIN: drained (an error: the next wake-up tries again)
    const std::int64_t now_mono = MonotonicNowUs();
    std::int64_t rx = now_mono;
    bool stamped = false;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_TIMESTAMPNS) continue;
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      // The stamp is CLOCK_REALTIME: how long the datagram waited in the
      // socket, in that clock, moves it back from now on the monotonic one
      // (never forward, should the realtime clock step meanwhile).
      const std::int64_t waited =
          ClockUs(CLOCK_REALTIME) - (std::int64_t{ts.tv_sec} * 1'000'000 + ts.tv_nsec / 1000);
      rx = now_mono - std::clamp<std::int64_t>(waited, 0, 10'000'000);
      stamped = true;
    }
    if (!stamped) ++unstamped_;
    if (from.ss_family == AF_INET) {
      const auto* a = reinterpret_cast<const sockaddr_in*>(&from);
      from_ = udp::endpoint(boost::asio::ip::address_v4(ntohl(a->sin_addr.s_addr)), ntohs(a->sin_port));
    } else {
      from_ = udp::endpoint();
    }
    const auto size = static_cast<std::size_t>(n);
    OnDatagram(size, (msg.msg_flags & MSG_TRUNC) != 0 || size == buffer_.size(), rx);
  }
}

void UdpEndpoint::OnDatagram(std::size_t n, bool truncated, std::int64_t rx_local_us) {
  // The replay window's source key: IPv4 address and port.
  const std::uint64_t source =
      from_.address().is_v4()
          ? (std::uint64_t{from_.address().to_v4().to_uint()} << 16) | from_.port()
          : 0;
  const auto msg = decoder_.Decode(std::span(buffer_.data(), n), truncated, source);
  if (msg) {
    stats_.OnAccepted(msg->header, rx_local_us);
    handler_(*msg, from_, rx_local_us);
  } else {
    stats_.OnRejected(wire::ClaimedSender(std::span(buffer_.data(), n)), decoder_.last_reject());
  }
}

udp::endpoint ParseEndpoint(const std::string& host_port) {
  const auto colon = host_port.rfind(':');
  if (colon == std::string::npos) {
    throw std::invalid_argument("address '" + host_port + "' needs the form host:port");
  }
  boost::system::error_code ec;
  const auto address = boost::asio::ip::make_address(host_port.substr(0, colon), ec);
  int port = -1;
  try {
    port = std::stoi(host_port.substr(colon + 1));
  } catch (const std::exception&) {
  }
  if (ec || port <= 0 || port > 65535) {
    throw std::invalid_argument("address '" + host_port + "' is not a numeric host:port");
  }
  return udp::endpoint(address, static_cast<std::uint16_t>(port));
}

}  // namespace drhc::net
