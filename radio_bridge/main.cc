// radio_bridge: the D/A board and FM transmitter. One RadioChannel per
// vehicle (common/sim/radio.h: playout at the frame rate, saturation, rate
// limit, D/A quantization, fail-safe neutral); a seeded link latency and loss
// between the channel and plant_sim; Actuation to plant_sim. Logs every frame
// and every received command.
#include <fstream>
#include <iostream>
#include <map>
#include <random>

#include "common/config/synced_process.h"
#include "common/config/testbed_args.h"
#include "common/config/testbed_parts.h"
#include "common/sim/radio.h"

int main(int argc, char** argv) {
  using namespace drhc;
  TestbedArgs args;
  if (const auto rc = ParseTestbedArgs(argc, argv, "radio_bridge", &args)) return *rc;
  const TestbedConfig& cfg = args.config;
  try {
    SyncedProcess process(cfg, cfg.radio.address, kRadioBridgeSender);
    net::EventLoop& loop = process.loop;
    net::UdpEndpoint& ep = process.ep;
    net::SyncedClock& clock = process.clock;
    const net::udp::endpoint plant = net::ParseEndpoint(cfg.plant.address);
    std::map<int, RadioChannel> channels;
    for (const auto& [id, neutral] : cfg.radio.channels) {
      RadioConfig rc = cfg.radio.channel;
      rc.neutral_v = Eigen::Map<const Eigen::VectorXd>(neutral.data(), neutral.size());
      channels.emplace(id, RadioChannel(rc));
    }
    std::mt19937_64 rng(cfg.radio.seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    std::ofstream log(cfg.radio.log);
    log << kRadioLogHeader << '\n';
    log.precision(9);
    // Every decoded Command: when it arrived, when it starts, whether the
    // channel took it (next to the frame log: LOG with _commands).
    std::string commands_path = cfg.radio.log;
    const auto dot = commands_path.rfind('.');
    commands_path.insert(dot == std::string::npos ? commands_path.size() : dot, "_commands");
    std::ofstream commands(commands_path);
    commands << kRadioCommandsHeader << '\n';
    ep.Start([&](const wire::Message& m, const net::udp::endpoint&, std::int64_t rx) {
      if (clock.Handle(m, rx)) return;
      const auto* c = std::get_if<wire::Command>(&m.payload);
      const auto now = clock.ToGlobal(rx);
      if (c == nullptr || !now) return;
      const auto ch = channels.find(c->vehicle);
      const bool valid = ch != channels.end() && ch->second.OnCommand(*c, *now);
      commands << *now << ',' << c->vehicle << ',' << c->start_us << ',' << valid << '\n';
    });
    const auto frame_us = std::chrono::microseconds(
        static_cast<std::int64_t>(std::llround(1e6 / cfg.radio.channel.frame_hz)));
    const auto latency_us = std::chrono::microseconds(std::llround(cfg.radio.latency_s * 1e6));
    loop.Every(frame_us, [&] {
      const auto now = clock.GlobalNow();
      if (!now) return;  // before sync nothing is sent: the plant holds zero input
      for (auto& [id, ch] : channels) {
        const Eigen::VectorXd v = ch.Frame(*now);
        const bool lost = U(rng) < cfg.radio.loss_probability;
        WriteRadioRow(log, *now, id, ch.neutral(), ch.armed(), lost, v);
        if (lost) continue;
        // The link: each frame reaches the plant its latency later.
        wire::Actuation a{static_cast<std::uint16_t>(id), *now,
                          std::vector<double>(v.data(), v.data() + v.size())};
        loop.After(latency_us, [&, a = std::move(a)] {
          if (const auto sent = clock.GlobalNow()) ep.Send(a, *sent, plant);
        });
      }
    });
    std::cout << "radio_bridge: " << channels.size() << " channels on " << cfg.radio.address
              << std::endl;
    loop.Run(args.duration_s);
    log.flush();
    commands.flush();
  } catch (const std::exception& e) {
    std::cerr << "radio_bridge: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
