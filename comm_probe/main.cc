// comm_probe: the thesis's Fig.101 measurement. One side echoes (--serve), the
// other sends Pings and times each Pong on its own monotonic clock; the
// one-way delay is the round trip / 2. Prints p50, p90, p99 and max in µs and
// can write every sample to a CSV. Works on loopback or between hosts.
#include <algorithm>
#include <fstream>
#include <iostream>
#include <map>

#include "common/util/cli.h"
#include "common/net/event_loop.h"
#include "common/net/udp_endpoint.h"
#include "common/util/percentile.h"

namespace {

constexpr const char* kUsage =
    "usage: comm_probe --serve HOST:PORT [--duration S]\n"
    "       comm_probe --ping HOST:PORT [--bind HOST:PORT] [--count N] [--rate HZ] [--csv FILE]\n"
    "  --serve answers every Ping with a Pong; --ping sends N Pings at HZ and reports\n"
    "  the one-way delay (round trip / 2) p50/p90/p99/max in µs.\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace drhc;
  net::EndpointConfig cfg;
  std::optional<net::udp::endpoint> serve, ping;
  int count = 1000;
  double rate = 100.0, duration_s = 0.0;
  std::string csv_path;
  try {
    cli::Args a(argc, argv);
    while (a.Next()) {
      const std::string f = a.flag();
      if (f == "--help" || f == "-h") {
        std::cout << kUsage;
        return 0;
      } else if (f == "--serve") {
        serve = net::ParseEndpoint(a.Value());
      } else if (f == "--ping") {
        ping = net::ParseEndpoint(a.Value());
      } else if (f == "--bind") {
        net::SetBind(&cfg, a.Value());
      } else if (f == "--count") {
        count = static_cast<int>(cli::Positive(f, a.Value()));
      } else if (f == "--rate") {
        rate = cli::Positive(f, a.Value());
      } else if (f == "--duration") {
        duration_s = cli::Positive(f, a.Value());
      } else if (f == "--csv") {
        csv_path = a.Value();
      } else {
        throw std::invalid_argument("unknown argument '" + f + "'");
      }
    }
    if (serve.has_value() == ping.has_value()) {
      throw std::invalid_argument("give exactly one of --serve and --ping");
    }
  } catch (const std::exception& e) {
    std::cerr << "comm_probe: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    net::EventLoop loop;
    if (serve) {
      net::SetBind(&cfg, *serve);
      cfg.sender_id = 2;
      net::UdpEndpoint ep(loop.io(), cfg);
      ep.Start([&](const wire::Message& m, const net::udp::endpoint& from, std::int64_t) {
        if (const auto* p = std::get_if<wire::Ping>(&m.payload)) {
          ep.Send(wire::Pong{p->id, p->sent_us, net::MonotonicNowUs()}, net::MonotonicNowUs(),
                  from);
        }
      });
      std::cout << "comm_probe: serving on " << cfg.bind_address << ":" << ep.local_port()
                << std::endl;
      loop.Run(duration_s);
      return 0;
    }
    cfg.sender_id = 1;
    net::UdpEndpoint ep(loop.io(), cfg);
    std::map<std::uint32_t, std::int64_t> sent;
    std::vector<double> one_way;
    std::ofstream csv;
    if (!csv_path.empty()) {
      csv.open(csv_path);
      csv << "id,sent_us,received_us,one_way_us\n";
    }
    ep.Start([&](const wire::Message& m, const net::udp::endpoint&, std::int64_t rx) {
      const auto* p = std::get_if<wire::Pong>(&m.payload);
      if (p == nullptr || !sent.count(p->id)) return;
      const double d = 0.5 * static_cast<double>(rx - sent[p->id]);
      sent.erase(p->id);
      one_way.push_back(d);
      if (csv) csv << p->id << ',' << p->ping_sent_us << ',' << rx << ',' << d << '\n';
      if (static_cast<int>(one_way.size()) == count) loop.Stop();
    });
    // Sends count pings at rate, then allows one more second for the last replies.
    std::uint32_t next = 0;
    boost::asio::steady_timer grace(loop.io());
    loop.Every(std::chrono::microseconds(static_cast<std::int64_t>(1e6 / rate)), [&] {
      if (static_cast<int>(next) < count) {
        const std::int64_t now = net::MonotonicNowUs();
        sent[next] = now;
        ep.Send(wire::Ping{next++, now}, now, *ping);
        if (static_cast<int>(next) == count) {
          grace.expires_after(std::chrono::seconds(1));
          grace.async_wait([&](const boost::system::error_code& ec) {
            if (!ec) loop.Stop();
          });
        }
      }
    });
    loop.Run();
    std::cout << "samples " << one_way.size() << " of " << count << " (lost " << sent.size()
              << ")\n"
              << "one_way_us p50 " << Percentile(one_way, 0.5).value_or(0.0) << " p90 "
              << Percentile(one_way, 0.9).value_or(0.0) << " p99 " << Percentile(one_way, 0.99).value_or(0.0) << " max "
              << Percentile(one_way, 1.0).value_or(0.0) << "\n";
    return one_way.empty() ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << "comm_probe: " << e.what() << "\n";
    return 1;
  }
}
