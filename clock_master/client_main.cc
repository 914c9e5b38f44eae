// clock_client: a sync client for checking clock_master. Sends 4-timestamp
// requests at a fixed rate, feeds the estimator, and at the end prints the
// status, the estimated drift and, with --same-host (both clocks are this
// host's monotonic clock, so the true offset is the master's --offset-us), the
// sync error |estimate − truth| p50/p99/max in µs. Optional CSV of samples.
#include <algorithm>
#include <fstream>
#include <iostream>

#include "common/clock/clock_estimator.h"
#include "common/util/cli.h"
#include "common/net/event_loop.h"
#include "common/net/synced_clock.h"
#include "common/util/percentile.h"

namespace {

constexpr const char* kUsage =
    "usage: clock_client --master HOST:PORT [--bind HOST:PORT] [--rate-hz HZ] [--duration S]\n"
    "                    [--key FILE] [--same-host OFFSET_US] [--csv FILE] [--id N]\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace drhc;
  net::EndpointConfig cfg;
  cfg.sender_id = 1;
  std::optional<net::udp::endpoint> master;
  double rate_hz = 20.0, duration_s = 5.0;
  std::optional<double> same_host_offset;
  std::string csv_path;
  try {
    cli::Args a(argc, argv);
    while (a.Next()) {
      const std::string f = a.flag();
      if (f == "--help" || f == "-h") {
        std::cout << kUsage;
        return 0;
      } else if (f == "--master") {
        master = net::ParseEndpoint(a.Value());
      } else if (f == "--bind") {
        net::SetBind(&cfg, a.Value());
      } else if (f == "--rate-hz") {
        rate_hz = cli::Positive(f, a.Value());
      } else if (f == "--duration") {
        duration_s = cli::Positive(f, a.Value());
      } else if (f == "--key") {
        cfg.key = wire::LoadKeyFile(a.Value());
      } else if (f == "--same-host") {
        same_host_offset = cli::Number(f, a.Value());
      } else if (f == "--csv") {
        csv_path = a.Value();
      } else if (f == "--id") {
        cfg.sender_id = static_cast<std::uint16_t>(cli::Positive(f, a.Value()));
      } else {
        throw std::invalid_argument("unknown argument '" + f + "'");
      }
    }
    if (!master) throw std::invalid_argument("--master is required");
  } catch (const std::exception& e) {
    std::cerr << "clock_client: " << e.what() << "\n" << kUsage;
    return 2;
  }
  try {
    net::EventLoop loop;
    net::UdpEndpoint ep(loop.io(), cfg);
    // The same SyncedClock every process runs on, at this client's rate.
    net::SyncedClock clock(&loop, &ep, *master, rate_hz);
    const ClockEstimator& est = clock.estimator();
    std::vector<double> errors;
    std::ofstream csv;
    if (!csv_path.empty()) {
      csv.open(csv_path);
      csv << "t1_us,t2_us,t3_us,t4_us,offset_us,delay_us,error_us\n";
    }
    const std::int64_t start = net::MonotonicNowUs();
    ep.Start([&](const wire::Message& m, const net::udp::endpoint& from, std::int64_t rx) {
      if (clock.Handle(m, from, rx) != net::SyncReply::kAccepted) return;
      const auto& rep = std::get<wire::TimeSyncReply>(m.payload);
      double error = 0.0;
      const auto global = clock.ToGlobal(rx);
      if (same_host_offset && global) {
        error = static_cast<double>(*global - rx) - *same_host_offset;
        if (rx - start > 1'000'000) errors.push_back(std::abs(error));  // after 1 s
      }
      if (csv) {
        const SyncSample s{rep.t1_us, rep.t2_us, rep.t3_us, rx};
        csv << s.t1_us << ',' << s.t2_us << ',' << s.t3_us << ',' << s.t4_us << ',' << s.offset_us()
            << ',' << s.delay_us() << ',' << error << '\n';
      }
    });
    loop.Run(duration_s);
    const std::int64_t now = net::MonotonicNowUs();
    const bool synced = est.Status(now) == SyncStatus::kSynced;
    std::cout << "status " << (synced ? "SYNCED" : "UNSYNCED") << "\n"
              << "samples " << est.samples() << "\n"
              << "drift_ppm " << est.drift_ppm() << "\n"
              << "error_bound_us " << est.ErrorBound(now) << "\n"
              << "rejected_replies " << clock.rejected_replies() << "\n";
    if (same_host_offset) {
      std::cout << "sync_error_us p50 " << Percentile(errors, 0.5).value_or(0.0) << " p99 "
                << Percentile(errors, 0.99).value_or(0.0) << " max " << Percentile(errors, 1.0).value_or(0.0) << " n "
                << errors.size() << "\n";
    }
    return synced ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "clock_client: " << e.what() << "\n";
    return 1;
  }
}
