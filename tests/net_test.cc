#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "common/net/event_loop.h"
#include "common/net/udp_endpoint.h"
#include "tests/process_util.h"

namespace drhc::net {
namespace {

using drhc::testing::Process;
using drhc::testing::TestPort;

wire::Header H(std::uint16_t sender, std::uint64_t epoch, std::uint64_t seq) {
  wire::Header h;
  h.sender = sender;
  h.epoch = epoch;
  h.sequence = seq;
  return h;
}

TEST(NetTest, PeerStatsCountLossReorderingAndRestarts) {
  PeerStatsTable t;
  for (std::uint64_t s : {1, 2, 5, 3, 6}) t.OnAccepted(H(4, 100, s), 1000 + s);
  const PeerStats& p = t.peers().at(4);
  EXPECT_EQ(p.received, 5u);
  EXPECT_EQ(p.lost, 1u);       // 4 never came
  EXPECT_EQ(p.reordered, 1u);  // 3 came after 5
  EXPECT_EQ(p.highest_sequence, 6u);
  EXPECT_EQ(p.age_us(1010), 4);
  t.OnRejected(4, wire::Reject::kReplay);
  EXPECT_EQ(t.peers().at(4).duplicates(), 1u);
  t.OnAccepted(H(4, 200, 1), 2000);  // restart: counting starts afresh
  EXPECT_EQ(t.peers().at(4).lost, 1u);
  EXPECT_EQ(t.peers().at(4).highest_sequence, 1u);
}

TEST(NetTest, EndpointsExchangeOnLoopbackAndDetectTruncation) {
  boost::asio::io_context io;
  EndpointConfig a_cfg, b_cfg;
  a_cfg.sender_id = 1;
  b_cfg.sender_id = 2;
  UdpEndpoint a(io, a_cfg), b(io, b_cfg);
  std::vector<wire::Message> got;
  b.Start([&](const wire::Message& m, const udp::endpoint&, std::int64_t) {
    got.push_back(m);
    if (got.size() == 3) io.stop();
  });
  const udp::endpoint to(boost::asio::ip::make_address("127.0.0.1"), b.local_port());
  // A raw datagram larger than any valid one: the endpoint sees a full buffer.
  udp::socket raw(io, udp::endpoint(udp::v4(), 0));
  raw.send_to(boost::asio::buffer(std::vector<std::uint8_t>(wire::kMaxDatagramSize + 100, 0)), to);
  raw.send_to(boost::asio::buffer(std::vector<std::uint8_t>(10, 0)), to);
  for (int i = 0; i < 3; ++i) a.Send(wire::Ping{std::uint32_t(i), i}, i, to, 2);
  boost::asio::steady_timer guard(io, std::chrono::seconds(5));
  guard.async_wait([&](const boost::system::error_code&) { io.stop(); });
  io.run();
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(std::get<wire::Ping>(got[2].payload).id, 2u);
  EXPECT_EQ(b.decode_stats()[wire::Reject::kTruncated], 1u);
  EXPECT_EQ(b.decode_stats()[wire::Reject::kShort], 1u);
  EXPECT_EQ(b.stats().peers().at(1).received, 3u);
  EXPECT_EQ(a.stats().peers().at(2).sent, 3u);
}

TEST(NetTest, ParseEndpointNamesTheBadAddress) {
  EXPECT_EQ(ParseEndpoint("127.0.0.1:9000").port(), 9000);
  for (const char* bad : {"127.0.0.1", "127.0.0.1:0", "127.0.0.1:70000", "host:9000", ":x"}) {
    try {
      ParseEndpoint(bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

double Field(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(pattern))) return -1.0;
  return std::stod(m[1]);
}

TEST(NetTest, ClockClientSyncsToAClockMasterProcessWithin100Microseconds) {
  const std::string port = std::to_string(TestPort(1));
  Process master({DRHC_CLOCK_MASTER, "--bind", "127.0.0.1:" + port, "--offset-us", "250000",
                  "--duration", "20"});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  Process client({DRHC_CLOCK_CLIENT, "--master", "127.0.0.1:" + port, "--duration", "4",
                  "--same-host", "250000"});
  ASSERT_EQ(client.Wait(std::chrono::seconds(15)), 0) << client.output();
  const std::string out = client.output();
  EXPECT_NE(out.find("status SYNCED"), std::string::npos) << out;
  const double p99 = Field(out, "sync_error_us p50 \\S+ p99 (\\S+)");
  EXPECT_GE(p99, 0.0) << out;
  EXPECT_LE(p99, 100.0) << out;
  master.Kill();
}

TEST(NetTest, SignedSyncWorksWithTheKeyAndFailsWithAnother) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("drhc_net_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string key = (dir / "fleet.key").string(), other = (dir / "other.key").string();
  std::ofstream(key) << std::string(64, 'a');
  std::ofstream(other) << std::string(64, 'b');
  const std::string port = std::to_string(TestPort(3));
  Process master(
      {DRHC_CLOCK_MASTER, "--bind", "127.0.0.1:" + port, "--key", key, "--duration", "20"});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  Process good({DRHC_CLOCK_CLIENT, "--master", "127.0.0.1:" + port, "--key", key, "--duration",
                "1.5", "--same-host", "0"});
  EXPECT_EQ(good.Wait(std::chrono::seconds(10)), 0) << good.output();
  // The master rejects the forged requests (bad tag), so this client never syncs.
  Process forged({DRHC_CLOCK_CLIENT, "--master", "127.0.0.1:" + port, "--key", other, "--duration",
                  "1.5", "--id", "2"});
  EXPECT_EQ(forged.Wait(std::chrono::seconds(10)), 1) << forged.output();
  EXPECT_NE(forged.output().find("status UNSYNCED"), std::string::npos) << forged.output();
  master.Kill();
  const std::string out = master.output();
  EXPECT_GT(Field(out, "rejected (\\d+)"), 20.0) << out;
  std::filesystem::remove_all(dir);
}

// Forged TimeSyncReplies (the master's sender id, from another address, a
// 5 s offset, answering no request) at 100 Hz against a syncing client: it
// drops and counts every one and stays synced to the real master.
TEST(NetTest, ForgedSyncRepliesAreDroppedAndCounted) {
  const std::string master_port = std::to_string(TestPort(4)),
                    client_port = std::to_string(TestPort(5));
  Process master({DRHC_CLOCK_MASTER, "--bind", "127.0.0.1:" + master_port, "--duration", "20"});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  Process client({DRHC_CLOCK_CLIENT, "--master", "127.0.0.1:" + master_port, "--bind",
                  "127.0.0.1:" + client_port, "--duration", "4", "--same-host", "0"});
  net::EventLoop loop;
  net::EndpointConfig fc;
  net::SetBind(&fc, "127.0.0.1:" + std::to_string(TestPort(6)));
  fc.sender_id = wire::kClockMasterSender;
  net::UdpEndpoint forger(loop.io(), fc);
  const auto to = net::ParseEndpoint("127.0.0.1:" + client_port);
  int forged = 0;
  const std::int64_t start = net::MonotonicNowUs();
  loop.Every(std::chrono::milliseconds(10), [&] {
    const std::int64_t now = net::MonotonicNowUs();
    forger.Send(wire::TimeSyncReply{now, now + 5'000'000, now + 5'000'000}, now, to);
    ++forged;
    if (now - start > 3'500'000) loop.Stop();
  });
  loop.Run(5.0);
  ASSERT_EQ(client.Wait(std::chrono::seconds(15)), 0) << client.output();
  const std::string out = client.output();
  EXPECT_NE(out.find("status SYNCED"), std::string::npos) << out;
  EXPECT_LE(Field(out, "sync_error_us p50 \\S+ p99 (\\S+)"), 100.0) << out;
  ASSERT_GT(forged, 250);
  // Those sent while the client ran (it starts ~0.1 s late and ends at 4 s).
  EXPECT_GE(Field(out, "rejected_replies (\\d+)"), forged - 60.0) << out;
  master.Kill();
}

TEST(NetTest, CommProbeMeasuresLoopbackDelay) {
  const std::string port = std::to_string(TestPort(2));
  Process server({DRHC_COMM_PROBE, "--serve", "127.0.0.1:" + port, "--duration", "20"});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  Process ping({DRHC_COMM_PROBE, "--ping", "127.0.0.1:" + port, "--count", "300", "--rate", "300"});
  ASSERT_EQ(ping.Wait(std::chrono::seconds(15)), 0) << ping.output();
  const std::string out = ping.output();
  const double p50 = Field(out, "one_way_us p50 (\\S+)");
  EXPECT_GT(p50, 0.0) << out;
  EXPECT_LT(p50, 5000.0) << out;  // loopback: far below a millisecond normally
  EXPECT_NE(out.find("samples 300 of 300"), std::string::npos) << out;
  server.Kill();
}

TEST(NetTest, ExecutablesRejectBadArgumentsWithUsage) {
  for (const char* exe : {DRHC_CLOCK_MASTER, DRHC_CLOCK_CLIENT, DRHC_COMM_PROBE}) {
    Process p({exe, "--no-such-flag"});
    EXPECT_EQ(p.Wait(std::chrono::seconds(5)), 2) << exe;
    Process h({exe, "--help"});
    EXPECT_EQ(h.Wait(std::chrono::seconds(5)), 0) << exe;
    EXPECT_NE(h.output().find("usage:"), std::string::npos) << exe;
  }
}

}  // namespace
}  // namespace drhc::net
