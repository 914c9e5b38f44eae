// Message kinds of the wire protocol (DESIGN.md section 7). Plain structs; the
// codec (codec.h) turns them into datagrams and back. Times are global time in
// µs (int64); positions in m, angles in rad, voltages in V.
#pragma once

#include <array>
#include <cstdint>
#include <variant>
#include <vector>

namespace drhc::wire {

enum class MessageType : std::uint8_t {
  kTimeBeacon = 1,
  kTimeSyncRequest = 2,
  kTimeSyncReply = 3,
  kTruth = 4,
  kMeasurement = 5,
  kStatePlan = 6,
  kCommand = 7,
  kActuation = 8,
  kHeartbeat = 9,
  kPing = 10,
  kPong = 11,
  kNodeStatus = 12,
};

inline constexpr int kMaxStateSize = 8;     // entries of a state vector
inline constexpr int kMaxInputSize = 4;     // entries of an input vector
inline constexpr int kMaxPlanSamples = 64;  // samples in a plan or command
inline constexpr int kMaxStatusNeighbours = 32;  // neighbours in a NodeStatus

// The master's clock, broadcast at a fixed rate (the leader's clock in 6.1).
struct TimeBeacon {
  std::int64_t master_time_us = 0;
  bool operator==(const TimeBeacon&) const = default;
};
// 4-timestamp exchange: T1 (client send), T2 (master receive), T3 (master send).
struct TimeSyncRequest {
  std::int64_t t1_us = 0;
  bool operator==(const TimeSyncRequest&) const = default;
};
struct TimeSyncReply {
  std::int64_t t1_us = 0, t2_us = 0, t3_us = 0;
  bool operator==(const TimeSyncReply&) const = default;
};
// What a vehicle's inputs came from over the plant's last step. The plant
// knows it for a simulated vehicle, whose Commands it plays itself; a
// radio-driven vehicle's come from radio_bridge, which the plant cannot see.
enum class Played : std::uint8_t {
  kUnknown = 0,  // a radio-driven vehicle
  kNeutral = 1,  // no command (before the first, or after T_cmd without one)
  kCommand = 2,  // the Command that started at command_start_us
};
// Ground truth of one vehicle from the plant.
struct Truth {
  std::uint16_t vehicle = 0;
  std::int64_t time_us = 0;
  std::vector<double> state;  // ≤ kMaxStateSize
  std::vector<double> input;  // applied, ≤ kMaxInputSize
  Played played = Played::kUnknown;
  std::int64_t command_start_us = 0;  // global µs; with Played::kCommand only
  bool operator==(const Truth&) const = default;
};
// One camera frame of one vehicle, stamped with its capture time.
struct Measurement {
  std::uint16_t vehicle = 0;
  std::int64_t capture_time_us = 0;
  std::array<double, 3> pose{};      // x, y, θ
  std::array<double, 3> velocity{};  // ẋ, ẏ, θ̇ by finite differences
  bool operator==(const Measurement&) const = default;
};
// A node's state and planned positions, shared with its neighbours.
struct StatePlan {
  std::uint16_t vehicle = 0;
  std::int64_t state_time_us = 0;
  std::vector<double> state;  // ≤ kMaxStateSize
  std::int64_t plan_start_us = 0;
  std::uint32_t plan_dt_us = 0;
  std::vector<std::array<float, 2>> positions;  // planned (x, y), ≤ kMaxPlanSamples
  float solve_ms = 0.0f;
  std::uint16_t iterations = 0;
  std::uint8_t status = 0;
  // The planned inputs, samples × num_inputs (row k held over
  // [plan_start + k·dt, plan_start + (k+1)·dt)), ≤ kMaxPlanSamples samples;
  // none (num_inputs 0) unless the neighbours estimate this vehicle's inputs
  // (fleet.mode neighbourhood: the mismatch ε of (25) compares them).
  std::uint8_t num_inputs = 0;  // 0..kMaxInputSize
  std::vector<float> inputs;
  bool operator==(const StatePlan&) const = default;
};
// An input trajectory over global time for the radio to play out.
struct Command {
  std::uint16_t vehicle = 0;
  std::int64_t start_us = 0;
  std::uint32_t dt_us = 0;
  std::uint8_t num_inputs = 0;  // 1..kMaxInputSize
  std::vector<float> inputs;    // samples × num_inputs, ≤ kMaxPlanSamples samples
  bool operator==(const Command&) const = default;
};
// Voltages the radio applied at time_us, for the plant; and what they came
// from, as a Truth says it (radio_bridge.report_played sends the same to the
// vehicle's node, which then knows which of its Commands the radio played).
struct Actuation {
  std::uint16_t vehicle = 0;
  std::int64_t time_us = 0;
  std::vector<double> voltages;  // ≤ kMaxInputSize
  Played played = Played::kUnknown;
  std::int64_t command_start_us = 0;  // global µs; with Played::kCommand only
  bool operator==(const Actuation&) const = default;
};
struct Heartbeat {
  std::uint8_t role = 0;
  std::uint8_t health = 0;
  bool operator==(const Heartbeat&) const = default;
};
struct Ping {
  std::uint32_t id = 0;
  std::int64_t sent_us = 0;
  bool operator==(const Ping&) const = default;
};
struct Pong {
  std::uint32_t id = 0;
  std::int64_t ping_sent_us = 0;
  std::int64_t pong_sent_us = 0;
  bool operator==(const Pong&) const = default;
};

// One neighbour in a node's status: its state as the node's table sees it
// at the step (NeighbourState, common/node/neighbours.h: 0 unknown, 1 FRESH,
// 2 STALE, 3 LOST) and how long ago its last plan arrived (ms, capped at
// kMaxStatusAgeMs).
struct NeighbourStatus {
  std::uint16_t vehicle = 0;
  std::uint8_t state = 0;
  float age_ms = 0.0f;
  bool operator==(const NeighbourStatus&) const = default;
};
inline constexpr float kMaxStatusAgeMs = 1e5f;
// A node's step as a watcher (the viewer) sees it: the step's solve, the
// node's counters so far, and what it knows of its inputs. Sent only to the
// viewer, once per step.
struct NodeStatus {
  inline static constexpr std::uint8_t kFallback = 1;  // flags: the step used the fallback plan
  inline static constexpr std::uint8_t kNeutral = 2;   // flags: the step commanded neutral
  std::uint16_t vehicle = 0;
  std::int64_t step_us = 0;  // t_s of the step
  float solve_ms = 0.0f;     // the step's compute time as its log has it
  std::uint16_t iterations = 0;
  std::uint8_t status = 0;  // SolveStatus (common/solver/solver.h)
  std::uint8_t flags = 0;
  std::uint32_t missed = 0, fallbacks = 0;  // deadlines missed, fallback steps, so far
  float measurement_age_ms = -1.0f;  // at the step; < 0: no measurement yet
  // The largest one-way delay (send stamp → arrival) of the StatePlans
  // received since the last step, ms; < 0: none arrived.
  float comm_delay_ms = -1.0f;
  // The process clock's bound on |global estimate − master| (µs, capped at
  // 1e6); 0 in lockstep, where there is one exact clock.
  float sync_error_us = 0.0f;
  std::vector<NeighbourStatus> neighbours;  // ≤ kMaxStatusNeighbours
  bool operator==(const NodeStatus&) const = default;
};

using Payload = std::variant<TimeBeacon, TimeSyncRequest, TimeSyncReply, Truth, Measurement,
                             StatePlan, Command, Actuation, Heartbeat, Ping, Pong, NodeStatus>;

// The type byte of a payload (the variant index + 1).
inline MessageType TypeOf(const Payload& p) { return static_cast<MessageType>(p.index() + 1); }

}  // namespace drhc::wire
