#include "common/testbed/plant_core.h"

#include <cmath>

#include "common/testbed/testbed_parts.h"
#include "common/util/log_file.h"

namespace drhc {

PlantCore::PlantCore(const TestbedConfig& cfg, std::ostream* log)
    : plant_(cfg.plant.step_s),
      step_s_(cfg.plant.step_s),
      step_us_(std::llround(cfg.plant.step_s * 1e6)),
      truth_every_(std::max<std::int64_t>(1, std::llround(1e6 / cfg.plant.truth_hz) / step_us_)),
      receiver_timeout_us_(std::llround(cfg.plant.receiver_timeout_s * 1e6)),
      log_(log) {
  if (cfg.viewer.on()) {
    viewer_every_ = std::max<std::int64_t>(
        1, std::llround(1e6 / kViewerTruthHz) / (truth_every_ * step_us_));
  }
  for (const VehicleConfig& v : cfg.plant.vehicles) {
    index_[v.id] = plant_.AddVehicle(
        TrueModel(v), Eigen::Map<const Eigen::VectorXd>(
                          v.initial_state.data(), static_cast<Eigen::Index>(v.initial_state.size())),
        TrueActuators(v));
    if (v.simulated) {
      direct_.emplace(v.id, RadioChannel(DirectChannel(cfg.radio.channel, Facts(v.model).nu)));
      truth_to_.emplace(v.id, Party::Node(v.id));
    } else if (cfg.vision.nodes.count(v.id)) {  // the camera sees only vehicles with a node
      truth_to_.emplace(v.id, Party::Vision());
    }
  }
  for (const auto& [id, neutral] : cfg.radio.channels) {
    const auto it = index_.find(id);
    if (it == index_.end() || direct_.count(id)) continue;
    Receiver r;
    r.neutral = Eigen::Map<const Eigen::VectorXd>(neutral.data(),
                                                  static_cast<Eigen::Index>(neutral.size()));
    plant_.SetInput(it->second, r.neutral);  // no frames yet
    receivers_.emplace(it->second, std::move(r));
  }
  if (log_) {
    LogHeader(*log_, kPlantLogHeader);
    log_->precision(9);
  }
}

void PlantCore::OnMessage(const Arrival& a) {
  if (const auto* act = std::get_if<wire::Actuation>(&a.payload)) {
    const auto it = index_.find(act->vehicle);
    if (it == index_.end() || direct_.count(act->vehicle) ||
        static_cast<Eigen::Index>(act->voltages.size()) != plant_.vehicle(it->second).u.size()) {
      return;  // not ours, a simulated vehicle (only its node drives it), or the wrong size
    }
    if (const auto r = receivers_.find(it->second); r != receivers_.end()) {
      if (r->second.newest_frame_us && act->time_us <= *r->second.newest_frame_us) {
        ++frames_out_of_order_;
        return;
      }
      r->second.newest_frame_us = act->time_us;
    }
    arrived_.push_back({a.now_us, it->second,
                        Eigen::Map<const Eigen::VectorXd>(
                            act->voltages.data(), static_cast<Eigen::Index>(act->voltages.size()))});
  } else if (const auto* c = std::get_if<wire::Command>(&a.payload)) {
    const auto ch = direct_.find(c->vehicle);
    if (ch != direct_.end()) ch->second.OnCommand(*c, a.now_us);
  }
}

void PlantCore::Step(std::int64_t t_us, Outbox* out) {
  while (!arrived_.empty() && arrived_.front().at_us <= t_us) {
    const Arrived& a = arrived_.front();
    plant_.SetInput(a.index, a.u);
    if (const auto r = receivers_.find(a.index); r != receivers_.end()) {
      r->second.last_frame_us = a.at_us;
      r->second.failsafe = false;
    }
    arrived_.pop_front();
  }
  for (auto& [index, r] : receivers_) {
    if (r.failsafe || t_us - *r.last_frame_us <= receiver_timeout_us_) continue;
    r.failsafe = true;  // frames stopped: the receiver's failsafe
    ++receiver_failsafes_;
    plant_.SetInput(index, r.neutral);
  }
  if (!synced_) ++holdover_steps_;
  for (auto& [id, ch] : direct_) plant_.SetInput(index_.at(id), ch.Frame(t_us));
  plant_.Advance(step_s_);
  if (++steps_ % truth_every_ != 0) return;
  const std::int64_t t = t_us + step_us_;
  const bool to_viewer = viewer_every_ > 0 && truths_++ % viewer_every_ == 0;
  for (const auto& [id, i] : index_) {
    const PlantVehicle& v = plant_.vehicle(i);
    if (log_) {
      const auto r = receivers_.find(i);
      WritePlantRow(*log_, t, id, v.x, v.u, synced_, r != receivers_.end() && r->second.failsafe);
    }
    const auto to = truth_to_.find(id);
    if (to == truth_to_.end() && !to_viewer) continue;
    wire::Truth truth{static_cast<std::uint16_t>(id), t,
                      std::vector<double>(v.x.data(), v.x.data() + v.x.size()),
                      std::vector<double>(v.u.data(), v.u.data() + v.u.size())};
    if (const auto ch = direct_.find(id); ch != direct_.end()) {
      // A simulated vehicle: the plant played its Command itself.
      const std::optional<std::int64_t> start = ch->second.playing_start_us();
      truth.played = start ? wire::Played::kCommand : wire::Played::kNeutral;
      truth.command_start_us = start.value_or(0);
    }
    if (to_viewer) out->push_back({Party::Viewer(), t, truth});
    if (to != truth_to_.end()) out->push_back({to->second, t, std::move(truth)});
  }
}

void PlantCore::Tick(const CoreTime& t, Outbox* out) {
  const std::int64_t now_us = t.global_us;
  synced_ = t.synced;
  if (!next_us_) next_us_ = now_us;
  if (now_us - *next_us_ > 2 * step_us_) ++overruns_;
  while (*next_us_ + step_us_ <= now_us) {
    Step(*next_us_, out);
    *next_us_ += step_us_;
  }
}

}  // namespace drhc
