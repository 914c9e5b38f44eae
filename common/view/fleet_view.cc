#include "common/view/fleet_view.h"

#include <cmath>
#include <limits>

#include "common/node/neighbours.h"
#include "common/solver/solver.h"
#include "common/testbed/testbed_parts.h"

namespace drhc::view {
namespace {

using nlohmann::json;

// Numbers as the page needs them (keeps frames short): to `digits` decimals
// (4: 0.1 mm for metres). Dividing by the power of ten gives the double
// nearest the decimal, which prints as that decimal.
double Round(double x, int digits = 4) {
  const double k = std::pow(10.0, digits);
  return std::round(x * k) / k;
}

json PoseJson(const Pose& p) { return json::array({Round(p.x), Round(p.y), Round(p.theta)}); }

std::string SolveStatusName(std::uint8_t s) {
  if (s > static_cast<int>(SolveStatus::kNotSolved)) return "unknown";
  return std::string(ToString(static_cast<SolveStatus>(s)));
}

// slot takes value unless it holds a newer one (a reordered datagram), and
// counts what it took.
template <class T, class TimeOf>
void KeepNewest(std::optional<T>& slot, const T& value, TimeOf time_of, std::uint64_t* taken) {
  if (slot && time_of(value) < time_of(*slot)) return;
  slot = value;
  ++*taken;
}

}  // namespace

FleetView::FleetView(const Scene& scene) : scene_(scene) { Clear(); }

void FleetView::Clear() {
  vehicles_.clear();
  for (const SceneVehicle& v : scene_.vehicles) vehicles_[v.id];
  truths_ = measurements_ = plans_ = statuses_ = 0;
}

void FleetView::OnPayload(const wire::Payload& p) {
  if (const auto* t = std::get_if<wire::Truth>(&p)) {
    const SceneVehicle* sv = scene_.Find(t->vehicle);
    Pose pose;
    if (sv == nullptr || !PoseOfState(sv->model, t->state.data(), t->state.size(), &pose)) return;
    Vehicle& v = vehicles_.at(t->vehicle);
    if (v.truth && t->time_us < v.truth->t_us) return;  // an older one, reordered
    v.truth = Timed{t->time_us, pose};
    ++truths_;
    if (!v.trail_at_us || t->time_us - *v.trail_at_us >= kTrailEveryUs) {
      v.trail.emplace_back(pose.x, pose.y);
      if (v.trail.size() > kTrailPoints) v.trail.pop_front();
      v.trail_at_us = t->time_us;
    }
  } else if (const auto* m = std::get_if<wire::Measurement>(&p)) {
    const auto it = vehicles_.find(m->vehicle);
    if (it == vehicles_.end()) return;
    KeepNewest(it->second.measured, Timed{m->capture_time_us, {m->pose[0], m->pose[1], m->pose[2]}},
               [](const Timed& x) { return x.t_us; }, &measurements_);
  } else if (const auto* sp = std::get_if<wire::StatePlan>(&p)) {
    const auto it = vehicles_.find(sp->vehicle);
    if (it == vehicles_.end()) return;
    KeepNewest(it->second.plan, *sp, [](const wire::StatePlan& x) { return x.plan_start_us; },
               &plans_);
  } else if (const auto* st = std::get_if<wire::NodeStatus>(&p)) {
    const auto it = vehicles_.find(st->vehicle);
    if (it == vehicles_.end()) return;
    KeepNewest(it->second.status, *st, [](const wire::NodeStatus& x) { return x.step_us; },
               &statuses_);
  }
}

json FleetView::Frame(std::int64_t now_us) const {
  json f;
  f["t"] = Round(now_us * 1e-6, 3);
  json vs = json::array();
  std::map<int, Eigen::Vector2d> at;  // true positions
  for (const auto& [id, v] : vehicles_) {
    json j;
    j["id"] = id;
    if (v.truth) {
      j["truth"] = PoseJson(v.truth->pose);
      j["truth_age_s"] = Round((now_us - v.truth->t_us) * 1e-6, 3);
      at[id] = Eigen::Vector2d(v.truth->pose.x, v.truth->pose.y);
    }
    if (v.measured) {
      j["measured"] = PoseJson(v.measured->pose);
      j["measured_age_s"] = Round((now_us - v.measured->t_us) * 1e-6, 3);
    }
    json trail = json::array();
    for (const Eigen::Vector2d& q : v.trail) trail.push_back({Round(q.x(), 3), Round(q.y(), 3)});
    j["trail"] = std::move(trail);
    if (v.plan) {
      json plan = json::array();
      for (const auto& q : v.plan->positions) plan.push_back({Round(q[0], 3), Round(q[1], 3)});
      j["plan"] = std::move(plan);
      j["plan_start_s"] = Round(v.plan->plan_start_us * 1e-6, 3);
    }
    if (v.status) {
      const wire::NodeStatus& s = *v.status;
      json n = json::array();
      for (const wire::NeighbourStatus& e : s.neighbours) {
        n.push_back({{"id", e.vehicle},
                     {"state", ToString(static_cast<NeighbourState>(e.state))},
                     {"age_ms", Round(e.age_ms, 1)}});
      }
      j["status"] = {{"step_s", Round(s.step_us * 1e-6, 3)},
                     {"age_s", Round((now_us - s.step_us) * 1e-6, 3)},
                     {"solve_ms", Round(s.solve_ms, 2)},
                     {"iterations", s.iterations},
                     {"solver", SolveStatusName(s.status)},
                     {"fallback", (s.flags & wire::NodeStatus::kFallback) != 0},
                     {"neutral", (s.flags & wire::NodeStatus::kNeutral) != 0},
                     {"missed", s.missed},
                     {"fallbacks", s.fallbacks},
                     {"measurement_age_ms",
                      s.measurement_age_ms < 0 ? json(nullptr) : json(Round(s.measurement_age_ms, 1))},
                     {"comm_delay_ms",
                      s.comm_delay_ms < 0 ? json(nullptr) : json(Round(s.comm_delay_ms, 3))},
                     {"sync_error_us",
                      s.sync_error_us < 0 ? json(nullptr) : json(Round(s.sync_error_us, 1))},
                     {"neighbours", std::move(n)}};
    }
    vs.push_back(std::move(j));
  }
  f["vehicles"] = std::move(vs);

  json edges = json::array();
  for (const SceneEdge& e : scene_.edges) {
    json j = {{"from", e.from}, {"to", e.to}, {"r", e.r_m}};
    const auto a = at.find(e.from), b = at.find(e.to);
    if (a != at.end() && b != at.end()) {
      const double d = (a->second - b->second).norm();
      j["d"] = Round(d);
      j["error"] = Round(std::abs(d - e.r_m));
    }
    edges.push_back(std::move(j));
  }
  f["edges"] = std::move(edges);

  // The closest pair, and every pair closer than the safety distance.
  double closest = std::numeric_limits<double>::infinity();
  std::pair<int, int> pair{0, 0};
  json collisions = json::array();
  for (auto a = at.begin(); a != at.end(); ++a) {
    for (auto b = std::next(a); b != at.end(); ++b) {
      const double d = (a->second - b->second).norm();
      if (d < closest) closest = d, pair = {a->first, b->first};
      if (d < scene_.safety_m) collisions.push_back({{"a", a->first}, {"b", b->first}, {"d", Round(d)}});
    }
  }
  if (std::isfinite(closest)) {
    f["separation"] = {{"m", Round(closest)}, {"a", pair.first}, {"b", pair.second}};
  }
  f["collisions"] = std::move(collisions);
  // Obstacle clearance: centre to the obstacle's circle (negative inside).
  json clearance = json::array();
  for (const auto& [id, p] : at) {
    double c = std::numeric_limits<double>::infinity();
    for (const ObstacleConfig& o : scene_.obstacles) c = std::min(c, (p - o.center_m).norm() - o.radius_m);
    if (std::isfinite(c)) clearance.push_back({{"id", id}, {"m", Round(c)}});
  }
  f["clearance"] = std::move(clearance);
  return f;
}

}  // namespace drhc::view
