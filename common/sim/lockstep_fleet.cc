#include "common/sim/lockstep_fleet.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <queue>
#include <random>
#include <variant>

#include "common/config/testbed_parts.h"
#include "common/rhc/node_core.h"
#include "common/sim/radio.h"

namespace drhc {
namespace {

// Where a datagram goes.
enum class Dest { kNode, kRadio, kPlantChannel, kPlant, kVision };

struct Datagram {
  std::int64_t at_us = 0;
  std::uint64_t order = 0;  // ties keep send order
  Dest dest = Dest::kNode;
  int vehicle = 0;  // the node (kNode), or the vehicle the payload is about
  int from = 0;     // sending node id (StatePlans)
  std::int64_t sent_us = 0;
  wire::Payload payload;
  bool operator>(const Datagram& o) const {
    return at_us != o.at_us ? at_us > o.at_us : order > o.order;
  }
};

// The seeded network: uniform one-way delay per datagram, never reordering
// datagrams between the same two parties (loopback UDP does not).
class Network {
 public:
  Network(const LockstepSettings& s, std::uint64_t seed)
      : rng_(seed), delay_s_(s.network_delay_min_s, s.network_delay_max_s) {}
  void Send(Datagram d, int link_from, int link_to) {
    const std::int64_t delay = std::llround(delay_s_(rng_) * 1e6);
    std::int64_t& last = last_[{link_from, link_to}];
    d.at_us = std::max(d.sent_us + delay, last);
    last = d.at_us;
    d.order = order_++;
    queue_.push(std::move(d));
  }
  // The next datagram due by t_us, if any.
  std::optional<Datagram> Due(std::int64_t t_us) {
    if (queue_.empty() || queue_.top().at_us > t_us) return std::nullopt;
    Datagram d = queue_.top();
    queue_.pop();
    return d;
  }

 private:
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> delay_s_;
  std::map<std::pair<int, int>, std::int64_t> last_;
  std::priority_queue<Datagram, std::vector<Datagram>, std::greater<>> queue_;
  std::uint64_t order_ = 0;
};

// Link end points (node ids are the vehicle ids, all ≥ 0).
constexpr int kPlantEnd = -1, kVisionEnd = -2, kRadioEnd = -3;

using AnyNode =
    std::variant<std::unique_ptr<NodeCore<WheeledModel>>,
                 std::unique_ptr<NodeCore<HovercraftModel>>, std::unique_ptr<NodeCore<AngleModel>>>;

struct LockstepNode {
  const FleetVehicle* me = nullptr;
  std::unique_ptr<std::ofstream> log, rx_log, out;
  AnyNode core;
  std::int64_t accepted = 0;  // datagrams delivered to it
  // As a process's loop: a step falls due at each k·δ, but runs only once
  // the previous solve has ended (busy_until); a step that waited longer
  // than a period is replaced by the latest one due (and counted missed).
  std::optional<std::int64_t> due;
  std::int64_t busy_until = INT64_MIN;
};

std::ofstream Open(const std::filesystem::path& p) {
  std::ofstream f(p);
  if (!f) throw std::runtime_error("lockstep: cannot write " + p.string());
  f.precision(9);
  return f;
}

}  // namespace

LockstepResult RunLockstepFleet(const Scenario& scenario, const std::string& out_dir,
                                double end_s) {
  const auto wall_start = std::chrono::steady_clock::now();
  // Ipopt without its wall-clock budget (max_iterations still bounds it).
  Scenario sc = scenario;
  for (FleetVehicle& v : sc.vehicles) v.controller.solver.time_budget_s = 0.0;
  const TestbedConfig& cfg = sc.testbed;
  const LockstepSettings& ls = sc.lockstep;
  const std::filesystem::path dir(out_dir);
  std::filesystem::create_directories(dir);
  auto log_path = [&](const std::string& configured, const char* fallback) {
    return dir / std::filesystem::path(configured.empty() ? fallback : configured).filename();
  };
  std::ofstream plant_log = Open(log_path(cfg.plant.log, "plant.csv"));
  std::ofstream vision_log = Open(log_path(cfg.vision.log, "vision.csv"));
  const std::filesystem::path radio_path = log_path(cfg.radio.log, "radio.csv");
  std::ofstream radio_log = Open(radio_path);
  std::ofstream commands_log =
      Open(dir / (radio_path.stem().string() + "_commands" + radio_path.extension().string()));
  plant_log << kPlantLogHeader << '\n';
  vision_log << kVisionLogHeader << '\n';
  radio_log << kRadioLogHeader << '\n';
  commands_log << kRadioCommandsHeader << '\n';

  LockstepResult result;
  Network net(ls, sc.seed * 0x9E3779B97F4A7C15ULL + 17);

  // The world: plant, cameras, radio channels (as plant_sim,
  // vision_emulator and radio_bridge build them).
  Plant plant(cfg.plant.step_s);
  std::map<int, int> index;
  std::map<int, VisionEmulator> cameras;
  std::map<int, RadioChannel> direct;  // simulated vehicles' channels, in the plant
  std::map<int, bool> simulated;
  for (const VehicleConfig& v : cfg.plant.vehicles) {
    index[v.id] = plant.AddVehicle(
        TrueModel(v),
        Eigen::Map<const Eigen::VectorXd>(v.initial_state.data(),
                                          static_cast<Eigen::Index>(v.initial_state.size())));
    simulated[v.id] = v.simulated;
    if (v.simulated) {
      direct.emplace(v.id, RadioChannel(DirectChannel(cfg.radio.channel, NumInputs(v))));
    } else if (cfg.vision.nodes.count(v.id)) {
      VisionConfig c = cfg.vision.camera;
      c.seed += static_cast<std::uint64_t>(v.id);
      cameras.emplace(v.id, VisionEmulator(c));
    }
  }
  std::map<int, RadioChannel> channels;
  for (const auto& [id, neutral] : cfg.radio.channels) {
    RadioConfig rc = cfg.radio.channel;
    rc.neutral_v = Eigen::Map<const Eigen::VectorXd>(neutral.data(),
                                                     static_cast<Eigen::Index>(neutral.size()));
    channels.emplace(id, RadioChannel(rc));
  }
  std::mt19937_64 radio_rng(cfg.radio.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);

  std::map<int, LockstepNode> nodes;
  for (const FleetVehicle& v : sc.vehicles) {
    LockstepNode& n = nodes[v.id];
    n.me = &v;
    const std::string name = "node_" + std::to_string(v.id);
    n.log = std::make_unique<std::ofstream>(Open(dir / (name + ".csv")));
    n.rx_log = std::make_unique<std::ofstream>(Open(dir / (name + "_rx.csv")));
    n.out = std::make_unique<std::ofstream>(Open(dir / (name + ".out")));
    *n.rx_log << "t_us,from,delay_us,clock_offset_us\n";
    if (v.model == "wheeled") {
      n.core = std::make_unique<NodeCore<WheeledModel>>(sc, v, n.log.get());
    } else if (v.model == "angle" || IsTestStand(v.model)) {
      n.core = std::make_unique<NodeCore<AngleModel>>(sc, v, n.log.get());
    } else {
      n.core = std::make_unique<NodeCore<HovercraftModel>>(sc, v, n.log.get());
    }
    std::visit([](auto& c) { c->LogComputeTimeAsSolveTime(); }, n.core);
  }

  auto deliver = [&](const Datagram& d) {
    ++result.datagrams;
    switch (d.dest) {
      case Dest::kNode: {
        LockstepNode& n = nodes.at(d.vehicle);
        ++n.accepted;
        std::visit(
            [&](auto& core) {
              if (const auto* m = std::get_if<wire::Measurement>(&d.payload)) {
                core->OnMeasurement(*m);
              } else if (const auto* t = std::get_if<wire::Truth>(&d.payload)) {
                core->OnTruth(*t);
              } else if (const auto* p = std::get_if<wire::StatePlan>(&d.payload)) {
                core->OnStatePlan(*p, d.at_us);
                *n.rx_log << d.at_us << ',' << p->vehicle << ',' << d.at_us - d.sent_us << ",0\n";
              }
            },
            n.core);
        break;
      }
      case Dest::kRadio: {
        const auto& c = std::get<wire::Command>(d.payload);
        const auto ch = channels.find(c.vehicle);
        const bool valid = ch != channels.end() && ch->second.OnCommand(c, d.at_us);
        commands_log << d.at_us << ',' << c.vehicle << ',' << c.start_us << ',' << valid << '\n';
        break;
      }
      case Dest::kPlantChannel: {
        const auto& c = std::get<wire::Command>(d.payload);
        direct.at(c.vehicle).OnCommand(c, d.at_us);
        break;
      }
      case Dest::kPlant: {
        const auto& a = std::get<wire::Actuation>(d.payload);
        if (!direct.count(a.vehicle)) {
          plant.SetInput(index.at(a.vehicle),
                         Eigen::Map<const Eigen::VectorXd>(
                             a.voltages.data(), static_cast<Eigen::Index>(a.voltages.size())));
        }
        break;
      }
      case Dest::kVision: {
        const auto& t = std::get<wire::Truth>(d.payload);
        Pose p;
        if (PoseOfState(t.state.data(), t.state.size(), &p))
          cameras.at(t.vehicle).AddTruth(t.time_us, p);
        break;
      }
    }
  };

  const std::int64_t step_us = std::llround(cfg.plant.step_s * 1e6);
  const std::int64_t truth_every =
      std::max<std::int64_t>(1, std::llround(1e6 / cfg.plant.truth_hz) / step_us);
  const std::int64_t frame_us = std::llround(1e6 / cfg.radio.channel.frame_hz);
  const std::int64_t latency_us = std::llround(cfg.radio.latency_s * 1e6);
  const std::int64_t period_us = std::llround(sc.rhc.period_s * 1e6);
  const std::int64_t end_us = std::llround(end_s * 1e6);
  // Every periodic event must fall on a plant step.
  for (const auto& [name, us] : {std::pair{"radio frame", frame_us},
                                 {"control period", period_us},
                                 {"truth period", truth_every * step_us},
                                 {"neighbour watchdog", kNeighbourWatchdogUs}}) {
    if (us % step_us != 0) {
      throw std::runtime_error("lockstep: the " + std::string(name) + " (" + std::to_string(us) +
                               " µs) is not a multiple of the plant step (" +
                               std::to_string(step_us) + " µs)");
    }
  }
  std::int64_t t = std::llround(ls.start_s * 1e6 / static_cast<double>(step_us)) * step_us;
  for (std::int64_t plant_steps = 0; t < end_us;) {
    while (const auto d = net.Due(t)) deliver(*d);
    if (t % frame_us == 0) {
      for (auto& [id, ch] : channels) {
        const Eigen::VectorXd v = ch.Frame(t);
        const bool lost = U(radio_rng) < cfg.radio.loss_probability;
        WriteRadioRow(radio_log, t, id, ch.neutral(), ch.armed(), lost, v);
        if (lost) {
          ++result.radio_lost;
          continue;
        }
        const wire::Actuation a{static_cast<std::uint16_t>(id), t,
                                std::vector<double>(v.data(), v.data() + v.size())};
        net.Send(
            Datagram{.dest = Dest::kPlant, .vehicle = id, .sent_us = t + latency_us, .payload = a},
            kRadioEnd, kPlantEnd);
      }
    }
    for (auto& [id, n] : nodes) {
      if (t >= 0 && t % period_us == 0) n.due = t;
      if (!n.due || t < n.busy_until) continue;
      const std::int64_t t_s = *n.due;
      n.due.reset();
      std::visit(
          [&](auto& core) {
            const auto out = core->Step(t_s, t, [&](const StepResult& r) {
              result.wall_solve_ms.push_back(r.solve.solve_time_s * 1e3);
              n.busy_until = t + std::llround((ls.compute_base_s +
                                               ls.compute_per_iteration_s * r.solve.iterations) *
                                              1e6);
              return n.busy_until;
            });
            if (!out) return;
            const bool sim = simulated[id];
            Datagram c{.dest = sim ? Dest::kPlantChannel : Dest::kRadio,
                       .vehicle = id,
                       .sent_us = out->sent_us,
                       .payload = out->command};
            net.Send(std::move(c), id, sim ? kPlantEnd : kRadioEnd);
            for (const int to : core->plan_recipients()) {
              Datagram p{.dest = Dest::kNode,
                         .vehicle = to,
                         .from = id,
                         .sent_us = out->sent_us,
                         .payload = out->plan};
              net.Send(std::move(p), id, to);
            }
          },
          n.core);
    }
    if (t >= 0 && t % kNeighbourWatchdogUs == 0) {  // the neighbour watchdog, as the node's
      for (auto& [id, n] : nodes) {
        std::visit(
            [&](auto& core) {
              for (const std::string& line : core->NeighbourChanges(t)) *n.out << line << '\n';
            },
            n.core);
      }
    }
    for (auto& [id, ch] : direct) plant.SetInput(index.at(id), ch.Frame(t));
    plant.Advance(cfg.plant.step_s);
    t += step_us;
    if (++plant_steps % truth_every == 0) {
      for (const auto& [id, i] : index) {
        const PlantVehicle& v = plant.vehicle(i);
        WritePlantRow(plant_log, t, id, v.x, v.u);
        wire::Truth tr{static_cast<std::uint16_t>(id), t,
                       std::vector<double>(v.x.data(), v.x.data() + v.x.size()),
                       std::vector<double>(v.u.data(), v.u.data() + v.u.size())};
        if (simulated[id]) {
          if (nodes.count(id)) {
            net.Send(Datagram{.dest = Dest::kNode, .vehicle = id, .sent_us = t, .payload = tr},
                     kPlantEnd, id);
          }
        } else if (cameras.count(id)) {
          net.Send(Datagram{.dest = Dest::kVision, .vehicle = id, .sent_us = t, .payload = tr},
                   kPlantEnd, kVisionEnd);
        }
      }
    }
    for (auto& [id, cam] : cameras) {
      for (const VisionFrame& f : cam.Poll(t)) {
        WriteVisionRow(vision_log, id, f);
        if (!nodes.count(id)) continue;
        wire::Measurement m{static_cast<std::uint16_t>(id),
                            f.capture_us,
                            {f.pose.x, f.pose.y, f.pose.theta},
                            {f.velocity.x, f.velocity.y, f.velocity.theta}};
        net.Send(Datagram{.dest = Dest::kNode, .vehicle = id, .sent_us = t, .payload = m},
                 kVisionEnd, id);
      }
    }
  }
  for (auto& [id, n] : nodes) {
    std::visit(
        [&](auto& core) {
          *n.out << "node " << id << ": steps " << core->steps() << " missed " << core->missed()
                 << " lost_events " << core->lost_events() << '\n'
                 << "node " << id << ": datagrams accepted " << n.accepted << " rejected 0\n";
          result.steps += core->steps();
          result.missed += core->missed();
        },
        n.core);
  }
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::vector<std::ofstream*> logs = {&plant_log, &vision_log, &radio_log, &commands_log};
  for (auto& [id, n] : nodes) {
    logs.insert(logs.end(), {n.log.get(), n.rx_log.get(), n.out.get()});
  }
  for (std::ofstream* f : logs) {
    f->flush();
    if (!*f) throw std::runtime_error("lockstep: a log could not be written in " + out_dir);
  }
  return result;
}

}  // namespace drhc
