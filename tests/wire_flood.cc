// wire_flood: hostile datagrams against a running fleet, for the hardening
// test (tests/experiments_test.py flood). Sends --count datagrams at --rate
// round-robin over the --to addresses, cycling through the kinds:
//   garbage     random bytes of random length
//   truncated   a valid unsigned datagram cut short
//   corrupted   a valid unsigned datagram with one bit flipped
//   unsigned    a valid unsigned datagram (a signed fleet has no use for it)
//   forged      signed with a key that is not the fleet's
//   replayed    with --key: one signed Heartbeat, then the same bytes again
//   wrong_sender with --key: vehicle 1's Command signed as node 2, to the
//               radio (--radio) only
// Each payload is one that would matter if accepted (5 V Commands, a Truth
// 1e12 µs ahead). Prints how many of each it sent.
//
//   wire_flood --to HOST:PORT[,HOST:PORT...] [--radio HOST:PORT] [--key FILE]
//              [--count N] [--rate HZ] [--seed S]
#include <array>
#include <chrono>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include <utility>  // Boost 1.74's Asio uses std::exchange without including <utility>

#include <boost/asio.hpp>

#include "common/util/cli.h"
#include "common/net/udp_endpoint.h"
#include "common/wire/codec.h"

namespace {

constexpr const char* kUsage =
    "usage: wire_flood --to HOST:PORT[,HOST:PORT...] [--radio HOST:PORT] [--key FILE]\n"
    "                  [--count N] [--rate HZ] [--seed S]\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace drhc;
  using boost::asio::ip::udp;
  std::vector<udp::endpoint> targets;
  std::optional<udp::endpoint> radio;
  std::optional<wire::Key> key;
  long count = 100'000;
  double rate = 10'000.0;
  std::uint64_t seed = 1;
  try {
    cli::Args a(argc, argv);
    while (a.Next()) {
      const std::string f = a.flag();
      if (f == "--to") {
        std::stringstream list(a.Value());
        for (std::string item; std::getline(list, item, ',');) targets.push_back(net::ParseEndpoint(item));
      } else if (f == "--radio") {
        radio = net::ParseEndpoint(a.Value());
      } else if (f == "--key") {
        key = wire::LoadKeyFile(a.Value());
      } else if (f == "--count") {
        count = static_cast<long>(cli::Positive(f, a.Value()));
      } else if (f == "--rate") {
        rate = cli::Positive(f, a.Value());
      } else if (f == "--seed") {
        seed = static_cast<std::uint64_t>(cli::Positive(f, a.Value()));
      } else {
        throw std::invalid_argument("unknown argument '" + f + "'");
      }
    }
    if (targets.empty()) throw std::invalid_argument("--to is required");
  } catch (const std::exception& e) {
    std::cerr << "wire_flood: " << e.what() << "\n" << kUsage;
    return 2;
  }
  boost::asio::io_context io;
  udp::socket socket(io, udp::endpoint(udp::v4(), 0));
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  wire::Key wrong{};
  for (auto& b : wrong) b = static_cast<std::uint8_t>(byte(rng));
  // Senders claiming the fleet's ids: node 2, plant_sim, clock_master.
  wire::Encoder plain(2, 1), forger(0xFF01, 1, wrong), insider(2, 1, key), impostor(2, 2, key);
  wire::Command command;
  command.vehicle = 1;
  command.dt_us = 20'000;
  command.num_inputs = 2;
  command.inputs.assign(100, 5.0f);
  const wire::Truth truth{1, 1'000'000'000'000, {9, 9, 9, 9, 9}, {5, 5}};
  std::vector<std::uint8_t> replayed;
  enum Kind { kGarbage, kTruncated, kCorrupted, kUnsigned, kForged, kReplayed, kWrongSender, kKinds };
  const std::array<const char*, kKinds> names = {"garbage", "truncated", "corrupted", "unsigned",
                                                 "forged", "replayed", "wrong_sender"};
  std::array<long, kKinds> sent{};
  const auto period = std::chrono::duration<double>(1.0 / rate);
  auto next = std::chrono::steady_clock::now();
  for (long i = 0; i < count; ++i) {
    const int kinds = key ? kKinds : kReplayed;  // the last two need the key
    const Kind kind = static_cast<Kind>(i % kinds);
    udp::endpoint to = targets[static_cast<std::size_t>(i / kinds) % targets.size()];
    const std::int64_t now = net::MonotonicNowUs();
    command.start_us = now;
    const wire::Payload payload = (i / kinds) % 2 ? wire::Payload(command) : wire::Payload(truth);
    std::vector<std::uint8_t> d;
    switch (kind) {
      case kGarbage:
        d.resize(1 + static_cast<std::size_t>(byte(rng)) * 2);
        for (auto& b : d) b = static_cast<std::uint8_t>(byte(rng));
        break;
      case kTruncated:
        d = plain.Encode(wire::Heartbeat{}, now);
        d.resize(static_cast<std::size_t>(byte(rng)) % d.size());
        break;
      case kCorrupted:
        d = plain.Encode(command, now);
        d[static_cast<std::size_t>(byte(rng) * 7) % d.size()] ^=
            static_cast<std::uint8_t>(1u << (byte(rng) % 8));
        break;
      case kUnsigned:
        d = plain.Encode(payload, now);
        break;
      case kForged:
        d = forger.Encode(payload, now);
        break;
      case kReplayed:
        if (replayed.empty()) replayed = insider.Encode(wire::Heartbeat{}, now);  // once, valid
        d = replayed;
        break;
      case kWrongSender:
        if (!radio) continue;
        d = impostor.Encode(command, now);
        to = *radio;
        break;
      case kKinds:
        break;
    }
    boost::system::error_code ec;
    socket.send_to(boost::asio::buffer(d), to, 0, ec);
    ++sent[kind];
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  long total = 0;
  for (int k = 0; k < kKinds; ++k) {
    std::cout << "wire_flood: " << names[k] << ' ' << sent[k] << '\n';
    total += sent[k];
  }
  std::cout << "wire_flood: total " << total << std::endl;
  return 0;
}
