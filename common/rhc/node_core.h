// The node's controller step for one vehicle, socket-free: what a node does
// with the messages it receives and at each step time, with no clock or
// network of its own. The node process (node/node.h) wraps it in sockets and
// the synced clock; the lockstep run (lockstep/fleet.h) drives it in virtual
// time. Times are global µs.
//
// Every δ at t_s = k·δ:
//   1. the state at the plan start (t_s on the fly (18), t_s + δ retarded
//      (17)) from the latest measurement, predicted with the inputs commanded;
//   2. each neighbour's state (FRESH, STALE, LOST) and its prediction;
//   3. the solve; its Command (the input trajectory over global time) and
//      StatePlan (state, planned positions, solve stats) are returned to be
//      sent when the solve ends;
//   4. one CSV row.
// A step that starts more than δ late, or whose solve ends after the next
// step time, is a missed deadline.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "common/config/scenario.h"
#include "common/rhc/neighbours.h"
#include "common/rhc/state_estimate.h"
#include "common/wire/messages.h"

namespace drhc {

// What one step sends: the Command to the actuator, the StatePlan to the
// nodes that have this vehicle as a neighbour, at sent_us.
struct NodeOutput {
  wire::Command command;
  wire::StatePlan plan;
  std::int64_t sent_us = 0;
};

// The per-step CSV columns (x, y, θ, the reference and the state are at the
// plan start t_plan_s).
inline constexpr const char* kNodeLogHeader =
    "t_s,t_plan_s,x,y,theta,ref_x,ref_y,state,measurement_age_ms,solve_ms,iterations,status,"
    "cost,fallback,neutral,u0,u1,actuation,neighbour_ids,neighbour_ages_ms,neighbour_states,"
    "lost_events,missed";

// The model a vehicle's controller and estimator use: nominal, with the
// parameters of its nominal_params file in their place.
template <class Model>
Model NominalModel(const FleetVehicle& v) {
  if constexpr (std::is_same_v<Model, WheeledModel>) {
    return WheeledModel(WithIdentified(WheeledParams{}, v.nominal_params));
  } else if constexpr (std::is_same_v<Model, HovercraftModel>) {
    return HovercraftModel(WithIdentified(HovercraftParams{}, v.nominal_params));
  } else {
    return Model();
  }
}

// How often a node checks its neighbours (NeighbourChanges) between steps,
// µs: a silent neighbour is LOST within 500 ms plus this.
inline constexpr std::int64_t kNeighbourWatchdogUs = 10'000;

template <class Model>
class NodeCore {
 public:
  using State = typename Model::State;
  static constexpr PositionIndex kPos = ModelLayout<Model>::kPos;
  // When the solve of a step ended (global µs), given its result: the clock
  // after the solve in a process, a modeled compute time in lockstep.
  using SendTime = std::function<std::int64_t(const StepResult&)>;

  NodeCore(const Scenario& sc, const FleetVehicle& me, std::ostream* log)
      : me_(me),
        rhc_(sc.rhc),
        sigma_us_(std::llround(sc.rhc.sigma_s * 1e6)),
        period_us_(std::llround(me.controller.period_s * 1e6)),
        table_(me.controller.period_s),
        controller_(NominalModel<Model>(me), me.controller),
        // The radio delivers commands a latency and half a playout frame
        // late, at its rate limit; a simulated vehicle's apply directly.
        estimator_(NominalModel<Model>(me), sc.rhc.delay_compensation,
                   me.simulated ? ActuatorLink{}
                                : ActuatorLink{sc.testbed.radio.latency_s +
                                                   0.5 / sc.testbed.radio.channel.frame_hz,
                                               sc.testbed.radio.channel.rate_limit_v_per_s},
                   // A simulated vehicle's exact state is not filtered; offset-free
                   // it still has d estimated.
                   CameraFilter{(me.state_filter == StateFilter::kKalman && !me.simulated) ||
                                    me.state_filter == StateFilter::kOffsetFree,
                                sc.testbed.vision.camera.sigma_position_m,
                                sc.testbed.vision.camera.sigma_angle_rad,
                                me.state_filter == StateFilter::kOffsetFree}),
        log_(log) {
    if (me.reference) {
      ctx_.reference =
          PositionStateReference(MakeReference(*me.reference), Model::kNx, kPos.x, kPos.y);
    }
    if constexpr (std::is_same_v<Model, AngleModel>) {
      // (33): an angle follower tracks its neighbour's predicted angle minus
      // θ_ij (r_ij of its one edge) with (32)'s cost, instead of formation terms.
      if (!me.neighbours.empty()) {
        ctx_.reference = [this, e = me.neighbours.front()](double t) {
          const auto p =
              table_.PositionAt(e.neighbour, std::llround(t * 1e6), rhc_.prediction, sigma_us_);
          return Eigen::VectorXd(Eigen::Vector2d(0.0, p ? p->x() - e.r_ij_m : 0.0));
        };
      }
    } else {
      for (const FormationEdge& e : me.neighbours) {
        ctx_.neighbours.push_back([this, id = e.neighbour](double t) {
          return table_.PositionAt(id, std::llround(t * 1e6), rhc_.prediction, sigma_us_)
              .value_or(Eigen::Vector2d::Zero());
        });
        ctx_.neighbour_active.push_back(false);
      }
    }
    for (const FleetVehicle& v : sc.vehicles) {
      for (const FormationEdge& e : v.neighbours) {
        if (e.neighbour == me.id) plan_recipients_.push_back(v.id);
      }
    }
    seen_.assign(me.neighbours.size(), NeighbourState::kUnknown);
    if (log_) {
      *log_ << kNodeLogHeader << '\n';
      log_->precision(9);
    }
  }

  // The step context's closures point into this object.
  NodeCore(const NodeCore&) = delete;
  NodeCore& operator=(const NodeCore&) = delete;

  // The vehicles whose cost uses this node's StatePlan.
  const std::vector<int>& plan_recipients() const { return plan_recipients_; }
  std::int64_t period_us() const { return period_us_; }
  std::int64_t steps() const { return steps_; }
  std::int64_t missed() const { return missed_; }
  int lost_events() const { return table_.lost_events(); }
  // Lockstep: log the modeled compute time as solve_ms (the wall time of a
  // virtual-time run says nothing about the run and is not reproducible).
  void LogComputeTimeAsSolveTime() { solve_time_is_compute_ = true; }

  // A camera measurement (ignored for other vehicles and for a simulated one).
  void OnMeasurement(const wire::Measurement& m) {
    if (m.vehicle == me_.id && !me_.simulated) estimator_.OnMeasurement(m);
  }
  // plant_sim's exact state (used only by a simulated vehicle).
  void OnTruth(const wire::Truth& t) {
    if (t.vehicle == me_.id && me_.simulated && static_cast<int>(t.state.size()) == Model::kNx) {
      estimator_.OnExactState(Eigen::Map<const State>(t.state.data()), t.time_us);
    }
  }
  void OnStatePlan(const wire::StatePlan& p, std::int64_t now_us) { table_.OnStatePlan(p, now_us); }

  // Neighbour state changes since the last call, as printable lines.
  std::vector<std::string> NeighbourChanges(std::int64_t now_us) {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < me_.neighbours.size(); ++i) {
      const int id = me_.neighbours[i].neighbour;
      const NeighbourState st = table_.State(id, now_us);
      if (st == seen_[i]) continue;
      seen_[i] = st;
      std::ostringstream line;
      line << "node " << me_.id << ": neighbour " << id << ' ' << ToString(st) << " at t "
           << now_us * 1e-6 << " s (last plan " << table_.age_us(id, now_us) * 1e-3 << " ms ago)";
      out.push_back(line.str());
    }
    return out;
  }

  // The step of t_s, started at started_us. nullopt when there is nothing to
  // send: no measurement yet (closed loop), or a follower without any live
  // neighbour.
  std::optional<NodeOutput> Step(std::int64_t t_s, std::int64_t started_us,
                                 const SendTime& send_time) {
    if (started_us - t_s > period_us_) ++missed_;  // started more than a period late
    const bool retarded = rhc_.actuation == Actuation::kRetarded;
    const std::int64_t t_plan = retarded ? t_s + period_us_ : t_s;
    std::optional<State> x = estimator_.At(t_plan);
    // An open-loop vehicle plays its schedule whether the camera sees it or
    // not (a fan on its bench is never seen): its state is only logged.
    if (!x && me_.schedule) x = State::Zero();
    if (!x) return std::nullopt;
    if (estimator_.offset_free()) controller_.set_input_offset(estimator_.input_offset());
    bool any_neighbour = me_.neighbours.empty();
    std::ostringstream ids, ages, states;
    for (std::size_t i = 0; i < me_.neighbours.size(); ++i) {
      const int id = me_.neighbours[i].neighbour;
      const NeighbourState st = table_.State(id, t_s);
      const bool active = st == NeighbourState::kFresh || st == NeighbourState::kStale;
      if (i < ctx_.neighbour_active.size()) ctx_.neighbour_active[i] = active;
      any_neighbour = any_neighbour || active;
      const char* sep = i ? " " : "";
      ids << sep << id;
      ages << sep << table_.age_us(id, t_s) * 1e-3;
      states << sep << ToString(st);
    }
    if (!any_neighbour) return std::nullopt;
    const StepResult r =
        me_.schedule ? ScheduleStep(t_plan) : controller_.Step(t_plan * 1e-6, *x, ctx_);
    NodeOutput out;
    out.sent_us = send_time(r);
    if (out.sent_us > t_s + period_us_) ++missed_;  // the solve overran the period
    wire::Command& cmd = out.command;
    cmd.vehicle = static_cast<std::uint16_t>(me_.id);
    cmd.start_us = t_plan;
    cmd.dt_us = static_cast<std::uint32_t>(std::llround(r.plan.dt_s * 1e6));
    cmd.num_inputs = Model::kNu;
    const int samples =
        std::min<int>(static_cast<int>(r.plan.inputs.rows()), wire::kMaxPlanSamples);
    for (int k = 0; k < samples; ++k) {
      for (int i = 0; i < Model::kNu; ++i)
        cmd.inputs.push_back(static_cast<float>(r.plan.inputs(k, i)));
    }
    estimator_.OnCommanded(r.plan, std::max(out.sent_us, t_plan) * 1e-6);
    wire::StatePlan& sp = out.plan;
    sp.vehicle = static_cast<std::uint16_t>(me_.id);
    sp.state_time_us = t_plan;
    sp.state.assign(x->data(), x->data() + x->size());
    sp.plan_start_us = t_plan;
    sp.plan_dt_us = cmd.dt_us;
    for (int k = 0;
         k < std::min<int>(static_cast<int>(r.plan.states.rows()), wire::kMaxPlanSamples); ++k) {
      sp.positions.push_back({static_cast<float>(r.plan.states(k, kPos.x)),
                              static_cast<float>(r.plan.states(k, kPos.y))});
    }
    sp.solve_ms = static_cast<float>(r.solve.solve_time_s * 1e3);
    sp.iterations = static_cast<std::uint16_t>(r.solve.iterations);
    sp.status = static_cast<std::uint8_t>(r.solve.status);
    ++steps_;
    if (log_) {
      WriteRow(t_s, t_plan, *x, r, out.sent_us - t_s, ids.str(), ages.str(), states.str());
    }
    return out;
  }

 private:
  // An open-loop vehicle's step: the schedule over the next horizon, sampled
  // as a plan would be (no solve; status success, 0 iterations).
  StepResult ScheduleStep(std::int64_t t_plan) const {
    StepResult r;
    const HorizonConfig& h = me_.controller.horizon;
    r.plan.start_time_s = t_plan * 1e-6;
    r.plan.dt_s = h.horizon_s / h.interpolation_points;
    r.plan.inputs.resize(h.interpolation_points, Model::kNu);
    for (int k = 0; k < h.interpolation_points; ++k) {
      r.plan.inputs.row(k) = me_.schedule->At(r.plan.start_time_s + k * r.plan.dt_s).transpose();
    }
    r.plan.states = Eigen::MatrixXd::Zero(h.interpolation_points + 1, Model::kNx);
    r.solve.status = SolveStatus::kSuccess;
    return r;
  }

  // solve_ms in the log is the step's compute time as the run saw it: the
  // solve's wall time in a process, the modeled one in lockstep.
  void WriteRow(std::int64_t t_s, std::int64_t t_plan, const State& x, const StepResult& r,
                std::int64_t compute_us, const std::string& ids, const std::string& ages,
                const std::string& states) {
    std::ostream& log = *log_;
    log << t_s * 1e-6 << ',' << t_plan * 1e-6 << ',' << x[kPos.x] << ',' << x[kPos.y] << ','
        << x[ModelLayout<Model>::kTheta] << ',';
    if (ctx_.reference) {
      const Eigen::VectorXd ref = ctx_.reference(t_plan * 1e-6);
      log << ref[kPos.x] << ',' << ref[kPos.y];
    } else {
      log << ',';
    }
    log << ',';
    for (int i = 0; i < Model::kNx; ++i) log << (i ? " " : "") << x[i];
    const double solve_ms = solve_time_is_compute_ ? compute_us * 1e-3 : r.solve.solve_time_s * 1e3;
    log << ',' << *estimator_.measurement_age_us(t_s) * 1e-3 << ',' << solve_ms << ','
        << r.solve.iterations << ',' << ToString(r.solve.status) << ',' << r.solve.cost << ','
        << r.fallback << ',' << r.neutral << ',' << r.plan.inputs(0, 0) << ',';
    if (Model::kNu > 1) log << r.plan.inputs(0, 1);
    log << ',' << ToString(rhc_.actuation) << ',' << ids << ',' << ages << ',' << states << ','
        << table_.lost_events() << ',' << missed_ << '\n';
  }

  const FleetVehicle& me_;
  RhcSettings rhc_;
  std::int64_t sigma_us_, period_us_;
  NeighbourTable table_;
  RhcController<Model> controller_;
  StateEstimator<Model> estimator_;
  StepContext ctx_;
  std::vector<int> plan_recipients_;
  std::vector<NeighbourState> seen_;
  std::ostream* log_;
  std::int64_t steps_ = 0, missed_ = 0;
  bool solve_time_is_compute_ = false;
};

}  // namespace drhc
