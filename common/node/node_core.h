// The node application of one vehicle, socket-free: what a node does with the
// messages it receives and at each step time, with no clock or network of
// its own. The node process (node/main.cc, common/app/node_driver.h) wraps it
// in sockets and the synced clock; the lockstep run (common/app/
// lockstep_fleet.h) drives it in virtual time. Times are global µs.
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
// step time, is a missed deadline. A closed-loop step whose measurement is
// older than max_measurement_age_s solves nothing and predicts nothing (its
// cost stays bounded whatever the outage): it commands neutral, shares no
// plan (its neighbours see it go LOST) and logs status not_solved, until
// frames return.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/link/envelope.h"
#include "common/models/actuators.h"
#include "common/node/neighbourhood.h"
#include "common/node/neighbours.h"
#include "common/node/node_config.h"
#include "common/node/state_estimate.h"
#include "common/util/log_file.h"
#include "common/util/quantile_sketch.h"
#include "common/wire/codec.h"
#include "common/wire/messages.h"

namespace drhc {

// What one step sends: the Command to the actuator, the StatePlan to the
// nodes that have this vehicle as a neighbour, at sent_us; and, when the
// scenario has a viewer, the plan and the step's NodeStatus to it (the
// process driver fills in its clock's sync error).
struct NodeOutput {
  wire::Command command;
  wire::StatePlan plan;
  wire::NodeStatus status;
  std::int64_t sent_us = 0;
  bool share_plan = true;  // false: a neutral step without a state to share
};

// The per-step CSV columns (x, y, θ, the reference and the state are at the
// plan start t_plan_s). Per neighbour: neighbour_ages_ms is the time since
// its last plan arrived, neighbour_plan_ages_ms how old that plan was when
// this step's solve started (from the plan's own state time: its delay
// plus its wait for the step; empty for a neighbour never heard).
inline constexpr const char* kNodeLogHeader =
    "t_s,t_plan_s,x,y,theta,ref_x,ref_y,state,measurement_age_ms,solve_ms,iterations,status,"
    "cost,fallback,neutral,u0,u1,actuation,neighbour_ids,neighbour_ages_ms,neighbour_states,"
    "lost_events,missed,neighbour_plan_ages_ms";

// LOG_rx.csv: every StatePlan received, with its one-way delay (send stamp
// to arrival, both global) and the node's clock offset (global − local).
inline constexpr const char* kNodeRxLogHeader = "t_us,from,delay_us,clock_offset_us";

// LOG_plan.csv: every StatePlan the node made, as shared: its start (s), its
// sample spacing (s) and its planned positions "x y x y ..." (m), for the
// viewer's replay.
inline constexpr const char* kNodePlanLogHeader = "t_s,plan_start_s,plan_dt_s,xy";

// What a node did over a run, for its summary (every number with its unit).
struct NodeSummary {
  int vehicle = 0;
  std::int64_t steps = 0, missed = 0, fallbacks = 0, neutral_steps = 0;
  std::int64_t stale_measurement_steps = 0;  // neutral for a too-old measurement
  int lost_events = 0;                     // neighbour FRESH/STALE → LOST
  std::int64_t iterations_total = 0;       // solver iterations, all steps
  int iterations_max = 0;
  // Run-long series, in bounded memory (exact up to 4096 values).
  QuantileSketch solve_ms;            // as logged (measured, or modeled in lockstep)
  QuantileSketch comm_delay_us;       // StatePlans received
  QuantileSketch measurement_age_ms;  // at each step
  // Each live neighbour's plan at each step: solve start − its state time.
  QuantileSketch plan_age_at_use_ms;
  double reference_lag_s = 0.0;            // a governed leader's, at the end
  // (81): the scenario's σ, the (i−1)σ this node's window is shifted by (0
  // unless sigma_shift), and T_SD, for the σ the run measured.
  double sigma_s = 0.0, sigma_shift_s = 0.0, sensor_delay_bound_s = 0.0;
  // fleet.mode neighbourhood: every ε_ij of (25) measured (one per
  // neighbour and step) and how many of them met (27).
  QuantileSketch epsilon, epsilon_positions;  // the latter ε's state part
  std::int64_t check_27_held = 0;
  // StatePlans this node sent to other nodes (not the viewer), and their
  // bytes as unsigned datagrams (wire::DatagramSize).
  std::int64_t plans_sent = 0, plan_bytes_sent = 0;
  std::int64_t repeats_sent = 0;  // rhc.repeat_sends: datagrams sent again
  std::int64_t commands_resent = 0;  // rhc.resend_unplayed: Commands sent again
  // Plans a simulated vehicle's truths showed were not played when due
  // (lost, or late on the link; StateEstimator::NotePlayed).
  int commands_not_played = 0;
};

// How often a node checks its neighbours and measurement (Changes) between steps,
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

  // log: the per-step CSV, rx_log: LOG_rx.csv, plan_log: LOG_plan.csv
  // (headers written here); any may be null.
  NodeCore(NodeConfig cfg, std::ostream* log, std::ostream* rx_log = nullptr,
           std::ostream* plan_log = nullptr)
      : cfg_(std::move(cfg)),
        me_(cfg_.me),
        max_age_us_(std::llround(cfg_.rhc.max_measurement_age_s * 1e6)),
        period_us_(std::llround(me_.controller.period_s * 1e6)),
        lead_us_(std::llround(cfg_.rhc.command_lead_s * 1e6)),
        rest_after_us_(std::isfinite(cfg_.actuator.command_timeout_s)
                           ? std::llround(cfg_.actuator.command_timeout_s * 1e6)
                           : kNoHold),
        table_(me_.controller.period_s),
        controller_(NominalModel<Model>(me_), me_.controller),
        estimator_(NominalModel<Model>(me_), cfg_.rhc.delay_compensation, cfg_.actuator,
                   cfg_.filter),
        log_(log),
        rx_log_(rx_log),
        plan_log_(plan_log) {
    const FleetVehicle& me = me_;
    summary_.vehicle = me.id;
    summary_.sigma_s = cfg_.rhc.sigma_s;
    summary_.sigma_shift_s = me.controller.cost.shift_stages * me.controller.horizon.horizon_s /
                             me.controller.horizon.interpolation_points;
    summary_.sensor_delay_bound_s = cfg_.sensor_delay_bound_s;
    if (me.reference) {
      reference_path_ = MakeReference(*me.reference);
      ctx_.reference = [this, ref = PositionStateReference(reference_path_, Model::kNx, kPos.x,
                                                           kPos.y)](double t) {
        return ref(ReferenceTime(t));
      };
    }
    if constexpr (std::is_same_v<Model, AngleModel>) {
      // (33): an angle follower tracks its neighbour's predicted angle minus
      // θ_ij (r_ij of its one edge) with (32)'s cost, instead of formation terms.
      if (!me.neighbours.empty()) {
        ctx_.reference = [this, e = me.neighbours.front()](double t) {
          const auto p =
              table_.PositionAt(e.neighbour, std::llround(t * 1e6), cfg_.rhc.prediction);
          return ReferenceState(Eigen::Vector2d(0.0, p ? p->x() - e.r_ij_m : 0.0));
        };
      }
    } else {
      for (const FormationEdge& e : me.neighbours) {
        ctx_.neighbours.push_back([this, id = e.neighbour](double t) {
          return table_.PositionAt(id, std::llround(t * 1e6), cfg_.rhc.prediction)
              .value_or(Eigen::Vector2d::Zero());
        });
      }
    }
    // Per neighbour, whether it is FRESH or STALE this step: the formation
    // terms' switch, and the neighbourhood's (the angle model's too).
    ctx_.neighbour_active.assign(me.neighbours.size(), false);
    seen_.assign(me.neighbours.size(), NeighbourState::kUnknown);
    if (!cfg_.neighbourhood.empty() && !me.schedule) {
      joint_ = std::make_unique<NeighbourhoodSolver<Model>>(me, cfg_.neighbourhood,
                                                            cfg_.rhc.neighbourhood_prior_weight);
    }
    if (log_) {
      LogHeader(*log_, kNodeLogHeader);
      log_->precision(9);
    }
    if (rx_log_) LogHeader(*rx_log_, kNodeRxLogHeader);
    if (plan_log_) {
      LogHeader(*plan_log_, kNodePlanLogHeader);
      plan_log_->precision(6);
    }
  }

  // The step context's closures point into this object.
  NodeCore(const NodeCore&) = delete;
  NodeCore& operator=(const NodeCore&) = delete;

  // The vehicles whose cost uses this node's StatePlan.
  const std::vector<int>& plan_recipients() const { return cfg_.plan_recipients; }
  const FleetVehicle& vehicle() const { return me_; }
  std::int64_t period_us() const { return period_us_; }
  std::int64_t steps() const { return steps_; }
  std::int64_t missed() const { return missed_; }
  int lost_events() const { return table_.lost_events(); }
  NodeSummary summary() const {
    NodeSummary s = summary_;
    s.steps = steps_;
    s.missed = missed_;
    s.lost_events = table_.lost_events();
    s.commands_not_played = estimator_.plans_not_played();
    return s;
  }
  // Lockstep: log the modeled compute time as solve_ms (the wall time of a
  // virtual-time run says nothing about the run and is not reproducible).
  void LogComputeTimeAsSolveTime() { solve_time_is_compute_ = true; }

  // Any message, as it arrived: camera frames, plant truth, neighbours'
  // plans (each logged in LOG_rx.csv); everything else is not for a node.
  void OnMessage(const Arrival& a) {
    if (const auto* m = std::get_if<wire::Measurement>(&a.payload)) {
      // A camera frame: ignored for other vehicles and for a simulated one.
      if (m->vehicle == me_.id && !me_.simulated) estimator_.OnMeasurement(*m);
    } else if (const auto* t = std::get_if<wire::Truth>(&a.payload)) {
      // plant_sim's exact state: used only by a simulated vehicle.
      if (t->vehicle == me_.id && me_.simulated && static_cast<int>(t->state.size()) == Model::kNx) {
        estimator_.OnExactState(Eigen::Map<const State>(t->state.data()), t->time_us, t->played,
                                t->command_start_us);
      }
    } else if (const auto* r = std::get_if<wire::Actuation>(&a.payload)) {
      // radio_bridge's report of what it played (report_played): only from
      // the radio, for a radio-driven vehicle.
      if (r->vehicle == me_.id && !me_.simulated && a.from == Party::Radio()) {
        estimator_.OnPlayedReport(r->time_us, r->played, r->command_start_us);
      }
    } else if (const auto* p = std::get_if<wire::StatePlan>(&a.payload)) {
      table_.OnStatePlan(*p, a.now_us);
      const std::int64_t delay_us = a.now_us - a.sent_us;
      summary_.comm_delay_us.Add(static_cast<double>(delay_us));
      max_delay_since_step_us_ = std::max(max_delay_since_step_us_, delay_us);
      if (rx_log_) {
        *rx_log_ << a.now_us << ',' << p->vehicle << ',' << delay_us << ',' << a.clock_offset_us
                 << '\n';
      }
    }
  }
  // Where a step's output goes: the Command to the radio (to plant_sim for a
  // simulated vehicle), the StatePlan to every node that uses it.
  Outbox Route(const NodeOutput& out) const {
    Outbox box;
    box.push_back({Actuator(), out.sent_us, out.command});
    if (cfg_.to_viewer) box.push_back({Party::Viewer(), out.sent_us, out.status});
    if (!out.share_plan) return box;
    for (const int to : cfg_.plan_recipients) box.push_back({Party::Node(to), out.sent_us, out.plan});
    if (cfg_.to_viewer) box.push_back({Party::Viewer(), out.sent_us, out.plan});
    return box;
  }

  // Neighbour state changes, and the measurement going too old or coming
  // back, since the last call, as printable lines.
  std::vector<std::string> Changes(std::int64_t now_us) {
    std::vector<std::string> out;
    if (!rejoin_note_.empty()) out.push_back(std::exchange(rejoin_note_, {}));
    if (const bool stale = MeasurementTooOld(now_us); stale != reported_stale_) {
      reported_stale_ = stale;
      std::ostringstream line;
      line << "node " << me_.id << ": measurement "
           << (stale ? "older than the limit: neutral until frames return"
                     : "fresh again: planning")
           << " at t " << now_us * 1e-6 << " s (age "
           << estimator_.measurement_age_us(now_us).value_or(0) * 1e-3 << " ms, limit "
           << max_age_us_ * 1e-3 << " ms)";
      out.push_back(line.str());
    }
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

  // Where the step of t_s plans from: its start time (t_s, or t_s + δ
  // retarded) and the state there, as Step uses them; nullopt without a
  // measurement yet.
  std::int64_t PlanStart(std::int64_t t_s) const {
    return cfg_.rhc.actuation == Actuation::kRetarded ? t_s + period_us_ : t_s + lead_us_;
  }
  std::optional<State> PlanStartState(std::int64_t t_s) const {
    return MeasurementTooOld(t_s) ? estimator_.Measured() : estimator_.At(PlanStart(t_s));
  }

  // The step of t_s, started at started_us. nullopt when there is nothing to
  // send: no measurement yet (closed loop), or a follower without any live
  // neighbour (with separation on: neutral, and its plan of standing still).
  std::optional<NodeOutput> Step(std::int64_t t_s, std::int64_t started_us,
                                 const SendTime& send_time) {
    return Step(t_s, started_us, send_time, nullptr);
  }
  // The same with the plan solved elsewhere (the centralized controller's
  // joint solve): solved(t_plan_s, x, out) writes the step's result in
  // place of the node's own controller.
  using Solved = std::function<void(double t_plan_s, const State& x, StepResult* out)>;
  std::optional<NodeOutput> Step(std::int64_t t_s, std::int64_t started_us,
                                 const SendTime& send_time, const Solved& solved) {
    if (started_us - t_s > period_us_) ++missed_;  // started more than a period late
    const std::int64_t t_plan = PlanStart(t_s);
    const bool too_old = MeasurementTooOld(t_s);
    std::optional<State> x = PlanStartState(t_s);
    // An open-loop vehicle plays its schedule whether the camera sees it or
    // not (a fan on its bench is never seen): its state is only logged.
    if (!x && me_.schedule) x = State::Zero();
    if (!x) return std::nullopt;
    if (estimator_.offset_free()) {
      controller_.set_input_offset(estimator_.input_offset());
      if (joint_) joint_->set_input_offset(estimator_.input_offset());
    }
    bool any_neighbour = me_.neighbours.empty();
    std::ostringstream ids, ages, states, plan_ages;
    neighbour_status_.clear();
    for (std::size_t i = 0; i < me_.neighbours.size(); ++i) {
      const int id = me_.neighbours[i].neighbour;
      const NeighbourState st = table_.State(id, t_s);
      const bool active = st == NeighbourState::kFresh || st == NeighbourState::kStale;
      ctx_.neighbour_active[i] = active;
      any_neighbour = any_neighbour || active;
      const char* sep = i ? " " : "";
      const double age_ms = table_.age_us(id, t_s) * 1e-3;
      ids << sep << id;
      ages << sep << age_ms;
      states << sep << ToString(st);
      if (cfg_.to_viewer && i < static_cast<std::size_t>(wire::kMaxStatusNeighbours)) {
        neighbour_status_.push_back(
            {static_cast<std::uint16_t>(id), static_cast<std::uint8_t>(st),
             static_cast<float>(std::clamp(age_ms, 0.0, double{wire::kMaxStatusAgeMs}))});
      }
      plan_ages << sep;
      if (const auto plan_t = table_.plan_time_us(id)) {
        const double plan_age_ms = (started_us - *plan_t) * 1e-3;
        plan_ages << plan_age_ms;
        if (active) summary_.plan_age_at_use_ms.Add(plan_age_ms);
      }
    }
    // A follower with no live neighbour yet has nothing to plan from. With
    // separation on it still tells the others where it stands (neutral, at
    // rest), so that no vehicle plans through it before its first plan; and
    // a node's first step that has heard none of the vehicles it keeps
    // apart from only does that too (UnheardOfAll), so its first plan, a
    // period later, sees where they stand.
    const bool waiting = (!any_neighbour || UnheardOfAll()) && !too_old;
    if (waiting && !(cfg_.rhc.separation_m > 0)) return std::nullopt;
    if (cfg_.rhc.separation_m > 0) ChooseOthers(t_s, t_plan, *x);
    RejoinIfLate(t_s, *x);
    if (cfg_.rhc.leader_governor_m > 0 && me_.reference && !too_old) Govern(t_s, t_plan, *x);
    if (me_.schedule) {
      step_ = ScheduleStep(t_plan);
    } else if (waiting || too_old) {
      controller_.Neutral(t_plan * 1e-6, *x, &step_);
      if (too_old) ++summary_.stale_measurement_steps;
    } else if (solved) {
      solved(t_plan * 1e-6, *x, &step_);
    } else if (joint_) {
      mismatch_.clear();
      joint_->Step(t_plan * 1e-6, *x, table_, ctx_.neighbour_active, &step_, &mismatch_);
      for (const MismatchSample& m : mismatch_) {
        summary_.epsilon.Add(m.epsilon);
        summary_.epsilon_positions.Add(m.epsilon_positions);
        summary_.check_27_held += m.held() ? 1 : 0;
      }
    } else {
      controller_.Step(t_plan * 1e-6, *x, ctx_, &step_);  // reuses step_'s buffers
    }
    const StepResult& r = step_;
    NodeOutput out;
    out.sent_us = send_time(r);
    out.share_plan = !too_old;
    if (out.sent_us > t_s + period_us_) ++missed_;  // the solve overran the period
    wire::Command& cmd = out.command;
    cmd.vehicle = static_cast<std::uint16_t>(me_.id);
    cmd.start_us = t_plan;
    cmd.dt_us = static_cast<std::uint32_t>(std::llround(r.plan.dt_s * 1e6));
    cmd.num_inputs = Model::kNu;
    const int samples =
        std::min<int>(static_cast<int>(r.plan.inputs.rows()), wire::kMaxPlanSamples);
    for (int k = 0; k < samples; ++k) {
      for (int i = 0; i < Model::kNu; ++i) {
        const double u = r.plan.inputs(k, i);
        cmd.inputs.push_back(static_cast<float>(me_.fan_maps ? fans_[i].VoltageFor(u) : u));
      }
    }
    estimator_.OnCommanded(r.plan, std::max(out.sent_us, t_plan) * 1e-6, out.sent_us * 1e-6);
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
    if (cfg_.share_inputs) {  // the same samples as the Command's (before any fan map)
      sp.num_inputs = Model::kNu;
      for (int k = 0; k < samples; ++k) {
        for (int i = 0; i < Model::kNu; ++i) sp.inputs.push_back(static_cast<float>(r.plan.inputs(k, i)));
      }
    }
    ++steps_;
    const std::int64_t compute_us = out.sent_us - t_s;
    summary_.solve_ms.Add(solve_time_is_compute_ ? compute_us * 1e-3
                                                 : r.solve.solve_time_s * 1e3);
    summary_.iterations_total += r.solve.iterations;
    summary_.iterations_max = std::max(summary_.iterations_max, r.solve.iterations);
    summary_.fallbacks += r.fallback ? 1 : 0;
    summary_.neutral_steps += r.neutral ? 1 : 0;
    if (const auto age = estimator_.measurement_age_us(t_s)) {
      summary_.measurement_age_ms.Add(*age * 1e-3);
    }
    if (log_) {
      WriteRow(t_s, t_plan, *x, r, compute_us, ids.str(), ages.str(), states.str(), plan_ages.str());
    }
    if (plan_log_ && out.share_plan) WritePlanRow(t_s, sp);
    if (out.share_plan && !cfg_.plan_recipients.empty()) {
      const auto n = static_cast<std::int64_t>(cfg_.plan_recipients.size());
      summary_.plans_sent += n;
      summary_.plan_bytes_sent += n * static_cast<std::int64_t>(wire::DatagramSize(sp));
    }
    if (cfg_.to_viewer) out.status = Status(t_s, r, compute_us);
    max_delay_since_step_us_ = -1;
    if (cfg_.rhc.repeat_sends) repeat_ = Repeat{out.sent_us + period_us_ / 4, out};
    if (cfg_.rhc.resend_unplayed) resend_ = Resend{out.command, 0};
    return out;
  }
  // The repeat of the last step's Command and StatePlans (rhc.repeat_sends;
  // not what goes to the viewer), once due: a quarter period after they
  // were sent. The drivers ask every kNeighbourWatchdogUs.
  // The same call sends the last step's Command again while the vehicle's
  // word shows it never played (rhc.resend_unplayed), once the repeat, if
  // any, has gone.
  Outbox RepeatDue(std::int64_t now_us) {
    Outbox box;
    if (resend_ && !repeat_ && resend_->sent < kMaxResendsPerStep &&
        estimator_.ShownNotPlayed(resend_->command.start_us)) {
      box.push_back({Actuator(), now_us, resend_->command});
      ++resend_->sent;
      ++summary_.commands_resent;
    }
    if (!repeat_ || now_us < repeat_->due_us) return box;
    repeat_->output.sent_us = now_us;
    for (Envelope& e : Route(repeat_->output)) {
      if (e.to != Party::Viewer()) box.push_back(std::move(e));
    }
    repeat_.reset();
    summary_.repeats_sent += static_cast<std::int64_t>(box.size());
    return box;
  }

  // The reference rejoin (RhcSettings::rejoin_ramp_s), decided once, at the
  // first step with a state (t_s) or before it (the centralized controller's
  // solve ahead): a leader whose first step comes later than kRejoinAfterUs,
  // farther than kRejoinGapM from its reference then, reads its reference
  // from the point nearest x (searched over the last kRejoinSearchS), ramped
  // up from rest. One still on its way (a node restarted while its vehicle
  // played the last plan it was sent) goes on as it was.
  static constexpr std::int64_t kRejoinAfterUs = 500'000;
  static constexpr double kRejoinGapM = 0.1;
  static constexpr double kRejoinSearchS = 10.0;
  void RejoinIfLate(std::int64_t t_s, const State& x) {
    if (rejoin_decided_) return;
    rejoin_decided_ = true;
    if (!me_.reference || !(cfg_.rhc.rejoin_ramp_s > 0) || t_s < kRejoinAfterUs) return;
    const double t1 = PlanStart(t_s) * 1e-6;
    const Eigen::Vector2d p(x[kPos.x], x[kPos.y]);
    if ((p - reference_path_(t1)).norm() <= kRejoinGapM) return;
    const double tau0 =
        NearestReferenceTime(reference_path_, p, std::max(0.0, t1 - kRejoinSearchS), t1);
    rejoin_ = ReferenceRejoin{t1, tau0, cfg_.rhc.rejoin_ramp_s};
    summary_.reference_lag_s = rejoin_->lag_s();
    std::ostringstream line;
    line << "node " << me_.id << ": first step at t " << t_s * 1e-6
         << " s: rejoins its reference at tau " << tau0 << " s, ramped over "
         << rejoin_->ramp_s << " s";
    rejoin_note_ = line.str();
  }
  // The reference x_D at t (s), as this node's controller reads it (at τ,
  // with the governor or a rejoin).
  ReferenceState ReferenceAt(double t) const { return ctx_.reference(t); }
  bool has_reference() const { return static_cast<bool>(ctx_.reference); }

  // Where the last step's separation term took vehicle id to be at t_us
  // (global µs), or nullopt if it did not keep apart from it.
  std::optional<Eigen::Vector2d> KeptApartAt(int id, std::int64_t t_us) const {
    for (const Candidate& c : candidates_) {
      if (c.id == id) return PositionOf(c, t_us);
    }
    return std::nullopt;
  }

 private:
  // Where Commands go: the plant plays a simulated vehicle's, the radio the rest.
  Party Actuator() const { return me_.simulated ? Party::Plant() : Party::Radio(); }
  // The separation term's vehicles this step: every other vehicle heard
  // from (FRESH, STALE or LOST) whose plan, held where it came to rest if it
  // fell silent, comes within separation_radius_m of this one's own last
  // plan at the same times over the term's window (separation_horizon_s; of
  // where it stands, before its first plan), nearest first, at most
  // separation_slots of them. Ranked by where this vehicle stands instead,
  // the vehicles standing beside it in a lattice took every slot from one
  // driving at it from farther off (from (77)'s start a lattice of 24 came
  // within 0.42 cm); ranked over the whole horizon, by where plans' ends
  // meet, a lattice of 48 lost the slots of the vehicles beside it
  // (docs/scale.md).
  void ChooseOthers(std::int64_t t_s, std::int64_t t_plan, const State& x) {
    const Eigen::Vector2d me(x[kPos.x], x[kPos.y]);
    const ControllerConfig& c = me_.controller;
    const std::int64_t window_us =
        std::llround(c.cost.SeparationWindowS(c.horizon.horizon_s) * 1e6);
    candidates_.clear();
    table_.ForEachKnown([&](int id) {
      if (id == me_.id) return;
      if (cfg_.rhc.separation_in_fleet_order &&
          std::find(cfg_.separation_ahead.begin(), cfg_.separation_ahead.end(), id) ==
              cfg_.separation_ahead.end()) {
        return;  // it yields to us, not we to it
      }
      // A vehicle silent for longer than T_cmd (STALE or LOST: its node may
      // have died or frozen) has come to rest: it is held where its last plan
      // put it then, not driven on along that plan, and stays an obstacle.
      table_.State(id, t_s);  // counts its LOST event, if it is one
      const std::int64_t plan_us = *table_.plan_time_us(id);  // known: it sent a plan
      const bool silent = t_s - plan_us > rest_after_us_;
      Candidate c{std::numeric_limits<double>::infinity(), id,
                  silent ? plan_us + rest_after_us_ : kNoHold};
      for (int k = 0; k <= 10; ++k) {  // both plans every tenth of the window
        const std::int64_t t = t_plan + k * window_us / 10;
        if (const auto q = PositionOf(c, t)) {
          c.closest_m = std::min(c.closest_m, (*q - SelfAt(t * 1e-6, me)).norm());
        }
      }
      if (c.closest_m <= cfg_.rhc.separation_radius_m) candidates_.push_back(c);
    });
    std::sort(candidates_.begin(), candidates_.end());
    if (static_cast<int>(candidates_.size()) > cfg_.rhc.separation_slots) {
      candidates_.resize(cfg_.rhc.separation_slots);
    }
    ctx_.others.clear();
    ctx_.others_first.clear();
    for (std::size_t k = 0; k < candidates_.size(); ++k) {
      ctx_.others.push_back([this, k](double t) {
        return PositionOf(candidates_[k], std::llround(t * 1e6))
            .value_or(Eigen::Vector2d(1e9, 1e9));
      });
      ctx_.others_first.push_back(me_.id < candidates_[k].id);
    }
    // The half-planes' own side: the plan this node shared last step (the
    // one its neighbours hold of it), or where it stands before any.
    ctx_.self_last_plan = [this, me](double t) { return SelfAt(t, me); };
  }

  // True once per life, at the first step that would plan (a follower's
  // first with a live neighbour), if separation is on and none of the
  // vehicles this node keeps apart from has been heard yet.
  // Every node's first step comes before any other plan has arrived: a
  // leader's first plan from (77)'s start then reversed blind into the
  // followers standing behind it (wheeled_formation_6: 4.1 cm from vehicle
  // 2 at 0.23 s). One period of standing still is the price; bounded to
  // that one step, so a fleet whose others never speak still moves.
  bool UnheardOfAll() {
    if (looked_around_ || !(cfg_.rhc.separation_m > 0)) return false;
    looked_around_ = true;
    const std::vector<int>& from =
        cfg_.rhc.separation_in_fleet_order ? cfg_.separation_ahead : cfg_.plan_recipients;
    if (from.empty()) return false;
    for (const int id : from) {
      if (table_.plan_time_us(id)) return false;
    }
    return true;
  }

  // Where this vehicle's last shared plan puts it at t (s), or `now` before
  // its first plan. Past the plan's end it goes on as the others predict it
  // (Plan::PositionAt); held there instead, a pair's two half-planes would
  // differ over the plan's tail.
  Eigen::Vector2d SelfAt(double t, const Eigen::Vector2d& now) const {
    return step_.plan.empty() ? now : step_.plan.PositionAt(t, kPos.x, kPos.y);
  }

  // The leader's reference governor (RhcSettings::leader_governor_m): the
  // mean error of its followers' edges to it, from their latest shared
  // states, slows its reference for the next period.
  void Govern(std::int64_t t_s, std::int64_t t_plan, const State& x) {
    const Eigen::Vector2d me(x[kPos.x], x[kPos.y]);
    double sum = 0.0;
    int n = 0;
    for (const FormationEdge& f : cfg_.followers) {
      const NeighbourState st = table_.State(f.neighbour, t_s);
      if (st != NeighbourState::kFresh && st != NeighbourState::kStale) continue;
      const auto q = table_.PositionAt(f.neighbour, t_plan, cfg_.rhc.prediction);
      if (!q) continue;
      sum += std::abs((*q - me).norm() - f.r_ij_m);
      ++n;
    }
    const double error = n ? sum / n : 0.0;
    const double t = t_plan * 1e-6;
    if (!governed_) {
      tau_s_ = rejoin_ ? rejoin_->TimeAt(t) : t;
      governed_ = true;
    } else {
      tau_s_ += rate_ * (t - gov_t_s_);  // τ at this plan start, at the last rate
    }
    gov_t_s_ = t;
    rate_ = 1.0 / (1.0 + error / cfg_.rhc.leader_governor_m);
    summary_.reference_lag_s = t - tau_s_;
  }

  // The step's NodeStatus for the viewer (sync error 0: the driver's).
  wire::NodeStatus Status(std::int64_t t_s, const StepResult& r, std::int64_t compute_us) const {
    wire::NodeStatus s;
    s.vehicle = static_cast<std::uint16_t>(me_.id);
    s.step_us = t_s;
    s.solve_ms = static_cast<float>(solve_time_is_compute_ ? compute_us * 1e-3
                                                           : r.solve.solve_time_s * 1e3);
    s.iterations = static_cast<std::uint16_t>(std::clamp(r.solve.iterations, 0, 65535));
    s.status = static_cast<std::uint8_t>(r.solve.status);
    s.flags = static_cast<std::uint8_t>((r.fallback ? wire::NodeStatus::kFallback : 0) |
                                        (r.neutral ? wire::NodeStatus::kNeutral : 0));
    s.missed = static_cast<std::uint32_t>(missed_);
    s.fallbacks = static_cast<std::uint32_t>(summary_.fallbacks);
    if (const auto age = estimator_.measurement_age_us(t_s)) {
      s.measurement_age_ms = std::min(static_cast<float>(*age * 1e-3), wire::kMaxStatusAgeMs);
    }
    if (max_delay_since_step_us_ >= 0) {
      s.comm_delay_ms =
          std::min(static_cast<float>(max_delay_since_step_us_ * 1e-3), wire::kMaxStatusAgeMs);
    }
    s.neighbours = neighbour_status_;  // as the step saw them
    return s;
  }

  void WritePlanRow(std::int64_t t_s, const wire::StatePlan& sp) {
    std::ostream& log = *plan_log_;
    log << t_s * 1e-6 << ',' << sp.plan_start_us * 1e-6 << ',' << sp.plan_dt_us * 1e-6 << ',';
    for (std::size_t k = 0; k < sp.positions.size(); ++k) {
      log << (k ? " " : "") << sp.positions[k][0] << ' ' << sp.positions[k][1];
    }
    log << '\n';
  }

  // A closed-loop vehicle's measurement is older than the limit (an
  // open-loop one plays its schedule regardless).
  bool MeasurementTooOld(std::int64_t now_us) const {
    if (me_.schedule) return false;
    const auto age = estimator_.measurement_age_us(now_us);
    return age && *age > max_age_us_;
  }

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
                const std::string& states, const std::string& plan_ages) {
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
    // Empty before the first measurement (an open-loop vehicle steps without
    // one; a bench fan is never seen).
    log << ',';
    if (const auto age = estimator_.measurement_age_us(t_s)) log << *age * 1e-3;
    log << ',' << solve_ms << ','
        << r.solve.iterations << ',' << ToString(r.solve.status) << ',' << r.solve.cost << ','
        << r.fallback << ',' << r.neutral << ',' << r.plan.inputs(0, 0) << ',';
    if (Model::kNu > 1) log << r.plan.inputs(0, 1);
    log << ',' << ToString(cfg_.rhc.actuation) << ',' << ids << ',' << ages << ',' << states << ','
        << table_.lost_events() << ',' << missed_ << ',' << plan_ages << '\n';
  }

  const NodeConfig cfg_;
  const FleetVehicle& me_;
  std::int64_t max_age_us_, period_us_;
  std::int64_t lead_us_;  // rhc.command_lead_s, µs
  // T_cmd (cfg_.actuator.command_timeout_s), µs; kNoHold: no timeout, so a
  // silent vehicle is never taken to have come to rest.
  std::int64_t rest_after_us_;
  // actuator_model: fan_maps: [main, tail] by the input order, nominal maps.
  std::array<Actuators::Fan, 2> fans_{Actuators::MainFan(), Actuators::TailFan()};
  NeighbourTable table_;
  RhcController<Model> controller_;
  // fleet.mode neighbourhood (a node with neighbours): the joint solve of
  // its neighbourhood in place of controller_, and its ε this step.
  std::unique_ptr<NeighbourhoodSolver<Model>> joint_;
  std::vector<MismatchSample> mismatch_;
  StepResult step_;  // the last step's result; its plan and solution buffers are reused
  StateEstimator<Model> estimator_;
  StepContext ctx_;
  std::vector<NeighbourState> seen_;
  // ChooseOthers' vehicles to keep apart from, nearest first: the closest
  // their plan comes (m), and the time they are held at (kNoHold: none).
  struct Candidate {
    double closest_m;
    int id;
    std::int64_t hold_us;
    bool operator<(const Candidate& o) const {
      return closest_m < o.closest_m || (closest_m == o.closest_m && id < o.id);
    }
  };
  static constexpr std::int64_t kNoHold = std::numeric_limits<std::int64_t>::max();
  std::vector<Candidate> candidates_;
  // Where the separation term takes candidate c to be at t_us (global µs):
  // along its last plan, held from hold_us on.
  std::optional<Eigen::Vector2d> PositionOf(const Candidate& c, std::int64_t t_us) const {
    return table_.PositionAt(c.id, std::min(t_us, c.hold_us), cfg_.rhc.prediction);
  }
  // The governed reference's clock (Govern): τ at the last plan start, the
  // plan start, and τ's rate since.
  bool governed_ = false;
  double tau_s_ = 0.0, gov_t_s_ = 0.0, rate_ = 1.0;
  PositionReference reference_path_;  // a leader's reference, at its own time
  bool rejoin_decided_ = false;       // RejoinIfLate has looked
  std::optional<ReferenceRejoin> rejoin_;
  std::string rejoin_note_;  // for Changes, once
  // The time τ the reference is read at for t (s): the governor's, else the
  // rejoin's, else t.
  double ReferenceTime(double t) const {
    if (governed_) return tau_s_ + rate_ * (t - gov_t_s_);
    return rejoin_ ? rejoin_->TimeAt(t) : t;
  }
  std::ostream *log_, *rx_log_, *plan_log_;
  NodeSummary summary_;
  std::int64_t max_delay_since_step_us_ = -1;  // of the StatePlans since the last step
  struct Repeat {
    std::int64_t due_us;
    NodeOutput output;
  };
  std::optional<Repeat> repeat_;  // the last step's sends, until repeated
  // rhc.resend_unplayed: the last step's Command, and how often it went again.
  struct Resend {
    wire::Command command;
    int sent = 0;
  };
  std::optional<Resend> resend_;
  static constexpr int kMaxResendsPerStep = 3;
  std::vector<wire::NeighbourStatus> neighbour_status_;  // this step's, for Status (viewer only)
  std::int64_t steps_ = 0, missed_ = 0;
  bool looked_around_ = false;  // UnheardOfAll has been asked
  bool solve_time_is_compute_ = false;
  bool reported_stale_ = false;  // Changes: the measurement was too old
};

}  // namespace drhc
