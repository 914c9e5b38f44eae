// clock_master: the global time source. Answers 4-timestamp sync requests
// with its monotonic clock (T2 at receive, T3 at send) and broadcasts
// TimeBeacons to the given addresses. --summary FILE writes
// clock_master.summary.json: its offset from the host's monotonic clock
// (written at start, so a same-host run can measure every process's sync
// error even if the master is killed) and, at its end, its datagram counts.
// --steps-us A,B,... makes its time step: each SIGUSR1 adds the next of
// them to the offset (the fault schedule's step_clock; an NTP step or a GPS
// re-lock on the leader's machine would do the same).
#include <cmath>
#include <deque>
#include <functional>
#include <iostream>
#include <sstream>

#include "common/app/summary.h"

#include "common/util/cli.h"
#include "common/net/event_loop.h"
#include "common/net/udp_endpoint.h"

namespace {

constexpr const char* kUsage =
    "usage: clock_master --bind HOST:PORT [--beacon-to HOST:PORT ...] [--beacon-hz HZ]\n"
    "                    [--key FILE] [--offset-us US | --zero-in S] [--duration S]\n"
    "                    [--summary FILE] [--steps-us US[,US...]]\n"
    "  Serves global time (this host's monotonic clock + offset-us) until SIGINT/SIGTERM\n"
    "  or --duration seconds. --zero-in S sets the offset so that global time is 0 s\n"
    "  S seconds after start: an experiment's t = 0, as references like (91) expect.\n"
    "  --steps-us: each SIGUSR1 steps global time by the next of these (µs).\n";

// "500000,-2000" -> {500000, -2000}; each a nonzero whole number of µs.
std::deque<std::int64_t> ParseSteps(const std::string& flag, const std::string& list) {
  std::deque<std::int64_t> out;
  std::stringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    const double us = drhc::cli::Number(flag, item);
    if (us == 0.0 || us != std::floor(us) || std::abs(us) > 3.6e9) {
      throw std::invalid_argument(flag + ": '" + item +
                                  "' is not a nonzero whole number of µs within an hour");
    }
    out.push_back(static_cast<std::int64_t>(us));
  }
  if (out.empty()) throw std::invalid_argument(flag + ": no steps in '" + list + "'");
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace drhc;
  net::EndpointConfig cfg;
  cfg.sender_id = wire::kClockMasterSender;
  std::vector<net::udp::endpoint> beacon_to;
  double beacon_hz = 10.0, duration_s = 0.0;
  std::int64_t offset_us = 0;
  std::deque<std::int64_t> steps_us;
  bool have_bind = false;
  std::string summary_path;
  try {
    cli::Args a(argc, argv);
    while (a.Next()) {
      const std::string f = a.flag();
      if (f == "--help" || f == "-h") {
        std::cout << kUsage;
        return 0;
      } else if (f == "--bind") {
        net::SetBind(&cfg, a.Value());
        have_bind = true;
      } else if (f == "--beacon-to") {
        beacon_to.push_back(net::ParseEndpoint(a.Value()));
      } else if (f == "--beacon-hz") {
        beacon_hz = cli::Positive(f, a.Value());
      } else if (f == "--key") {
        cfg.key = wire::LoadKeyFile(a.Value());
      } else if (f == "--offset-us") {
        offset_us = static_cast<std::int64_t>(cli::Number(f, a.Value()));
      } else if (f == "--zero-in") {
        offset_us = -net::MonotonicNowUs() -
                    static_cast<std::int64_t>(std::llround(cli::Number(f, a.Value()) * 1e6));
      } else if (f == "--duration") {
        duration_s = cli::Positive(f, a.Value());
      } else if (f == "--summary") {
        summary_path = a.Value();
      } else if (f == "--steps-us") {
        steps_us = ParseSteps(f, a.Value());
      } else {
        throw std::invalid_argument("unknown argument '" + f + "'");
      }
    }
    if (!have_bind) throw std::invalid_argument("--bind is required");
  } catch (const std::exception& e) {
    std::cerr << "clock_master: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    net::EventLoop loop;
    net::UdpEndpoint ep(loop.io(), cfg);
    nlohmann::json summary = {{"global_minus_monotonic_us", offset_us}};
    const auto global_now = [&offset_us] { return net::MonotonicNowUs() + offset_us; };
    // Each SIGUSR1 takes the next step; one with none left is reported, no more.
    boost::asio::signal_set step_signal(loop.io(), SIGUSR1);
    std::function<void(const boost::system::error_code&, int)> on_step =
        [&](const boost::system::error_code& ec, int) {
          if (ec) return;
          if (steps_us.empty()) {
            std::cout << "clock_master: SIGUSR1 with no step left (--steps-us)" << std::endl;
          } else {
            offset_us += steps_us.front();
            // In the summary too: a same-host run's sync errors after it are
            // against the stepped offset.
            summary["clock_steps"].push_back(
                {{"monotonic_us", net::MonotonicNowUs()}, {"by_us", steps_us.front()}});
            if (!summary_path.empty()) WriteSummary(summary_path, summary);
            std::cout << "clock_master: time stepped by " << steps_us.front() << " us" << std::endl;
            steps_us.pop_front();
          }
          step_signal.async_wait(on_step);
        };
    step_signal.async_wait(on_step);
    ep.Start([&](const wire::Message& m, const net::udp::endpoint& from, std::int64_t rx_local) {
      if (const auto* req = std::get_if<wire::TimeSyncRequest>(&m.payload)) {
        const std::int64_t t2 = rx_local + offset_us;
        ep.Send(wire::TimeSyncReply{req->t1_us, t2, global_now()}, global_now(), from,
                m.header.sender);
      }
    });
    if (!beacon_to.empty()) {
      loop.Every(std::chrono::microseconds(static_cast<std::int64_t>(1e6 / beacon_hz)),
                 [&] { ep.SendToAll(wire::TimeBeacon{global_now()}, global_now(), beacon_to); });
    }
    // The offset lets a same-host run measure every process's sync error.
    std::cout << "clock_master: serving on " << cfg.bind_address << ":" << ep.local_port()
              << "\nclock_master: global_minus_monotonic_us " << offset_us << std::endl;
    if (!summary_path.empty()) WriteSummary(summary_path, summary);
    loop.Run(duration_s);
    const auto& d = ep.decode_stats();
    if (!summary_path.empty()) {
      summary["datagrams"] = DatagramsJson(d);
      WriteSummary(summary_path, summary);
    }
    std::cout << "clock_master: accepted " << d.accepted << " rejected " << d.total_rejected()
              << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "clock_master: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
