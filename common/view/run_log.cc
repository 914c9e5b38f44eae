#include "common/view/run_log.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "common/node/neighbours.h"
#include "common/solver/solver.h"
#include "common/testbed/plant_core.h"

namespace drhc::view {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(line);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

// One CSV log: its header's column names and each row's fields; errors name
// the file and the line.
class Csv {
 public:
  explicit Csv(const fs::path& path) : path_(path.string()), in_(path) {
    std::string header;
    if (!in_ || !std::getline(in_, header)) throw std::runtime_error(path_ + ": cannot be read");
    const std::vector<std::string> names = Split(header, ',');
    for (std::size_t i = 0; i < names.size(); ++i) column_[names[i]] = i;
  }
  bool Next() {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_;
      if (line.empty()) continue;
      fields_ = Split(line, ',');
      if (fields_.size() != column_.size()) {
        // A killed process's last row may be cut short: the rest is kept.
        if (in_.peek() == EOF) return false;
        Fail("has " + std::to_string(fields_.size()) + " fields, the header " +
             std::to_string(column_.size()));
      }
      return true;
    }
    return false;
  }
  const std::string& Text(const std::string& name) const {
    const auto it = column_.find(name);
    if (it == column_.end()) throw std::runtime_error(path_ + ": no column '" + name + "'");
    return fields_[it->second];
  }
  bool Empty(const std::string& name) const { return Text(name).empty(); }
  double Number(const std::string& name) const {
    const std::string& s = Text(name);
    try {
      std::size_t used = 0;
      const double v = std::stod(s, &used);
      if (used != s.size()) throw std::invalid_argument(s);
      return v;
    } catch (const std::exception&) {
      Fail("column " + name + ": '" + s + "' is not a number");
    }
  }
  std::vector<double> Numbers(const std::string& name) const {
    std::vector<double> out;
    std::istringstream in(Text(name));
    double v;
    while (in >> v) out.push_back(v);
    if (!in.eof()) Fail("column " + name + ": '" + Text(name) + "' is not a list of numbers");
    return out;
  }
  [[noreturn]] void Fail(const std::string& what) const {
    throw std::runtime_error(path_ + ": line " + std::to_string(line_) + ": " + what);
  }

 private:
  std::string path_;
  std::ifstream in_;
  std::map<std::string, std::size_t> column_;
  std::vector<std::string> fields_;
  int line_ = 1;
};

std::int64_t Us(double s) { return std::llround(s * 1e6); }

void LoadPlant(const fs::path& path, const Scene& scene, std::vector<TimedPayload>* out) {
  Csv csv(path);
  std::map<int, std::int64_t> last;  // per vehicle: the last Truth kept
  const std::int64_t every_us = std::llround(1e6 / kViewerTruthHz);
  while (csv.Next()) {
    const int id = static_cast<int>(csv.Number("vehicle"));
    const SceneVehicle* v = scene.Find(id);
    if (v == nullptr) continue;
    const std::int64_t t = static_cast<std::int64_t>(csv.Number("t_us"));
    const auto it = last.find(id);
    if (it != last.end() && t - it->second < every_us) continue;
    last[id] = t;
    wire::Truth truth{static_cast<std::uint16_t>(id), t, {}, {}};
    static const char* const kState[] = {"s0", "s1", "s2", "s3", "s4", "s5"};  // plant.csv's
    for (int k = 0; k < Facts(v->model).nx && k < 6; ++k) truth.state.push_back(csv.Number(kState[k]));
    out->push_back({t, std::move(truth)});
  }
}

void LoadVision(const fs::path& path, const Scene& scene, std::vector<TimedPayload>* out) {
  Csv csv(path);
  while (csv.Next()) {
    const int id = static_cast<int>(csv.Number("vehicle"));
    if (scene.Find(id) == nullptr) continue;
    wire::Measurement m;
    m.vehicle = static_cast<std::uint16_t>(id);
    m.capture_time_us = static_cast<std::int64_t>(csv.Number("capture_us"));
    m.pose = {csv.Number("x"), csv.Number("y"), csv.Number("theta")};
    m.velocity = {csv.Number("vx"), csv.Number("vy"), csv.Number("vtheta")};
    out->push_back({static_cast<std::int64_t>(csv.Number("release_us")), m});
  }
}

void LoadPlans(const fs::path& path, int id, std::vector<TimedPayload>* out) {
  Csv csv(path);
  while (csv.Next()) {
    wire::StatePlan p;
    p.vehicle = static_cast<std::uint16_t>(id);
    p.plan_start_us = Us(csv.Number("plan_start_s"));
    p.state_time_us = p.plan_start_us;
    p.plan_dt_us = static_cast<std::uint32_t>(Us(csv.Number("plan_dt_s")));
    const std::vector<double> xy = csv.Numbers("xy");
    if (xy.size() % 2) csv.Fail("column xy: an odd count of numbers");
    for (std::size_t k = 0; k + 1 < xy.size(); k += 2) {
      p.positions.push_back({static_cast<float>(xy[k]), static_cast<float>(xy[k + 1])});
    }
    out->push_back({Us(csv.Number("t_s")), std::move(p)});
  }
}

std::uint8_t SolveStatusNamed(const std::string& name) {
  for (int s = 0; s <= static_cast<int>(SolveStatus::kNotSolved); ++s) {
    if (ToString(static_cast<SolveStatus>(s)) == name) return static_cast<std::uint8_t>(s);
  }
  return static_cast<std::uint8_t>(SolveStatus::kNotSolved);
}

std::uint8_t NeighbourStateNamed(const std::string& name) {
  for (int s = 0; s <= static_cast<int>(NeighbourState::kLost); ++s) {
    if (name == ToString(static_cast<NeighbourState>(s))) return static_cast<std::uint8_t>(s);
  }
  return 0;
}

// The StatePlans a node received, as (arrival µs, one-way delay µs).
std::vector<std::pair<std::int64_t, std::int64_t>> LoadDelays(const fs::path& path) {
  std::vector<std::pair<std::int64_t, std::int64_t>> out;
  if (!fs::exists(path)) return out;
  Csv csv(path);
  while (csv.Next()) {
    out.emplace_back(static_cast<std::int64_t>(csv.Number("t_us")),
                     static_cast<std::int64_t>(csv.Number("delay_us")));
  }
  std::sort(out.begin(), out.end());
  return out;
}

void LoadStatus(const fs::path& path, const fs::path& rx_path, int id,
                std::vector<TimedPayload>* out) {
  Csv csv(path);
  const auto delays = LoadDelays(rx_path);
  std::size_t next_delay = 0;
  std::uint32_t fallbacks = 0;
  while (csv.Next()) {
    wire::NodeStatus s;
    s.vehicle = static_cast<std::uint16_t>(id);
    s.step_us = Us(csv.Number("t_s"));
    s.solve_ms = static_cast<float>(csv.Number("solve_ms"));
    s.iterations = static_cast<std::uint16_t>(csv.Number("iterations"));
    s.status = SolveStatusNamed(csv.Text("status"));
    const bool fallback = csv.Number("fallback") != 0, neutral = csv.Number("neutral") != 0;
    fallbacks += fallback ? 1 : 0;
    s.flags = static_cast<std::uint8_t>((fallback ? wire::NodeStatus::kFallback : 0) |
                                        (neutral ? wire::NodeStatus::kNeutral : 0));
    s.missed = static_cast<std::uint32_t>(csv.Number("missed"));
    s.fallbacks = fallbacks;
    if (!csv.Empty("measurement_age_ms")) {
      s.measurement_age_ms = static_cast<float>(csv.Number("measurement_age_ms"));
    }
    std::int64_t worst = -1;
    while (next_delay < delays.size() && delays[next_delay].first <= s.step_us) {
      worst = std::max(worst, delays[next_delay++].second);
    }
    if (worst >= 0) s.comm_delay_ms = static_cast<float>(worst * 1e-3);
    s.sync_error_us = -1.0f;  // not in the logs
    const std::vector<double> ids = csv.Numbers("neighbour_ids");
    const std::vector<double> ages = csv.Numbers("neighbour_ages_ms");
    const std::vector<std::string> states = Split(csv.Text("neighbour_states"), ' ');
    for (std::size_t k = 0; k < ids.size() && k < static_cast<std::size_t>(wire::kMaxStatusNeighbours); ++k) {
      const double age = k < ages.size() ? ages[k] : 0.0;
      s.neighbours.push_back({static_cast<std::uint16_t>(ids[k]),
                              k < states.size() ? NeighbourStateNamed(states[k]) : std::uint8_t{0},
                              static_cast<float>(std::clamp(age, 0.0, double{wire::kMaxStatusAgeMs}))});
    }
    out->push_back({s.step_us, std::move(s)});
  }
}

}  // namespace

std::vector<TimedPayload> LoadRunEvents(const std::string& dir, const Scene& scene) {
  const fs::path d(dir);
  std::vector<TimedPayload> out;
  LoadPlant(d / "plant.csv", scene, &out);
  if (fs::exists(d / "vision.csv")) LoadVision(d / "vision.csv", scene, &out);
  for (const SceneVehicle& v : scene.vehicles) {
    const std::string name = "node_" + std::to_string(v.id);
    if (fs::exists(d / (name + "_plan.csv"))) LoadPlans(d / (name + "_plan.csv"), v.id, &out);
    if (fs::exists(d / (name + ".csv"))) {
      LoadStatus(d / (name + ".csv"), d / (name + "_rx.csv"), v.id, &out);
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const TimedPayload& a, const TimedPayload& b) { return a.t_us < b.t_us; });
  return out;
}

Replay::Replay(const Scene& scene, std::vector<TimedPayload> events)
    : events_(std::move(events)), view_(scene) {
  if (!events_.empty()) {
    start_us_ = events_.front().t_us;
    end_us_ = events_.back().t_us;
  }
  now_us_ = start_us_;
  FeedTo(now_us_);
}

void Replay::SetSpeed(double speed) { speed_ = std::clamp(speed, kMinSpeed, kMaxSpeed); }

void Replay::FeedTo(std::int64_t t_us) {
  while (next_ < events_.size() && events_[next_].t_us <= t_us) view_.OnPayload(events_[next_++].payload);
}

void Replay::Seek(double t_s) {
  const std::int64_t t = std::clamp<std::int64_t>(Us(t_s), start_us_, end_us_);
  if (t < now_us_) {
    view_.Clear();
    next_ = 0;
  }
  now_us_ = t;
  FeedTo(now_us_);
}

void Replay::Advance(double wall_dt_s) {
  if (!playing_) return;
  now_us_ = std::min(end_us_, now_us_ + Us(wall_dt_s * speed_));
  FeedTo(now_us_);
  if (now_us_ >= end_us_) playing_ = false;
}

nlohmann::json Replay::Frame() const {
  nlohmann::json f = view_.Frame(now_us_);
  f["replay"] = {{"t0", start_us_ * 1e-6}, {"t1", end_us_ * 1e-6}, {"playing", playing_},
                 {"speed", speed_}};
  return f;
}

}  // namespace drhc::view
