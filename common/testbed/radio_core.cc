#include "common/testbed/radio_core.h"

#include <cmath>

#include "common/testbed/testbed_parts.h"
#include "common/util/log_file.h"

namespace drhc {

RadioCore::RadioCore(const TestbedConfig& cfg, std::ostream* frames, std::ostream* commands)
    : frame_us_(std::llround(1e6 / cfg.radio.channel.frame_hz)),
      phase_us_(std::llround(cfg.radio.frame_phase_s * 1e6)),
      latency_us_(std::llround(cfg.radio.latency_s * 1e6)),
      loss_probability_(cfg.radio.loss_probability),
      rng_(cfg.radio.seed),
      frames_log_(frames),
      commands_log_(commands) {
  for (const auto& [id, neutral] : cfg.radio.channels) {
    RadioConfig rc = cfg.radio.channel;
    rc.neutral_v = Eigen::Map<const Eigen::VectorXd>(neutral.data(),
                                                     static_cast<Eigen::Index>(neutral.size()));
    channels_.emplace(id, RadioChannel(rc));
  }
  if (frames_log_) {
    LogHeader(*frames_log_, kRadioLogHeader);
    frames_log_->precision(9);
  }
  if (commands_log_) LogHeader(*commands_log_, kRadioCommandsHeader);
  if (cfg.radio.report_played) {
    for (const VehicleConfig& v : cfg.plant.vehicles) {
      if (!v.simulated && channels_.count(v.id)) report_to_.insert(v.id);
    }
  }
}

void RadioCore::OnMessage(const Arrival& a) {
  const auto* c = std::get_if<wire::Command>(&a.payload);
  if (c == nullptr) return;
  ++commands_;
  // Only vehicle v's node may command vehicle v.
  const bool own = a.from && *a.from == Party::Node(c->vehicle);
  if (!own) ++wrong_sender_;
  // Without global time a command's start and age cannot be checked.
  if (!a.synced) ++unsynced_;
  const auto ch = channels_.find(c->vehicle);
  const bool checkable = own && a.synced && ch != channels_.end();
  // The node's repeat of a Command the channel already has (its first copy
  // came): nothing to play, and not invalid. A repeat whose first copy was
  // lost is the newest and plays.
  const bool repeat = checkable && ch->second.newest_start_us() == c->start_us;
  const bool valid = checkable && !repeat && ch->second.OnCommand(*c, a.now_us, a.local_us());
  if (repeat) {
    ++repeated_;
  } else if (!valid) {
    ++invalid_;
  }
  if (commands_log_) {
    *commands_log_ << a.now_us << ',' << c->vehicle << ',' << c->start_us << ',' << valid << '\n';
  }
}

void RadioCore::Tick(const CoreTime& t, Outbox* out) {
  const std::int64_t now_us = t.global_us;
  for (auto& [id, ch] : channels_) {
    if (!t.synced) ch.Disarm();  // lost global time: neutral until re-armed
    const Eigen::VectorXd v = ch.Frame(now_us, t.local_us);
    const bool lost = uniform_(rng_) < loss_probability_;
    ++frames_;
    if (frames_log_) WriteRadioRow(*frames_log_, now_us, id, ch.neutral(), ch.armed(), lost, v);
    wire::Actuation act{static_cast<std::uint16_t>(id), now_us,
                        std::vector<double>(v.data(), v.data() + v.size())};
    if (const auto start = ch.playing_start_us()) {
      act.played = wire::Played::kCommand;
      act.command_start_us = *start;
    } else {
      act.played = wire::Played::kNeutral;
    }
    if (report_to_.count(id)) out->push_back({Party::Node(id), now_us, act});
    if (lost) {
      ++lost_;
      continue;
    }
    out->push_back({Party::Plant(), now_us + latency_us_, std::move(act)});
  }
}

}  // namespace drhc
