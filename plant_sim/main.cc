// plant_sim: the physical world in real time. Integrates every vehicle of the
// config with RK4 at step_s from the latest Actuation (zero before the first),
// publishes Truth to vision_emulator at truth_hz, logs ground truth as CSV,
// counts real-time overruns, and exits cleanly (log flushed) on SIGINT/SIGTERM.
#include <deque>
#include <fstream>
#include <iostream>

#include "common/config/synced_process.h"
#include "common/config/testbed_args.h"
#include "common/config/testbed_parts.h"
#include "common/sim/plant.h"
#include "common/sim/radio.h"

int main(int argc, char** argv) {
  using namespace drhc;
  TestbedArgs args;
  if (const auto rc = ParseTestbedArgs(argc, argv, "plant_sim", &args)) return *rc;
  const TestbedConfig& cfg = args.config;
  try {
    SyncedProcess process(cfg, cfg.plant.address, kPlantSimSender);
    net::EventLoop& loop = process.loop;
    net::UdpEndpoint& ep = process.ep;
    net::SyncedClock& clock = process.clock;
    const net::udp::endpoint vision = net::ParseEndpoint(cfg.vision.address);
    // Mixed reality: a simulated vehicle's truth goes straight to its node,
    // and its node's Commands are played out here, exactly (no D/A, no rate
    // limit, no link), with the radio's fail-safe timeout.
    std::map<int, net::udp::endpoint> direct_to;
    std::map<int, RadioChannel> direct;
    for (const VehicleConfig& v : cfg.plant.vehicles) {
      if (!v.simulated) continue;
      direct_to[v.id] = net::ParseEndpoint(cfg.vision.nodes.at(v.id));  // checked at load
      direct.emplace(v.id, RadioChannel(DirectChannel(cfg.radio.channel, NumInputs(v))));
    }

    Plant plant(cfg.plant.step_s);
    std::map<int, int> index;  // vehicle id → plant index
    for (const VehicleConfig& v : cfg.plant.vehicles) {
      const Eigen::VectorXd x0 =
          Eigen::Map<const Eigen::VectorXd>(v.initial_state.data(), v.initial_state.size());
      index[v.id] = plant.AddVehicle(TrueModel(v), x0);
    }
    std::ofstream log(cfg.plant.log);
    log << kPlantLogHeader << '\n';
    log.precision(9);
    // Actuations by their arrival (local µs). The stepping below runs behind
    // the wall clock by up to a timer tick (and catches up in bursts), so an
    // input applied on arrival would act on plant time before it arrived:
    // each one takes effect at the first step that starts at or after it.
    struct Arrived {
      std::int64_t rx_us;
      int vehicle;
      Eigen::VectorXd u;
    };
    std::deque<Arrived> arrived;
    ep.Start([&](const wire::Message& m, const net::udp::endpoint&, std::int64_t rx) {
      if (clock.Handle(m, rx)) return;
      if (const auto* a = std::get_if<wire::Actuation>(&m.payload)) {
        const auto it = index.find(a->vehicle);
        if (it == index.end() ||
            static_cast<int>(a->voltages.size()) != plant.vehicle(it->second).u.size()) {
          return;  // not ours, or the wrong size: ignored (and never trusted)
        }
        if (direct.count(a->vehicle)) return;  // simulated: only its node drives it
        arrived.push_back(
            {rx, it->second,
             Eigen::Map<const Eigen::VectorXd>(a->voltages.data(), a->voltages.size())});
      } else if (const auto* c = std::get_if<wire::Command>(&m.payload)) {
        const auto ch = direct.find(c->vehicle);
        const auto now = clock.ToGlobal(rx);
        if (ch != direct.end() && now) ch->second.OnCommand(*c, *now);
      }
    });
    // Real time: advance in step_s increments against the monotonic clock; a
    // tick that finds itself more than a step behind counts as an overrun.
    const std::int64_t step_us = static_cast<std::int64_t>(std::llround(cfg.plant.step_s * 1e6));
    const std::int64_t truth_every = std::max<std::int64_t>(
        1, static_cast<std::int64_t>(std::llround(1e6 / cfg.plant.truth_hz)) / step_us);
    std::int64_t sim_local_us = net::MonotonicNowUs(), steps = 0, overruns = 0;
    loop.Every(std::chrono::microseconds(step_us), [&] {
      const std::int64_t now = net::MonotonicNowUs();
      if (now - sim_local_us > 2 * step_us) ++overruns;
      while (sim_local_us + step_us <= now) {
        if (const auto global = clock.ToGlobal(sim_local_us)) {
          for (auto& [id, ch] : direct) plant.SetInput(index[id], ch.Frame(*global));
        }
        while (!arrived.empty() && arrived.front().rx_us <= sim_local_us) {
          plant.SetInput(arrived.front().vehicle, arrived.front().u);
          arrived.pop_front();
        }
        plant.Advance(cfg.plant.step_s);
        sim_local_us += step_us;
        if (++steps % truth_every != 0) continue;
        const auto global = clock.ToGlobal(sim_local_us);
        if (!global) continue;  // publish only in global time
        for (const auto& [id, i] : index) {
          const PlantVehicle& v = plant.vehicle(i);
          wire::Truth t;
          t.vehicle = static_cast<std::uint16_t>(id);
          t.time_us = *global;
          t.state.assign(v.x.data(), v.x.data() + v.x.size());
          t.input.assign(v.u.data(), v.u.data() + v.u.size());
          const auto d = direct_to.find(id);
          ep.Send(t, *global, d != direct_to.end() ? d->second : vision);
          WritePlantRow(log, *global, id, v.x, v.u);
        }
      }
    });
    std::cout << "plant_sim: " << cfg.plant.vehicles.size() << " vehicles on " << cfg.plant.address
              << std::endl;
    loop.Run(args.duration_s);
    log.flush();
    std::cout << "plant_sim: steps " << steps << " overruns " << overruns << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "plant_sim: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
