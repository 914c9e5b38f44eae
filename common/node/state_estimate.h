// A node's own state at time t (the step start t_s, or t_s + δ for retarded
// actuation), from the (delayed) camera measurements, predicted from the
// latest capture time to t with the nominal model and the inputs this node
// actually commanded, as the actuator link delivers them (delay
// compensation). With compensation off it is the measurement as it is (the
// thesis's uncompensated runs).
//
// The camera gives the pose and finite-difference world velocities
// (ẋ, ẏ, θ̇); each model rebuilds its state from them (StateFromCamera). By
// default a Kalman filter (CameraFilter) smooths them: at 25 Hz with 2 mm of
// pose noise, central differences carry ≈ 3.5 cm/s of velocity noise, and
// a hovercraft holding its place 10 cm from its neighbours chases it (the
// followers of hovercraft_formation_3 turn at ≈ 1 rad/s on average at rest;
// with noise-free poses they hold still within 1 mm); offset-free, it also
// learns an input disturbance (see CameraFilter). A simulated vehicle (mixed
// reality) gets its exact state from the plant instead (OnExactState), taken
// as it is and predicted the same way; offset-free, it too has d learned.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <numbers>
#include <optional>
#include <utility>

#include "common/clock/time_grid.h"
#include "common/models/angle.h"
#include "common/models/hovercraft.h"
#include "common/models/integrate.h"
#include "common/models/wheeled.h"
#include "common/rhc/plan.h"
#include "common/wire/messages.h"

namespace drhc {

// Wheeled: v = ẋ cos θ + ẏ sin θ, ω_R,L = (v ± l_w θ̇)/R.
inline WheeledModel::State StateFromCamera(const WheeledModel& model, const wire::Measurement& m) {
  const WheeledParams& p = model.params();
  const double th = m.pose[2];
  const double v = m.velocity[0] * std::cos(th) + m.velocity[1] * std::sin(th);
  WheeledModel::State x;
  x << m.pose[0], m.pose[1], th, (v - p.half_axle_m * m.velocity[2]) / p.wheel_radius_m,
      (v + p.half_axle_m * m.velocity[2]) / p.wheel_radius_m;
  return x;
}

// Hovercraft [u v r x y θ]: the world velocity rotated into the body frame.
inline HovercraftModel::State StateFromCamera(const HovercraftModel&, const wire::Measurement& m) {
  const double th = m.pose[2], c = std::cos(th), s = std::sin(th);
  HovercraftModel::State x;
  x << c * m.velocity[0] + s * m.velocity[1], -s * m.velocity[0] + c * m.velocity[1], m.velocity[2],
      m.pose[0], m.pose[1], th;
  return x;
}

// Angle-only [r θ]: the camera's θ and its finite-difference rate.
inline AngleModel::State StateFromCamera(const AngleModel&, const wire::Measurement& m) {
  return AngleModel::State(m.velocity[2], m.pose[2]);
}

// The pose rows of each model's state the camera measures (x, y, θ; the
// angle model has θ only); the last one is the heading, compared modulo 2π.
template <class Model>
struct PoseRows;
template <>
struct PoseRows<WheeledModel> {
  static constexpr std::array<int, 3> kRows{WheeledModel::kX, WheeledModel::kY,
                                            WheeledModel::kTheta};
};
template <>
struct PoseRows<HovercraftModel> {
  static constexpr std::array<int, 3> kRows{HovercraftModel::kX, HovercraftModel::kY,
                                            HovercraftModel::kTheta};
};
template <>
struct PoseRows<AngleModel> {
  static constexpr std::array<int, 1> kRows{AngleModel::kTheta};
};

// The filter's process noise, as white-noise densities per state (unit²/s):
// on the rates, what the nominal model gets wrong (parameters off within
// their identification bounds, unmodelled friction), σ ≈ 0.03 m/s (0.3
// rad/s) of velocity (yaw-rate) error built up per second; 1 mm (5 mrad)
// per √s on the pose. The wheel speeds take the same ground-speed noise
// through the wheel radius.
inline constexpr double kRateNoiseMps = 0.03, kYawRateNoiseRadps = 0.3;
inline constexpr double kPoseNoiseM = 1e-3, kHeadingNoiseRad = 5e-3;

inline WheeledModel::State ProcessNoise(const WheeledModel& m) {
  const double w = kRateNoiseMps / m.params().wheel_radius_m;  // rad/s per √s
  WheeledModel::State q;
  q << kPoseNoiseM * kPoseNoiseM, kPoseNoiseM * kPoseNoiseM, kHeadingNoiseRad * kHeadingNoiseRad,
      w * w, w * w;
  return q;
}
inline HovercraftModel::State ProcessNoise(const HovercraftModel&) {
  HovercraftModel::State q;
  q << kRateNoiseMps * kRateNoiseMps, kRateNoiseMps * kRateNoiseMps,
      kYawRateNoiseRadps * kYawRateNoiseRadps, kPoseNoiseM * kPoseNoiseM, kPoseNoiseM * kPoseNoiseM,
      kHeadingNoiseRad * kHeadingNoiseRad;
  return q;
}
inline AngleModel::State ProcessNoise(const AngleModel&) {
  return AngleModel::State(kYawRateNoiseRadps * kYawRateNoiseRadps,
                           kHeadingNoiseRad * kHeadingNoiseRad);
}

// The camera as the filter sees it: pose noise σ (the vision emulator's
// sigma_position_m and sigma_angle_rad; a floor of 0.1 mm and 1 mrad keeps
// the update well-posed when the emulator's noise is off). Off: each
// measurement is taken as it is.
//
// Offset-free (input_disturbance): the filter also estimates an offset d
// the actuators add to every input, f(x, u + d), a random walk of
// kDisturbanceNoiseV per √s starting from 0 ± kDisturbanceInitialV, and the
// controller predicts its horizon with it. It absorbs what the nominal model
// gets wrong in steady state (a motor gain off by its identification bound)
// where a fast state forgets any correction within a frame: a wheel settles
// in 1/a2 ≈ 46 ms. Only models that take an input offset (wheeled).
struct CameraFilter {
  bool enabled = false;
  double sigma_position_m = 0.002;
  double sigma_angle_rad = 0.01;
  bool input_disturbance = false;
};
inline constexpr double kDisturbanceNoiseV = 0.1, kDisturbanceInitialV = 0.5;

// Whether a model takes an input offset (WheeledModel::set_input_offset).
template <class Model>
concept TakesInputOffset = requires(Model m, typename Model::Input d) {
  m.set_input_offset(d);
};

// What lies between a sent command and the vehicle's motors, as the
// estimator models it: the link's delay (radio latency plus half a playout
// frame, since each frame holds its sample) and the per-channel rate limit;
// and the radio's fail-safe (common/sim/radio.h): it plays nothing until the
// K-th Command since it last went neutral for want of them
// (valid_commands_to_arm), and goes to neutral, taken as zero input as in
// every scenario, T_cmd after the last one it received (command_timeout_s).
// The default is a direct link that plays the first Command and never times
// out; a simulated vehicle's direct channel keeps the radio's T_cmd.
struct ActuatorLink {
  double delay_s = 0.0;
  double rate_limit_v_per_s = std::numeric_limits<double>::infinity();
  int commands_to_arm = 1;  // K
  double command_timeout_s = std::numeric_limits<double>::infinity();  // T_cmd
  // With frames (period > 0): the radio's output changes only at global
  // k·frame_period_s + frame_phase_s, to the sample in force then, by at most
  // the rate limit × a period; delay_s is then the latency alone.
  double frame_period_s = 0.0, frame_phase_s = 0.0;
};

template <class Model>
class StateEstimator {
 public:
  using State = typename Model::State;
  using Input = typename Model::Input;
  // The filter's state: the model's, then the input disturbance d.
  static constexpr int kNa = Model::kNx + Model::kNu;
  using Covariance = Eigen::Matrix<double, kNa, kNa>;

  StateEstimator(Model nominal, bool compensate_delay, ActuatorLink link = {},
                 CameraFilter filter = {})
      : model_(nominal),
        compensate_(compensate_delay),
        link_(link),
        filter_(filter),
        disturbance_(filter.enabled && filter.input_disturbance && TakesInputOffset<Model>),
        delay_us_(static_cast<std::int64_t>(std::llround(link.delay_s * 1e6))),
        commands_to_arm_(std::max(link.commands_to_arm, 1)),
        frame_us_(std::llround(link.frame_period_s * 1e6)),
        phase_us_(std::llround(link.frame_phase_s * 1e6)) {}

  // A camera measurement. Filtered: the estimate at the previous capture is
  // predicted to this one (the model, the commands as the link delivered
  // them) and corrected by the measured pose; the first measurement starts
  // it with the camera's own velocities. Older than the estimate: ignored.
  void OnMeasurement(const wire::Measurement& m) {
    if (latest_ && m.capture_time_us <= latest_->time_us) return;
    const State z = StateFromCamera(model_, m);
    // After a gap longer than kMaxGapUs (the camera was stopped) the filter
    // starts over from this measurement: predicting across the gap costs a
    // step per millisecond of it and is worth nothing.
    if (!filter_.enabled || !latest_ || m.capture_time_us - latest_->time_us > kMaxGapUs) {
      if (filter_.enabled) StartFilter();
      SetLatest(m.capture_time_us, z);
      return;
    }
    State x = Predict(*latest_, m.capture_time_us, &P_);
    CorrectPose(z, &x);
    SetLatest(m.capture_time_us, x);
  }
  // An exact state at time_us (a simulated vehicle's plant truth), taken as
  // it is. Offset-free, the filter still learns d from how far the
  // prediction from the last one missed it. played (and command_start_us):
  // what the plant says the vehicle's inputs came from up to time_us.
  void OnExactState(const State& x, std::int64_t time_us,
                    wire::Played played = wire::Played::kUnknown,
                    std::int64_t command_start_us = 0) {
    if (latest_ && time_us <= latest_->time_us) return;
    NotePlayed(time_us, played, command_start_us,
               latest_ ? std::optional<std::int64_t>(latest_->time_us) : std::nullopt);
    if (disturbance_ && latest_ && time_us - latest_->time_us <= kMaxGapUs) {
      CorrectExact(x, Predict(*latest_, time_us, &P_));
    } else if (disturbance_) {
      StartFilter();
    }
    SetLatest(time_us, x);
  }
  // The radio's word on what it played at time_us (radio_bridge.report_played;
  // a radio-driven vehicle), read as a simulated vehicle's Truth is
  // (NotePlayed). The radio changes its output only at its frames, so what a
  // report shows changed at that frame: a late plan is in force from it, and
  // a neutral spell (T_cmd ran out, the radio disarmed) starts at it. Reports
  // older than the last are ignored (the link may reorder them).
  void OnPlayedReport(std::int64_t time_us, wire::Played played, std::int64_t command_start_us) {
    if (last_report_us_ && time_us <= *last_report_us_) return;
    last_report_us_ = time_us;
    NotePlayed(time_us, played, command_start_us, time_us);
  }
  // A plan whose inputs apply from effective_s (global s) on: on the fly,
  // when it was sent (the previous plan until then); retarded, at its start.
  // sent_s (global s; effective_s if absent): when it left, from which the
  // radio's T_cmd runs. Without a word from the vehicle (a truth, a report)
  // the radio is taken to receive every Command: it arms when the K-th
  // since the start, or since a silence longer than T_cmd (it went neutral
  // and disarmed), is sent, and plays none of them before.
  void OnCommanded(const Plan& plan, double effective_s, std::optional<double> sent_s = {}) {
    const double sent = sent_s.value_or(effective_s);
    if (last_sent_s_ && sent - *last_sent_s_ > link_.command_timeout_s) sent_since_neutral_ = 0;
    last_sent_s_ = sent;
    Sent s{effective_s, std::llround(plan.start_time_s * 1e6), plan};
    s.sent_s = sent;
    if (++sent_since_neutral_ > commands_to_arm_) s.armed_from_s = commanded_.back().armed_from_s;
    commanded_.push_back(std::move(s));
    if (sent_since_neutral_ == commands_to_arm_) {  // this one arms the radio
      for (int k = 0; k < commands_to_arm_ && k < static_cast<int>(commanded_.size()); ++k) {
        commanded_.rbegin()[k].armed_from_s = sent;
      }
    }
    while (commanded_.size() > 64) commanded_.pop_front();
  }
  // Whether the Command that starts at start_us (global µs) is one a truth
  // or report showed never played (so far: it may still come late).
  bool ShownNotPlayed(std::int64_t start_us) const {
    for (auto it = commanded_.rbegin(); it != commanded_.rend(); ++it) {
      if (it->start_us == start_us) return it->not_played;
    }
    return false;
  }
  // How many plans a truth showed never played (lost on the link) or
  // played later than sent (late), so far.
  int plans_not_played() const { return plans_not_played_; }
  // State at t_us (global µs); nullopt before the first measurement.
  std::optional<State> At(std::int64_t t_us) const {
    if (!latest_) return std::nullopt;
    if (!compensate_) return latest_->x;
    return Predict(*latest_, t_us, nullptr);
  }
  // The latest measured (or filtered) state, not predicted.
  std::optional<State> Measured() const {
    if (!latest_) return std::nullopt;
    return latest_->x;
  }
  std::optional<std::int64_t> measurement_age_us(std::int64_t now_us) const {
    if (!latest_) return std::nullopt;
    return now_us - latest_->time_us;
  }
  // The filter's covariance at the latest capture (zero when unfiltered).
  const Covariance& covariance() const { return P_; }
  // The estimated input disturbance d (V; zero unless offset-free).
  const Input& input_offset() const { return d_; }
  bool offset_free() const { return disturbance_; }

 private:
  static constexpr auto kRows = PoseRows<Model>::kRows;
  static constexpr int kM = static_cast<int>(kRows.size());

  // The latest state (a measurement, an exact state, or the filter's
  // estimate at that instant) and the actuator output then, which every
  // prediction from it starts with.
  struct Latest {
    std::int64_t time_us = 0;
    State x;
    Input u;
  };
  // The output at time_us comes from running the link over the settling
  // time before it. It is fixed once latest_ is: a command in force before
  // a capture was sent before it, so before its frame arrived.
  void SetLatest(std::int64_t time_us, const State& x) {
    constexpr std::int64_t kSettleUs = 200'000;
    std::int64_t t = time_us - kSettleUs;
    Input u = Commanded(t - delay_us_).value_or(Input::Zero());
    for (; t < time_us; t += kStepUs) u = LinkStep(u, t);
    latest_ = Latest{time_us, x, u};
  }
  // The latest state predicted to to_us in 1 ms steps with the actuator
  // output then: the commands sent, delayed by the link and rate-limited.
  // With P, the covariance goes along: P ← F P Fᵀ + Q h per step.
  State Predict(const Latest& from, std::int64_t to_us, Covariance* P) const {
    State x = from.x;
    Input u = from.u;
    const double h = kStepUs * 1e-6;
    const State q = ProcessNoise(model_) * h;
    for (std::int64_t t = from.time_us; t < to_us; t += kStepUs) {
      u = LinkStep(u, t);  // the output over [t, t + step)
      if (P != nullptr) {
        typename Model::StateJacobian A;
        typename Model::InputJacobian B;
        x = Rk4Step(model_, x, u, h, &A, &B);
        // [x; d]⁺ = [A B; 0 I] [x; d]: d enters as an input.
        Covariance F = Covariance::Identity();
        F.template topLeftCorner<Model::kNx, Model::kNx>() = A;
        if (disturbance_) F.template topRightCorner<Model::kNx, Model::kNu>() = B;
        *P = F * *P * F.transpose();
        P->diagonal().template head<Model::kNx>() += q;
        if (disturbance_) {
          P->diagonal().template tail<Model::kNu>().array() +=
              kDisturbanceNoiseV * kDisturbanceNoiseV * h;
        }
      } else {
        x = Rk4Step(model_, x, u, h);
      }
    }
    return x;
  }
  // The first filtered estimate: the pose as measured, the rates as the
  // camera's differences give them, with what a second of process noise
  // builds up as their uncertainty.
  void StartFilter() {
    P_.setZero();
    P_.diagonal().template head<Model::kNx>() = ProcessNoise(model_);
    for (int i = 0; i < kM; ++i) P_(kRows[i], kRows[i]) = PoseVariance(i);
    if (disturbance_) {
      P_.diagonal().template tail<Model::kNu>().setConstant(kDisturbanceInitialV *
                                                            kDisturbanceInitialV);
    }
  }
  double PoseVariance(int i) const {
    const double s = i == kM - 1 ? std::max(filter_.sigma_angle_rad, 1e-3)
                                 : std::max(filter_.sigma_position_m, 1e-4);
    return s * s;
  }
  // The Kalman update of P for a measurement H·[x; d] with noise R (Joseph
  // form); returns the correction K·innovation, whose d part it applies.
  template <int M>
  Eigen::Matrix<double, kNa, 1> Update(const Eigen::Matrix<double, M, kNa>& H,
                                       const Eigen::Matrix<double, M, M>& R,
                                       const Eigen::Matrix<double, M, 1>& innovation) {
    const Eigen::Matrix<double, M, M> S = H * P_ * H.transpose() + R;
    const Eigen::Matrix<double, kNa, M> K = P_ * H.transpose() * S.inverse();
    const Covariance I_KH = Covariance::Identity() - K * H;
    P_ = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();
    const Eigen::Matrix<double, kNa, 1> step = K * innovation;
    if (disturbance_) {
      d_ += step.template tail<Model::kNu>();
      if constexpr (TakesInputOffset<Model>) model_.set_input_offset(d_);
    }
    return step;
  }
  // The measured pose rows of z against the prediction x.
  void CorrectPose(const State& z, State* x) {
    Eigen::Matrix<double, kM, kNa> H = Eigen::Matrix<double, kM, kNa>::Zero();
    Eigen::Matrix<double, kM, 1> innovation;
    Eigen::Matrix<double, kM, kM> R = Eigen::Matrix<double, kM, kM>::Zero();
    for (int i = 0; i < kM; ++i) {
      H(i, kRows[i]) = 1.0;
      innovation[i] = z[kRows[i]] - (*x)[kRows[i]];
      R(i, i) = PoseVariance(i);
    }
    // The heading modulo 2π: the camera wraps it to (−π, π].
    innovation[kM - 1] = std::remainder(innovation[kM - 1], 2.0 * std::numbers::pi);
    *x += Update<kM>(H, R, innovation).template head<Model::kNx>();
    // Back onto the camera's branch of the heading.
    const int th = kRows[kM - 1];
    (*x)[th] = z[th] + std::remainder((*x)[th] - z[th], 2.0 * std::numbers::pi);
  }
  // A full, exact state z against the prediction (σ 1e-6 in each state's
  // unit keeps the update well-posed): only d is learned, the state becomes z.
  void CorrectExact(const State& z, const State& predicted) {
    constexpr double kExactSigma = 1e-6;
    Eigen::Matrix<double, Model::kNx, kNa> H = Eigen::Matrix<double, Model::kNx, kNa>::Zero();
    H.template leftCols<Model::kNx>().setIdentity();
    State innovation = z - predicted;
    const int th = kRows[kM - 1];
    innovation[th] = std::remainder(innovation[th], 2.0 * std::numbers::pi);
    const Eigen::Matrix<double, Model::kNx, Model::kNx> R =
        Eigen::Matrix<double, Model::kNx, Model::kNx>::Identity() * (kExactSigma * kExactSigma);
    Update<Model::kNx>(H, R, innovation);
  }
  // What the plant played up to time_us corrects which plan was in force
  // then. A plan sent after the one played whose time had come (kPlayGraceS
  // ago: a clean link's trip, under 1 ms, is not a loss) never reached the
  // vehicle, lost or late on the link: not in force. The plan played, if it
  // was taken for one of those, came late: in force from the change, placed
  // halfway between the last word on it (since_us: the last truth or
  // report) and this one. Neutral (the channel's command timeout ran out)
  // ends the plan last shown playing at the change; it and the plans before
  // it did play, and only those after it never did (with none shown
  // playing yet, none did). A plan shown playing again after its neutral
  // spell is in force again. A Command this estimator never saw (from
  // before a restart) changes nothing.
  void NotePlayed(std::int64_t time_us, wire::Played played, std::int64_t start_us,
                  std::optional<std::int64_t> since_us) {
    if (played == wire::Played::kUnknown) return;
    const double t_s = time_us * 1e-6;
    const double changed_s = since_us ? 0.5 * (*since_us + time_us) * 1e-6 : t_s;
    auto match = commanded_.rend();
    if (played == wire::Played::kCommand) {
      shown_playing_us_ = start_us;
      match = std::find_if(commanded_.rbegin(), commanded_.rend(),
                           [&](const Sent& s) { return s.start_us == start_us; });
      if (match == commanded_.rend()) return;
      if (match->not_played) {
        match->not_played = false;
        match->from_s = changed_s;
      }
      match->armed_from_s = std::min(match->armed_from_s, changed_s);  // the radio had armed
      match->until_s = std::numeric_limits<double>::infinity();
    } else {
      match = std::find_if(commanded_.rbegin(), commanded_.rend(), [&](const Sent& s) {
        return shown_playing_us_ && s.start_us <= *shown_playing_us_;
      });
      if (match != commanded_.rend() && match->start_us == shown_playing_us_) {
        match->until_s = std::min(match->until_s, changed_s);
      }
    }
    // Every plan after match whose time had come: not in force, counted once.
    for (auto it = commanded_.rbegin(); it != match; ++it) {
      if (it->from_s + kPlayGraceS <= t_s && !it->not_played) {
        it->not_played = true;
        ++plans_not_played_;
      }
    }
  }
  // The newest plan in force at t_us (global µs), at t_us; neutral
  // (nullopt) before any, before the radio armed, T_cmd after the last
  // Command sent by then, and where a truth or report showed it.
  std::optional<Input> Commanded(std::int64_t t_us) const {
    const double t_s = t_us * 1e-6;
    const auto last_sent = std::find_if(commanded_.rbegin(), commanded_.rend(),
                                        [&](const Sent& s) { return s.sent_s <= t_s; });
    if (last_sent != commanded_.rend() && t_s - last_sent->sent_s > link_.command_timeout_s) {
      return std::nullopt;
    }
    for (auto it = commanded_.rbegin(); it != commanded_.rend(); ++it) {
      if (it->from_s <= t_s && !it->not_played) {
        if (t_s < it->armed_from_s || t_s >= it->until_s) return std::nullopt;
        return Input(it->plan.InputAt(t_s));
      }
    }
    return std::nullopt;
  }
  // The actuator output at t_us, one step after it was u: towards the
  // delayed command by at most the rate limit.
  Input LinkStep(const Input& u, std::int64_t t_us) const {
    if (frame_us_ > 0) {
      // The output reaching the vehicle at t left the radio at g; it changed
      // only if a frame fell in (g − step, g].
      const std::int64_t g = t_us - delay_us_;
      const std::int64_t k = FloorDiv(g - phase_us_, frame_us_);
      if (k == FloorDiv(g - kStepUs - phase_us_, frame_us_)) return u;
      const std::optional<Input> target = Commanded(k * frame_us_ + phase_us_);
      if (!target) return Input::Zero();  // neutral bypasses the rate limit
      const double max_frame_step = link_.rate_limit_v_per_s * frame_us_ * 1e-6;
      return u + (*target - u).cwiseMax(-max_frame_step).cwiseMin(max_frame_step);
    }
    const double max_step = link_.rate_limit_v_per_s * kStepUs * 1e-6;
    const std::optional<Input> target = Commanded(t_us - delay_us_);
    if (!target) return Input::Zero();  // neutral bypasses the rate limit
    return u + (*target - u).cwiseMax(-max_step).cwiseMin(max_step);
  }

  static constexpr std::int64_t kStepUs = 1000;  // prediction step
  static constexpr double kPlayGraceS = 0.005;   // see NotePlayed
  // Longest gap between two measurements the filter predicts across, µs.
  static constexpr std::int64_t kMaxGapUs = 1'000'000;

  Model model_;
  bool compensate_;
  ActuatorLink link_;
  CameraFilter filter_;
  bool disturbance_;  // offset-free: d is estimated
  Input d_ = Input::Zero();
  std::int64_t delay_us_;
  std::optional<Latest> latest_;
  Covariance P_ = Covariance::Zero();
  // A plan sent as a Command: in force from from_s (global s) unless a
  // truth showed the plant never played it.
  struct Sent {
    double from_s;
    std::int64_t start_us;  // the Command's start, global µs
    Plan plan;
    bool not_played = false;
    // Neutral from here on (global s): a truth or radio report showed it end.
    double until_s = std::numeric_limits<double>::infinity();
    double sent_s = 0.0;  // when it left (global s)
    // When the radio armed for it (global s): the K-th Command's send since
    // it was last neutral for want of them; never, until that is sent.
    double armed_from_s = std::numeric_limits<double>::infinity();
  };
  std::deque<Sent> commanded_;
  int plans_not_played_ = 0;
  std::optional<std::int64_t> last_report_us_;  // OnPlayedReport's last, global µs
  std::optional<std::int64_t> shown_playing_us_;  // the newest start shown playing
  int commands_to_arm_;                // K
  std::int64_t frame_us_, phase_us_;    // the radio's frames (0: none)
  int sent_since_neutral_ = 0;         // Commands sent since the radio last disarmed
  std::optional<double> last_sent_s_;  // the last Command's send time (global s)
};

using WheeledStateEstimator = StateEstimator<WheeledModel>;

}  // namespace drhc
