#include "common/view/viewer_app.h"

namespace drhc::view {

using nlohmann::json;

ViewerApp::ViewerApp(Scene scene, Assets assets, std::function<std::optional<std::int64_t>()> now)
    : scene_(std::make_unique<const Scene>(std::move(scene))),
      assets_(std::move(assets)),
      now_(std::move(now)),
      live_view_(std::make_unique<FleetView>(*scene_)) {}

ViewerApp::ViewerApp(Scene scene, Assets assets, std::vector<TimedPayload> events)
    : scene_(std::make_unique<const Scene>(std::move(scene))),
      assets_(std::move(assets)),
      replay_(std::make_unique<Replay>(*scene_, std::move(events))) {}

void ViewerApp::OnPayload(const wire::Payload& p) {
  if (live_view_) live_view_->OnPayload(p);
}

void ViewerApp::Advance(double wall_dt_s) {
  if (replay_) replay_->Advance(wall_dt_s);
}

json ViewerApp::Frame() const {
  if (replay_) return replay_->Frame();
  const std::optional<std::int64_t> now = now_();
  json f = live_view_->Frame(now.value_or(0));
  f["synced"] = now.has_value();
  return f;
}

std::string ViewerApp::FrameText() {
  ++frames_pushed_;
  return Frame().dump();
}

json ViewerApp::Status() const {
  const FleetView& v = replay_ ? replay_->view() : *live_view_;
  json s = {{"mode", replay_ ? "replay" : "live"},
            {"scene", scene_->name},
            {"vehicles", scene_->vehicles.size()},
            {"taken", {{"truth", v.truths()}, {"measurements", v.frames()}, {"plans", v.plans()},
                       {"status", v.statuses()}}},
            {"requests", requests_},
            {"bad_requests", bad_requests_},
            {"frames_pushed", frames_pushed_},
            {"client_errors", client_errors_},
            {"clients_seen", clients_seen_},
            {"clients", open_.size()}};
  if (replay_) {
    s["t"] = replay_->now_us() * 1e-6;
    s["events"] = replay_->events();
  } else if (const auto now = now_()) {
    s["t"] = *now * 1e-6;
  }
  json pages = json::object();
  for (const auto& [id, r] : reports_) {
    pages[std::to_string(id)] = {{"open", open_.count(id) > 0}, {"report", r}};
  }
  s["pages"] = std::move(pages);
  return s;
}

HttpReply ViewerApp::Handle(std::string_view method, std::string_view target) {
  ++requests_;
  const std::string_view path = target.substr(0, target.find('?'));
  if (method != "GET" && method != "HEAD") {
    ++bad_requests_;
    return {405, "text/plain", "only GET: " + std::string(method) + " " + std::string(path) + "\n"};
  }
  if (const auto a = assets_.find(std::string(path)); a != assets_.end()) {
    return {200, a->second.content_type, a->second.body};
  }
  if (path == "/scene.json") return {200, "application/json", ToJson(*scene_).dump()};
  if (path == "/frame.json") return {200, "application/json", Frame().dump()};
  if (path == "/status") return {200, "application/json", Status().dump(1)};
  ++bad_requests_;
  return {404, "text/plain", "no such page: " + std::string(path) + "\n"};
}

void ViewerApp::OnClientOpen(int client) {
  ++clients_seen_;
  open_.insert(client);
  if (reports_.size() < kMaxPages) reports_[client] = json::object();
}

void ViewerApp::OnClientClose(int client) { open_.erase(client); }

std::optional<std::string> ViewerApp::OnClientMessage(int client, std::string_view text) {
  const json m = json::parse(text, nullptr, /*allow_exceptions=*/false);
  const auto bad = [&](const std::string& why) -> std::optional<std::string> {
    ++client_errors_;
    return why;
  };
  if (!m.is_object()) return bad("not a JSON object: " + std::string(text.substr(0, 80)));
  if (m.contains("report")) {
    if (!m["report"].is_object()) return bad("report must be an object");
    if (const auto r = reports_.find(client); r != reports_.end()) r->second = m["report"];
    return std::nullopt;
  }
  if (!replay_) {
    if (m.contains("play") || m.contains("pause") || m.contains("speed") || m.contains("seek")) {
      return bad("a live view cannot be paused, sped or sought: the page pauses its own drawing");
    }
    return bad("unknown message: " + m.dump());
  }
  if (m.contains("play")) {
    replay_->Play();
  } else if (m.contains("pause")) {
    replay_->Pause();
  } else if (m.contains("speed")) {
    if (!m["speed"].is_number()) return bad("speed must be a number, got " + m["speed"].dump());
    replay_->SetSpeed(m["speed"].get<double>());
  } else if (m.contains("seek")) {
    if (!m["seek"].is_number()) return bad("seek must be a number (s), got " + m["seek"].dump());
    replay_->Seek(m["seek"].get<double>());
  } else {
    return bad("unknown message: " + m.dump());
  }
  return std::nullopt;
}

}  // namespace drhc::view
