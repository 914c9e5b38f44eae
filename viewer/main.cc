// viewer: the fleet in a browser (common/view/viewer_app.h), live or
// replayed, served over HTTP and WebSocket.
//
//   viewer --config SCENARIO [--http HOST:PORT] [--duration S] [--summary FILE]
//   viewer --replay RUN_DIR [--http HOST:PORT] [--duration S] [--summary FILE]
//
// Live, it is one more process on the wire at the scenario's viewer.address
// (signed like the rest, synced to clock_master, a listener only): plant_sim,
// vision_emulator and the nodes send it Truth, frames, StatePlans and
// NodeStatus. A replay reads a finished run folder instead (processes or
// lockstep). Either way it serves the page at http://HOST:PORT/ (default
// 127.0.0.1:8088; port 0 takes a free one) and prints that URL; it pushes a
// frame to every page every kPushPeriod. --summary (live: none unless given;
// replay: RUN_DIR/viewer.summary.json) gets its CPU time, requests, frames
// and, live, its datagrams and sync at the end. Exit 0, 2 on a bad argument
// or file, 1 if it cannot serve, 3 live if it never synced.
#include <sys/resource.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>

#include "common/app/core_summaries.h"
#include "common/app/process_driver.h"
#include "common/app/summary.h"
#include "common/config/scenario.h"
#include "common/util/cli.h"
#include "common/view/viewer_app.h"
#include "viewer/http_server.h"
#include "viewer/viewer_assets.h"

namespace {

using namespace drhc;

constexpr auto kPushPeriod = std::chrono::milliseconds(50);  // 20 frames a second

double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

boost::asio::ip::tcp::endpoint HttpEndpoint(const std::string& text) {
  const auto colon = text.rfind(':');
  boost::system::error_code ec;
  const auto address =
      boost::asio::ip::make_address(colon == std::string::npos ? "" : text.substr(0, colon), ec);
  const std::string port = colon == std::string::npos ? "" : text.substr(colon + 1);
  if (ec || port.empty() || port.find_first_not_of("0123456789") != std::string::npos ||
      std::stoul(port) > 65535) {
    throw std::invalid_argument("--http needs HOST:PORT (e.g. 127.0.0.1:8088), got '" + text + "'");
  }
  return {address, static_cast<unsigned short>(std::stoul(port))};
}

view::Assets Assets() {
  return {{"/", {"text/html; charset=utf-8", std::string(kIndexHtml)}},
          {"/index.html", {"text/html; charset=utf-8", std::string(kIndexHtml)}},
          {"/viewer.js", {"text/javascript; charset=utf-8", std::string(kViewerJs)}},
          {"/viewer.css", {"text/css; charset=utf-8", std::string(kViewerCss)}}};
}

// Serves app until the loop stops; writes the summary (with more(), the
// wire's side of a live viewer, when given).
int Serve(net::EventLoop& loop, view::ViewerApp& app, const std::string& http, double duration_s,
          const std::string& summary_path, const std::function<nlohmann::json()>& more = {}) {
  nlohmann::json summary;
  viewer::HttpServer server(loop.io(), HttpEndpoint(http), &app);
  const auto at = server.local_endpoint();
  std::cout << "viewer: http://" << at.address().to_string() << ':' << at.port() << "/ ("
            << (app.live() ? "live" : "replay") << ")" << std::endl;
  auto last = std::chrono::steady_clock::now();
  loop.Every(kPushPeriod, [&] {
    const auto now = std::chrono::steady_clock::now();
    app.Advance(std::chrono::duration<double>(now - last).count());
    last = now;
    if (server.pages() > 0) server.Broadcast(app.FrameText());
  });
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = CpuSeconds();
  loop.Run(duration_s);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  summary["wall_s"] = wall;
  summary["cpu_s"] = CpuSeconds() - cpu0;
  summary["cpu_share"] = wall > 0 ? (CpuSeconds() - cpu0) / wall : 0.0;
  summary["frames_dropped_for_slow_pages"] = server.frames_dropped();
  summary.update(app.Status());
  if (more) summary.update(more());
  if (!summary_path.empty()) WriteSummary(summary_path, summary);
  std::cout << "viewer: " << summary["requests"] << " requests (" << summary["bad_requests"]
            << " bad), " << summary["frames_pushed"] << " frames pushed, CPU "
            << summary["cpu_s"].get<double>() << " s over " << wall << " s" << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string usage =
      "usage: viewer --config SCENARIO | --replay RUN_DIR  [--http HOST:PORT] [--duration S]"
      " [--summary FILE]\n";
  std::string config, replay, http = "127.0.0.1:8088", summary_path;
  bool summary_given = false;
  double duration_s = 0.0;
  try {
    cli::Args a(argc, argv);
    while (a.Next()) {
      const std::string f = a.flag();
      if (f == "--help" || f == "-h") {
        std::cout << usage;
        return 0;
      } else if (f == "--config") {
        config = a.Value();
      } else if (f == "--replay") {
        replay = a.Value();
      } else if (f == "--http") {
        http = a.Value();
        HttpEndpoint(http);  // checked now, not after loading a run
      } else if (f == "--duration") {
        duration_s = cli::Positive(f, a.Value());
      } else if (f == "--summary") {
        summary_path = a.Value();
        summary_given = true;
      } else {
        throw std::invalid_argument("unknown argument '" + f + "'");
      }
    }
    if (config.empty() == replay.empty()) {
      throw std::invalid_argument("give one of --config SCENARIO (live) or --replay RUN_DIR");
    }
  } catch (const std::exception& e) {
    std::cerr << "viewer: " << e.what() << "\n" << usage;
    return 2;
  }
  try {
    if (!replay.empty()) {
      const std::filesystem::path dir(replay);
      if (!std::filesystem::is_regular_file(dir / "scenario.yaml")) {
        std::cerr << "viewer: --replay " << replay
                  << ": not a run folder (no scenario.yaml; scripts/experiment writes one)\n";
        return 2;
      }
      const Scenario sc = LoadScenario((dir / "scenario.yaml").string());
      const std::string name = std::filesystem::absolute(dir).lexically_normal().filename().string();
      view::Scene scene = view::SceneOf(sc, name);
      auto events = view::LoadRunEvents(replay, scene);
      std::cout << "viewer: replaying " << events.size() << " events of " << replay << std::endl;
      view::ViewerApp app(std::move(scene), Assets(), std::move(events));
      net::EventLoop loop;
      return Serve(loop, app, http, duration_s,
                   summary_given ? summary_path : (dir / "viewer.summary.json").string());
    }
    const Scenario sc = LoadScenario(config);
    if (!sc.testbed.viewer.on()) {
      std::cerr << "viewer: " << config
                << ": no viewer.address (scripts/experiment --view sets one, or add "
                   "viewer: {address: HOST:PORT})\n";
      return 2;
    }
    ProcessDriver driver(sc.testbed, sc.testbed.viewer.address, kViewerSender,
                         WhenUnsynced::kHoldover);
    view::ViewerApp app(view::SceneOf(sc, std::filesystem::path(config).stem().string()), Assets(),
                        [&driver]() -> std::optional<std::int64_t> {
                          const auto t = driver.TimeAt(net::MonotonicNowUs());
                          if (!t) return std::nullopt;
                          return t->global_us;
                        });
    driver.Receive([&](const Arrival& a) { app.OnPayload(a.payload); });
    std::cout << "viewer: listening on " << sc.testbed.viewer.address << std::endl;
    const int rc = Serve(driver.loop, app, http, duration_s, summary_path,
                         [&driver] { return DriverJson(driver); });
    return std::max(rc, driver.ExitCode() == 3 && !driver.clock.health().ever_synced ? 3 : 0);
  } catch (const std::exception& e) {
    std::cerr << "viewer: " << e.what() << "\n";
    return 1;
  }
}
