#include "common/sim/radio.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace drhc {

RadioConfig DirectChannel(const RadioConfig& radio, int num_inputs) {
  RadioConfig c = radio;
  c.dac_bits = 24;
  c.rate_limit_v_per_s = 1e9;
  c.valid_commands_to_arm = 1;
  c.frame_hz = 1000.0;  // the plant's step
  c.neutral_v = Eigen::VectorXd::Zero(num_inputs);
  return c;
}

RadioChannel::RadioChannel(RadioConfig cfg)
    : cfg_(std::move(cfg)), nu_(static_cast<int>(cfg_.neutral_v.size())) {
  if (nu_ < 1 || nu_ > wire::kMaxInputSize || !(cfg_.frame_hz > 0) || cfg_.dac_bits < 1 ||
      cfg_.dac_bits > 24 || !(cfg_.range_max_v > cfg_.range_min_v) ||
      !(cfg_.rate_limit_v_per_s > 0) || cfg_.valid_commands_to_arm < 1 ||
      !(cfg_.command_timeout_s > 0) || !(cfg_.max_command_age_s > 0) ||
      !cfg_.neutral_v.allFinite()) {
    throw std::invalid_argument(
        "radio config: bad frame rate, D/A bits or range, rate limit, "
        "K, T_cmd or neutral");
  }
  for (int i = 0; i < nu_; ++i) cfg_.neutral_v[i] = Quantize(cfg_.neutral_v[i]);
  output_ = cfg_.neutral_v;
}

double RadioChannel::Quantize(double v) const {
  const double lo = cfg_.range_min_v, hi = cfg_.range_max_v;
  const double levels = std::ldexp(1.0, cfg_.dac_bits) - 1.0;
  const double code = std::round((std::clamp(v, lo, hi) - lo) / (hi - lo) * levels);
  return lo + code * (hi - lo) / levels;
}

double RadioChannel::Lsb() const {
  return (cfg_.range_max_v - cfg_.range_min_v) / (std::ldexp(1.0, cfg_.dac_bits) - 1.0);
}

bool RadioChannel::OnCommand(const wire::Command& cmd, std::int64_t now_us,
                             std::int64_t local_us) {
  if (cmd.num_inputs != nu_ || cmd.inputs.empty() || cmd.dt_us == 0 ||
      cmd.inputs.size() % nu_ != 0) {
    return false;
  }
  for (float v : cmd.inputs) {
    if (!std::isfinite(v)) return false;
  }
  const double age_s = (now_us - cmd.start_us) * 1e-6;
  const std::int64_t end_us =
      cmd.start_us + static_cast<std::int64_t>(cmd.inputs.size() / nu_) * cmd.dt_us;
  if (age_s > cfg_.max_command_age_s || end_us <= now_us || age_s < -1.0)
    return false;  // stale or from the future
  // A command older than the one playing or waiting (overtaken on the link)
  // would replay the past: it does not count.
  const std::int64_t newest = pending_ ? pending_->start_us : command_ ? command_->start_us : INT64_MIN;
  if (cmd.start_us <= newest) return false;
  // A command that starts later (retarded actuation (17)) waits for its start;
  // the current one plays until then.
  Promote(now_us);
  if (cmd.start_us > now_us) {
    pending_ = cmd;
  } else {
    command_ = cmd;
  }
  last_valid_local_us_ = local_us;
  if (++valid_count_ >= cfg_.valid_commands_to_arm) armed_ = true;
  return true;
}

void RadioChannel::Promote(std::int64_t now_us) {
  if (pending_ && pending_->start_us <= now_us) {
    command_ = std::move(pending_);
    pending_.reset();
  }
}

void RadioChannel::Disarm() {
  command_.reset();
  pending_.reset();
  armed_ = false;
  valid_count_ = 0;
  last_valid_local_us_ = INT64_MIN;
  neutral_ = true;
  output_ = cfg_.neutral_v;
}

Eigen::VectorXd RadioChannel::Frame(std::int64_t now_us, std::int64_t local_us) {
  Promote(now_us);
  const bool fresh = last_valid_local_us_ != INT64_MIN &&
                     (local_us - last_valid_local_us_) * 1e-6 <= cfg_.command_timeout_s;
  if (!armed_ || !fresh || !command_) {
    // Fail safe: straight to neutral, and re-arm only after K fresh commands
    // (armed but with only a pending command: neutral until it starts).
    if (armed_ && !fresh) {
      armed_ = false;
      valid_count_ = 0;
    }
    neutral_ = true;
    output_ = cfg_.neutral_v;
    return output_;
  }
  neutral_ = false;
  const int samples = static_cast<int>(command_->inputs.size()) / nu_;
  const int k =
      std::clamp(static_cast<int>((now_us - command_->start_us) / command_->dt_us), 0, samples - 1);
  const double step = cfg_.rate_limit_v_per_s / cfg_.frame_hz;
  for (int i = 0; i < nu_; ++i) {
    const double target = std::clamp(static_cast<double>(command_->inputs[k * nu_ + i]),
                                     cfg_.range_min_v, cfg_.range_max_v);
    const double limited = std::clamp(target, output_[i] - step, output_[i] + step);
    // Round towards the previous output so the D/A step never exceeds the
    // rate limit (both values are on the D/A grid).
    const double q = Quantize(limited);
    output_[i] = std::abs(q - output_[i]) <= step
                     ? q
                     : Quantize(limited - std::copysign(Lsb(), limited - output_[i]));
  }
  return output_;
}

}  // namespace drhc
