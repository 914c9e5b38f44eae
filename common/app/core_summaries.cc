#include "common/app/core_summaries.h"

#include <sstream>

namespace drhc {
namespace {

// {"p50": …, "p99": …, "max": …} of values, null where there are none.
nlohmann::json Spread(const QuantileSketch& v) {
  const auto put = [](std::optional<double> x) { return x ? nlohmann::json(*x) : nullptr; };
  return {{"p50", put(v.Quantile(0.5))},
          {"p99", put(v.Quantile(0.99))},
          {"max", put(v.Quantile(1.0))}};
}

// σ = ζ + φ + T_SD (81) as the run measured it (the medians of the plans'
// delays and of the solves, the camera's bound), beside the scenario's σ and
// the shift this node's (88) window used.
nlohmann::json SigmaJson(const NodeSummary& s) {
  const std::optional<double> zeta_us = s.comm_delay_us.Quantile(0.5);
  const std::optional<double> phi_ms = s.solve_ms.Quantile(0.5);
  nlohmann::json j = {{"scenario_s", s.sigma_s},
                      {"window_shift_s", s.sigma_shift_s},
                      {"t_sd_s", s.sensor_delay_bound_s},
                      {"zeta_p50_s", zeta_us ? nlohmann::json(*zeta_us * 1e-6) : nullptr},
                      {"phi_p50_s", phi_ms ? nlohmann::json(*phi_ms * 1e-3) : nullptr},
                      {"measured_s", nullptr}};
  if (zeta_us && phi_ms) j["measured_s"] = *zeta_us * 1e-6 + *phi_ms * 1e-3 + s.sensor_delay_bound_s;
  return j;
}

// fleet.mode neighbourhood: ε_ij of (25) over the run and the share of
// them that met (27); null for a node that estimated no neighbour.
nlohmann::json MismatchJson(const NodeSummary& s) {
  if (s.epsilon.empty()) return nullptr;
  return {{"epsilon", Spread(s.epsilon)},
          {"epsilon_positions", Spread(s.epsilon_positions)},
          {"samples", s.epsilon.count()},
          {"check_27_held", s.check_27_held},
          {"check_27_held_fraction",
           static_cast<double>(s.check_27_held) / static_cast<double>(s.epsilon.count())}};
}

}  // namespace

nlohmann::json NodeSummaryJson(const NodeSummary& s, const wire::DecodeStats& datagrams) {
  return {{"vehicle", s.vehicle},
          {"steps", s.steps},
          {"missed_deadlines", s.missed},
          {"fallbacks", s.fallbacks},
          {"neutral_steps", s.neutral_steps},
          {"stale_measurement_steps", s.stale_measurement_steps},
          {"reference_lag_s", s.reference_lag_s},
          {"neighbour_lost_events", s.lost_events},
          {"iterations", {{"total", s.iterations_total}, {"max", s.iterations_max}}},
          {"solve_ms", Spread(s.solve_ms)},
          {"measurement_age_ms", Spread(s.measurement_age_ms)},
          {"comm_delay_us", Spread(s.comm_delay_us)},
          {"plan_age_at_use_ms", Spread(s.plan_age_at_use_ms)},
          {"sigma_81", SigmaJson(s)},
          {"mismatch_25", MismatchJson(s)},
          {"plans_sent", {{"datagrams", s.plans_sent}, {"bytes", s.plan_bytes_sent}}},
          {"repeats_sent", s.repeats_sent},
          {"commands_resent", s.commands_resent},
          {"commands_not_played", s.commands_not_played},
          {"datagrams", DatagramsJson(datagrams)}};
}

std::string NodeSummaryLines(const NodeSummary& s, const wire::DecodeStats& d) {
  std::ostringstream o;
  o << "node " << s.vehicle << ": steps " << s.steps << " missed " << s.missed << " lost_events "
    << s.lost_events << '\n'
    << "node " << s.vehicle << ": datagrams accepted " << d.accepted << " rejected "
    << d.total_rejected();
  for (int i = 0; i < wire::kRejectReasons; ++i) {
    if (d.rejected[i]) o << ' ' << ToString(static_cast<wire::Reject>(i)) << ' ' << d.rejected[i];
  }
  o << '\n';
  return o.str();
}

nlohmann::json PlantSummaryJson(const PlantCore& plant) {
  return {{"vehicles", plant.plant().num_vehicles()},
          {"steps", plant.steps()},
          {"overruns", plant.overruns()},
          {"holdover_steps", plant.holdover_steps()},
          {"receiver_failsafes", plant.receiver_failsafes()},
          {"frames_out_of_order", plant.frames_out_of_order()}};
}

nlohmann::json LinkFaultsJson(const LinkFaultCounts& c) {
  return {{"datagrams", c.datagrams}, {"lost", c.lost},           {"burst_lost", c.burst_lost},
          {"blackout", c.blackout},   {"delayed", c.delayed},     {"reordered", c.reordered},
          {"duplicated", c.duplicated}, {"corrupted", c.corrupted}};
}

nlohmann::json DriverJson(const ProcessDriver& d) {
  nlohmann::json j = {{"datagrams", DatagramsJson(d.ep.decode_stats())},
                      {"sync", SyncJson(d.clock.health())},
                      // Receive times from the kernel (SO_TIMESTAMPNS), and the
                      // datagrams that came without one (their read time used).
                      {"rx_kernel_stamps", d.ep.kernel_stamps()},
                      {"rx_unstamped", d.ep.unstamped()}};
  if (d.faults().active()) j["link_faults"] = LinkFaultsJson(d.faults().counts());
  return j;
}

nlohmann::json SyncJson(const SyncHealth& h) {
  nlohmann::json j = {{"ever_synced", h.ever_synced},
                      {"synced_at_end", h.synced},
                      {"losses", h.losses},
                      {"master_stepped", h.master_stepped}};
  if (h.last_loss_local_us) {
    j["last_loss"] = h.last_loss;
    j["last_loss_local_s"] = *h.last_loss_local_us * 1e-6;
  }
  return j;
}

nlohmann::json VisionSummaryJson(const VisionCore& vision) {
  return {{"cameras", vision.cameras()},
          {"frames_captured", vision.frames_captured()},
          {"frames_dropped", vision.frames_dropped()},
          {"truth_gaps", vision.truth_gaps()}};
}

nlohmann::json RadioSummaryJson(const RadioCore& radio) {
  return {{"channels", radio.channels()},
          {"frames", radio.frames()},
          {"frames_lost", radio.frames_lost()},
          {"commands", radio.commands_received()},
          {"commands_invalid", radio.commands_invalid()},
          {"commands_wrong_sender", radio.commands_wrong_sender()},
          {"commands_unsynced", radio.commands_unsynced()},
          {"commands_repeated", radio.commands_repeated()}};
}

}  // namespace drhc
