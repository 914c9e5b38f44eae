// node: the receding-horizon controller of one vehicle as a process. Every
// δ at t_s = k·δ in global time it estimates its state from the latest camera
// measurement (predicted to t_s with the inputs it commanded), solves its
// local problem, and sends the input trajectory to radio_bridge as soon as
// the solve ends (on-the-fly actuation (18)). Logs one CSV row per step.
//
// Wheeled vehicles for now. A leader tracks the circle (76) with the weights
// of (75); a follower keeps r_ij to its neighbours with (57)/(61). Roles and
// the neighbour graph come from the config's fleet section (no section: a
// leader). Every step the node sends its StatePlan to the other nodes; a
// neighbour's plan, shifted by its age, is its prediction; a neighbour silent
// for 500 ms is LOST and its term is dropped.
//
//   fleet:
//     vehicles:
//       - {id: 1, role: leader}
//       - {id: 2, role: follower, neighbours: [{id: 1, r_ij: 0.1}]}
#include <fstream>
#include <iostream>

#include "common/config/testbed_config.h"
#include "common/config/yaml_config.h"
#include "common/net/cli.h"
#include "common/net/synced_clock.h"
#include "common/rhc/neighbours.h"
#include "common/rhc/reference.h"
#include "common/rhc/state_estimate.h"
#include "common/sim/cases.h"

namespace {
constexpr const char* kUsage =
    "usage: node --config FILE --vehicle ID [--duration S] [--log FILE]\n"
    "            [--no-delay-compensation]\n";
}

int main(int argc, char** argv) {
  using namespace drhc;
  std::string config_path, log_path = "node.csv";
  int vehicle = -1;
  double duration_s = 0.0;
  bool compensate = true;
  try {
    cli::Args a(argc, argv);
    while (a.Next()) {
      const std::string f = a.flag();
      if (f == "--help" || f == "-h") {
        std::cout << kUsage;
        return 0;
      } else if (f == "--config") {
        config_path = a.Value();
      } else if (f == "--vehicle") {
        vehicle = static_cast<int>(cli::Number(f, a.Value()));
      } else if (f == "--duration") {
        duration_s = cli::Positive(f, a.Value());
      } else if (f == "--log") {
        log_path = a.Value();
      } else if (f == "--no-delay-compensation") {
        compensate = false;
      } else {
        throw std::invalid_argument("unknown argument '" + f + "'");
      }
    }
    if (config_path.empty()) throw std::invalid_argument("--config is required");
    if (vehicle < 0) throw std::invalid_argument("--vehicle is required");
  } catch (const std::exception& e) {
    std::cerr << "node: " << e.what() << "\n" << kUsage;
    return 2;
  }
  TestbedConfig cfg;
  std::string bind;
  bool leader = true;
  std::vector<std::pair<int, double>> neighbours;  // (id, r_ij)
  try {
    cfg = LoadTestbedConfig(config_path);
    const ConfigNode root = ConfigNode::Load(config_path);
    if (root.Has("fleet")) {
      const ConfigNode vs = root["fleet"]["vehicles"];
      bool found = false;
      for (std::size_t i = 0; i < vs.size(); ++i) {
        if (vs[i].Integer("id", -1, 0, 65534) != vehicle) continue;
        found = true;
        const std::string role = vs[i].String("role");
        if (role != "leader" && role != "follower") {
          vs[i].Fail("role", "expected leader or follower, got '" + role + "'");
        }
        leader = role == "leader";
        if (!leader) {
          const ConfigNode ns = vs[i]["neighbours"];
          for (std::size_t j = 0; j < ns.size(); ++j) {
            neighbours.emplace_back(static_cast<int>(ns[j].Integer("id", -1, 0, 65534)),
                                    ns[j].Number("r_ij", 0.1, 0.0, 100.0));
          }
          if (neighbours.empty()) vs[i].Fail("neighbours", "a follower needs neighbours");
        }
      }
      if (!found) root["fleet"].Fail("vehicles", "has no vehicle " + std::to_string(vehicle));
    }
    for (const auto& [id, address] : cfg.vision.nodes) {
      if (id == vehicle) bind = address;
    }
    bool wheeled = false;  // the plant must know the vehicle as wheeled
    for (const VehicleConfig& v : cfg.plant.vehicles) {
      if (v.id == vehicle) wheeled = v.model == "wheeled";
    }
    if (bind.empty() || !wheeled) {
      throw std::invalid_argument(config_path + ": vehicle " + std::to_string(vehicle) +
                                  " needs a wheeled entry in plant_sim.vehicles and one in "
                                  "vision_emulator.nodes");
    }
  } catch (const std::exception& e) {
    std::cerr << "node: " << e.what() << "\n";
    return 2;
  }
  try {
    net::EventLoop loop;
    net::EndpointConfig ec;
    net::SetBind(&ec, bind);
    ec.sender_id = static_cast<std::uint16_t>(vehicle);
    ec.key = cfg.key;
    net::UdpEndpoint ep(loop.io(), ec);
    net::SyncedClock clock(&loop, &ep, net::ParseEndpoint(cfg.clock_master_address));
    const net::udp::endpoint radio = net::ParseEndpoint(cfg.radio.address);

    std::vector<double> r_ij;
    for (const auto& n : neighbours) r_ij.push_back(n.second);
    const ControllerConfig cc =
        leader ? WheeledCircleController({}) : WheeledFollowerController(r_ij);
    NeighbourTable table(cc.period_s);
    StepContext ctx;
    if (leader) {
      ctx.reference = PositionStateReference(ThesisCircle76(), WheeledModel::kNx);
    } else {
      for (const auto& [id, r] : neighbours) {
        ctx.neighbours.push_back([&table, id = id](double t) {
          return table.PositionAt(id, static_cast<std::int64_t>(t * 1e6))
              .value_or(Eigen::Vector2d::Zero());
        });
        ctx.neighbour_active.push_back(false);
      }
    }
    RhcController<WheeledModel> controller(WheeledModel(), cc);
    WheeledStateEstimator estimator(WheeledModel(), compensate);
    std::vector<net::udp::endpoint> others;  // every other node gets our StatePlan
    for (const auto& [id, address] : cfg.vision.nodes) {
      if (id != vehicle) others.push_back(net::ParseEndpoint(address));
    }

    std::ofstream log(log_path);
    log << "t_s,x,y,theta,omega_l,omega_r,ref_x,ref_y,measurement_age_ms,solve_ms,iterations,"
           "status,cost,fallback,neutral,u_l,u_r,neighbour_ages_ms,lost_events\n";
    log.precision(9);
    ep.Start([&](const wire::Message& m, const net::udp::endpoint&, std::int64_t rx) {
      if (clock.Handle(m, rx)) return;
      if (const auto* meas = std::get_if<wire::Measurement>(&m.payload)) {
        if (meas->vehicle == vehicle) estimator.OnMeasurement(*meas);
      } else if (const auto* plan = std::get_if<wire::StatePlan>(&m.payload)) {
        if (const auto now = clock.ToGlobal(rx)) table.OnStatePlan(*plan, *now);
      }
    });
    const std::int64_t period_us = static_cast<std::int64_t>(std::llround(cc.period_s * 1e6));
    std::optional<std::int64_t> next_step;
    std::int64_t steps = 0, missed = 0;
    loop.Every(std::chrono::milliseconds(1), [&] {
      const auto now = clock.GlobalNow();
      if (!now) return;
      if (!next_step) next_step = (*now / period_us + 1) * period_us;
      if (*now < *next_step) return;
      const std::int64_t t_s = *next_step;
      // A step that starts more than a period late counts as missed.
      if (*now - t_s > period_us) ++missed;
      next_step = (*now / period_us + 1) * period_us;
      const auto x = estimator.At(t_s);
      if (!x) return;  // no measurement yet
      bool any_neighbour = neighbours.empty();
      for (std::size_t i = 0; i < neighbours.size(); ++i) {
        const NeighbourState st = table.State(neighbours[i].first, t_s);
        ctx.neighbour_active[i] = st == NeighbourState::kFresh || st == NeighbourState::kStale;
        any_neighbour = any_neighbour || ctx.neighbour_active[i];
      }
      if (!any_neighbour) return;  // a follower waits for (or lost) every neighbour
      const StepResult r = controller.Step(t_s * 1e-6, *x, ctx);
      const std::int64_t sent = *clock.GlobalNow();
      wire::Command cmd;
      cmd.vehicle = static_cast<std::uint16_t>(vehicle);
      cmd.start_us = t_s;
      cmd.dt_us = static_cast<std::uint32_t>(std::llround(r.plan.dt_s * 1e6));
      cmd.num_inputs = WheeledModel::kNu;
      const int samples =
          std::min<int>(static_cast<int>(r.plan.inputs.rows()), wire::kMaxPlanSamples);
      for (int k = 0; k < samples; ++k) {
        for (int i = 0; i < WheeledModel::kNu; ++i) {
          cmd.inputs.push_back(static_cast<float>(r.plan.inputs(k, i)));
        }
      }
      ep.Send(cmd, sent, radio);
      estimator.OnCommanded(r.plan, sent * 1e-6);
      wire::StatePlan sp;
      sp.vehicle = static_cast<std::uint16_t>(vehicle);
      sp.state_time_us = t_s;
      sp.state.assign(x->data(), x->data() + x->size());
      sp.plan_start_us = t_s;
      sp.plan_dt_us = cmd.dt_us;
      for (int k = 0;
           k < std::min<int>(static_cast<int>(r.plan.states.rows()), wire::kMaxPlanSamples); ++k) {
        sp.positions.push_back(
            {static_cast<float>(r.plan.states(k, 0)), static_cast<float>(r.plan.states(k, 1))});
      }
      sp.solve_ms = static_cast<float>(r.solve.solve_time_s * 1e3);
      sp.iterations = static_cast<std::uint16_t>(r.solve.iterations);
      sp.status = static_cast<std::uint8_t>(r.solve.status);
      ep.SendToAll(sp, sent, others);
      ++steps;
      const Eigen::VectorXd ref =
          ctx.reference ? ctx.reference(t_s * 1e-6) : Eigen::VectorXd::Zero(5);
      log << t_s * 1e-6;
      for (int i = 0; i < 5; ++i) log << ',' << (*x)[i];
      log << ',' << ref[0] << ',' << ref[1] << ',' << *estimator.measurement_age_us(t_s) * 1e-3
          << ',' << r.solve.solve_time_s * 1e3 << ',' << r.solve.iterations << ','
          << ToString(r.solve.status) << ',' << r.solve.cost << ',' << r.fallback << ','
          << r.neutral << ',' << r.plan.inputs(0, 0) << ',' << r.plan.inputs(0, 1) << ',';
      for (std::size_t i = 0; i < neighbours.size(); ++i) {
        log << (i ? " " : "") << table.age_us(neighbours[i].first, t_s) * 1e-3;
      }
      log << ',' << table.lost_events() << std::endl;
    });
    std::cout << "node " << vehicle << ": on " << bind << std::endl;
    loop.Run(duration_s);
    log.flush();
    std::cout << "node " << vehicle << ": steps " << steps << " missed " << missed << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "node: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
