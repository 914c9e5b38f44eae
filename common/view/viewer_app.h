// The viewer's behaviour without sockets: what each HTTP request gets, what
// each WebSocket message from the page does, and the frame pushed to pages.
// The viewer process (viewer/main.cc) wraps it in an HTTP/WebSocket server
// (Boost.Beast) and, live, the wire (ProcessDriver); a test drives it
// directly.
//
// HTTP (GET only; anything else 405, unknown paths 404):
//   /              the page (index.html), /viewer.js, /viewer.css
//   /scene.json    the scene (scene.h)
//   /frame.json    the current frame (fleet_view.h), as pushed on /ws
//   /status        the viewer's own state: mode, time, messages taken,
//                  pages connected, and the last report of every page
//   /ws            WebSocket (the server upgrades it): a frame every push;
//                  the page sends {"play"}, {"pause"}, {"speed": x},
//                  {"seek": t_s} (replay) and {"report": {...}} (what it drew)
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "common/view/fleet_view.h"
#include "common/view/run_log.h"

namespace drhc::view {

struct Asset {
  std::string content_type;
  std::string body;
};
using Assets = std::map<std::string, Asset>;  // by path: "/", "/viewer.js", ...

struct HttpReply {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
};

class ViewerApp {
 public:
  // Live: the view fed from the wire (OnPayload), at the time now() gives
  // (global µs; nullopt before the clock is synced).
  ViewerApp(Scene scene, Assets assets, std::function<std::optional<std::int64_t>()> now);
  // Replay: the run's events, played from their start.
  ViewerApp(Scene scene, Assets assets, std::vector<TimedPayload> events);

  bool live() const { return replay_ == nullptr; }
  void OnPayload(const wire::Payload& p);
  // Wall time passed (s): a replay moves on.
  void Advance(double wall_dt_s);
  HttpReply Handle(std::string_view method, std::string_view target);
  // One text message from page `client`; an error text for the page if it
  // is not one the viewer knows (the page and the fleet go on either way).
  std::optional<std::string> OnClientMessage(int client, std::string_view text);
  void OnClientOpen(int client);
  void OnClientClose(int client);
  // The frame to push now (JSON text).
  std::string FrameText();
  nlohmann::json Status() const;

  std::uint64_t requests() const { return requests_; }
  std::uint64_t bad_requests() const { return bad_requests_; }

 private:
  nlohmann::json Frame() const;

  std::unique_ptr<const Scene> scene_;  // the views point into it
  Assets assets_;
  std::function<std::optional<std::int64_t>()> now_;
  std::unique_ptr<FleetView> live_view_;
  std::unique_ptr<Replay> replay_;
  // Every page's last report (the first kMaxPages; a closed one's stays, for
  // the status), and the pages open now.
  std::map<int, nlohmann::json> reports_;
  std::set<int> open_;
  int clients_seen_ = 0;
  static constexpr std::size_t kMaxPages = 16;
  std::uint64_t requests_ = 0, bad_requests_ = 0, frames_pushed_ = 0, client_errors_ = 0;
};

}  // namespace drhc::view
