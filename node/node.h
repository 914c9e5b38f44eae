// The node's run loop for one vehicle model: sockets, clock and log around
// the socket-free parts (StateEstimator, NeighbourTable, RhcController).
//
// Every δ at t_s = k·δ in global time:
//   1. the state at the plan start (t_s on the fly (18), t_s + δ retarded
//      (17)) from the latest measurement, predicted with the inputs commanded;
//   2. each neighbour's state (FRESH, STALE, LOST) and its prediction;
//   3. the solve; its Command goes to the radio (to plant_sim for a simulated
//      vehicle) as soon as it ends, its StatePlan to every node that has it
//      as a neighbour;
//   4. one CSV row.
// Steps run from global t = 0 on (before it, the node only syncs).
// A step that starts more than δ late, or whose solve ends after the next
// step time, is a missed deadline (counted, printed at exit).
#pragma once

#include <fstream>
#include <iostream>
#include <sstream>

#include "common/config/scenario.h"
#include "common/config/synced_process.h"
#include "common/rhc/state_estimate.h"

namespace drhc {

struct NodeOptions {
  double duration_s = 0.0;  // 0: until SIGINT/SIGTERM
  std::string log_path = "node.csv";
  // Global time (s) at which the node stops: the scenario's end when the
  // clock master counts experiment time from 0 (clock_master --zero-in).
  std::optional<double> end_s;
};

template <class Model>
int RunNode(const Scenario& sc, const FleetVehicle& me, const NodeOptions& opt) {
  using State = typename Model::State;
  constexpr PositionIndex kPos = ModelLayout<Model>::kPos;
  const TestbedConfig& cfg = sc.testbed;
  const std::string& bind = cfg.vision.nodes.at(me.id);  // LoadScenario checked it exists
  SyncedProcess process(cfg, bind, static_cast<std::uint16_t>(me.id));
  net::EventLoop& loop = process.loop;
  net::UdpEndpoint& ep = process.ep;
  net::SyncedClock& clock = process.clock;
  // A simulated vehicle's inputs go straight to the plant.
  const net::udp::endpoint actuator =
      net::ParseEndpoint(me.simulated ? cfg.plant.address : cfg.radio.address);
  std::vector<net::udp::endpoint> others;  // the nodes whose cost uses our StatePlan
  for (const FleetVehicle& v : sc.vehicles) {
    for (const FormationEdge& e : v.neighbours) {
      if (e.neighbour == me.id) {
        others.push_back(net::ParseEndpoint(cfg.vision.nodes.at(v.id)));
        break;
      }
    }
  }

  const ControllerConfig& cc = me.controller;
  const NeighbourPrediction mode = sc.rhc.prediction;
  const auto sigma_us = static_cast<std::int64_t>(std::llround(sc.rhc.sigma_s * 1e6));
  NeighbourTable table(cc.period_s);
  StepContext ctx;
  if (me.reference) {
    ctx.reference =
        PositionStateReference(MakeReference(*me.reference), Model::kNx, kPos.x, kPos.y);
  }
  for (const FormationEdge& e : me.neighbours) {
    ctx.neighbours.push_back([&table, id = e.neighbour, mode, sigma_us](double t) {
      return table.PositionAt(id, static_cast<std::int64_t>(std::llround(t * 1e6)), mode, sigma_us)
          .value_or(Eigen::Vector2d::Zero());
    });
    ctx.neighbour_active.push_back(false);
  }
  RhcController<Model> controller{Model(), cc};
  // The radio delivers commands a latency and half a playout frame late, at
  // its rate limit; a simulated vehicle's are applied directly.
  const ActuatorLink link =
      me.simulated ? ActuatorLink{}
                   : ActuatorLink{cfg.radio.latency_s + 0.5 / cfg.radio.channel.frame_hz,
                                  cfg.radio.channel.rate_limit_v_per_s};
  StateEstimator<Model> estimator(Model(), sc.rhc.delay_compensation, link);

  std::ofstream log(opt.log_path);
  if (!log) throw std::runtime_error("cannot write the log " + opt.log_path);
  // x, y, θ, the reference and the state are at the plan start t_plan_s
  // (t_s on the fly, t_s + δ retarded).
  log << "t_s,t_plan_s,x,y,theta,ref_x,ref_y,state,measurement_age_ms,solve_ms,iterations,status,"
         "cost,"
         "fallback,neutral,u0,u1,actuation,neighbour_ids,neighbour_ages_ms,neighbour_states,"
         "lost_events,missed\n";
  log.precision(9);
  ep.Start([&](const wire::Message& m, const net::udp::endpoint&, std::int64_t rx) {
    if (clock.Handle(m, rx)) return;
    if (const auto* meas = std::get_if<wire::Measurement>(&m.payload)) {
      if (meas->vehicle == me.id && !me.simulated) estimator.OnMeasurement(*meas);
    } else if (const auto* truth = std::get_if<wire::Truth>(&m.payload)) {
      if (truth->vehicle == me.id && me.simulated &&
          static_cast<int>(truth->state.size()) == Model::kNx) {
        estimator.OnExactState(Eigen::Map<const State>(truth->state.data()), truth->time_us);
      }
    } else if (const auto* plan = std::get_if<wire::StatePlan>(&m.payload)) {
      if (const auto now = clock.ToGlobal(rx)) table.OnStatePlan(*plan, *now);
    }
  });
  const auto period_us = static_cast<std::int64_t>(std::llround(cc.period_s * 1e6));
  const bool retarded = sc.rhc.actuation == Actuation::kRetarded;
  std::optional<std::int64_t> next_step;
  std::int64_t steps = 0, missed = 0;
  // Neighbour watchdog: state changes are printed as they happen (10 ms
  // resolution), not only at step times.
  std::vector<NeighbourState> seen(me.neighbours.size(), NeighbourState::kUnknown);
  loop.Every(std::chrono::milliseconds(10), [&] {
    const auto now = clock.GlobalNow();
    if (!now) return;
    for (std::size_t i = 0; i < me.neighbours.size(); ++i) {
      const int id = me.neighbours[i].neighbour;
      const NeighbourState st = table.State(id, *now);
      if (st == seen[i]) continue;
      seen[i] = st;
      std::cout << "node " << me.id << ": neighbour " << id << ' ' << ToString(st) << " at t "
                << *now * 1e-6 << " s (last plan " << table.age_us(id, *now) * 1e-3 << " ms ago)"
                << std::endl;
    }
  });
  loop.Every(std::chrono::milliseconds(1), [&] {
    const auto now = clock.GlobalNow();
    if (!now) return;
    if (!next_step) next_step = (*now / period_us + 1) * period_us;
    if (*now < *next_step) return;
    const std::int64_t t_s = *next_step;
    if (*now - t_s > period_us) ++missed;  // started more than a period late
    next_step = (*now / period_us + 1) * period_us;
    if (opt.end_s && t_s >= std::llround(*opt.end_s * 1e6)) return loop.Stop();
    if (t_s < 0) return;  // the experiment starts at global t = 0
    const std::int64_t t_plan = retarded ? t_s + period_us : t_s;
    const std::optional<State> x = estimator.At(t_plan);
    if (!x) return;  // no measurement yet
    bool any_neighbour = me.neighbours.empty();
    std::ostringstream ids, ages, states;
    for (std::size_t i = 0; i < me.neighbours.size(); ++i) {
      const int id = me.neighbours[i].neighbour;
      const NeighbourState st = table.State(id, t_s);
      ctx.neighbour_active[i] = st == NeighbourState::kFresh || st == NeighbourState::kStale;
      any_neighbour = any_neighbour || ctx.neighbour_active[i];
      const char* sep = i ? " " : "";
      ids << sep << id;
      ages << sep << table.age_us(id, t_s) * 1e-3;
      states << sep << ToString(st);
    }
    if (!any_neighbour) return;  // a follower waits for (or has lost) every neighbour
    const StepResult r = controller.Step(t_plan * 1e-6, *x, ctx);
    const std::int64_t sent = *clock.GlobalNow();
    if (sent > t_s + period_us) ++missed;  // the solve overran the period
    wire::Command cmd;
    cmd.vehicle = static_cast<std::uint16_t>(me.id);
    cmd.start_us = t_plan;
    cmd.dt_us = static_cast<std::uint32_t>(std::llround(r.plan.dt_s * 1e6));
    cmd.num_inputs = Model::kNu;
    const int samples =
        std::min<int>(static_cast<int>(r.plan.inputs.rows()), wire::kMaxPlanSamples);
    for (int k = 0; k < samples; ++k) {
      for (int i = 0; i < Model::kNu; ++i)
        cmd.inputs.push_back(static_cast<float>(r.plan.inputs(k, i)));
    }
    ep.Send(cmd, sent, actuator);
    estimator.OnCommanded(r.plan, std::max(sent, t_plan) * 1e-6);
    wire::StatePlan sp;
    sp.vehicle = static_cast<std::uint16_t>(me.id);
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
    ep.SendToAll(sp, sent, others);
    ++steps;
    log << t_s * 1e-6 << ',' << t_plan * 1e-6 << ',' << (*x)[kPos.x] << ',' << (*x)[kPos.y] << ','
        << (*x)[ModelLayout<Model>::kTheta] << ',';
    if (ctx.reference) {
      const Eigen::VectorXd ref = ctx.reference(t_plan * 1e-6);
      log << ref[kPos.x] << ',' << ref[kPos.y];
    } else {
      log << ',';
    }
    log << ',';
    for (int i = 0; i < Model::kNx; ++i) log << (i ? " " : "") << (*x)[i];
    log << ',' << *estimator.measurement_age_us(t_s) * 1e-3 << ',' << r.solve.solve_time_s * 1e3
        << ',' << r.solve.iterations << ',' << ToString(r.solve.status) << ',' << r.solve.cost
        << ',' << r.fallback << ',' << r.neutral << ',' << r.plan.inputs(0, 0) << ','
        << r.plan.inputs(0, 1) << ',' << ToString(sc.rhc.actuation) << ',' << ids.str() << ','
        << ages.str() << ',' << states.str() << ',' << table.lost_events() << ',' << missed
        << std::endl;
  });
  std::cout << "node " << me.id << ": " << me.model << ' '
            << (me.role == Role::kLeader ? "leader" : "follower")
            << (me.simulated ? " (simulated)" : "") << " on " << bind << std::endl;
  loop.Run(opt.duration_s);
  log.flush();
  std::cout << "node " << me.id << ": steps " << steps << " missed " << missed << " lost_events "
            << table.lost_events() << std::endl;
  return 0;
}

}  // namespace drhc
