// The lockstep run: a whole scenario in one process, in virtual time, with
// the components the processes run (Plant, VisionEmulator, RadioChannel and
// one NodeCore per vehicle) exchanging the same messages through a seeded
// model of the network, and writing the same logs as the processes into a
// run folder. Faster than real time and deterministic: a scenario and seed
// fix every log (the compute time is modeled; see LockstepSettings).
//
// Every 1 ms plant step (global time t, from LockstepSettings::start_s):
//   1. datagrams due by t are delivered (Measurement, Truth and StatePlan to
//      nodes, Command to the radio or, for a simulated vehicle, straight to
//      its channel in the plant, Actuation to the plant);
//   2. on a radio frame, every channel plays out (with seeded loss), and its
//      output reaches the plant after the link latency;
//   3. at t = k·δ (t ≥ 0) every node steps; what it sends leaves at
//      t + t_c;
//   4. the plant advances one step; Truth goes to the camera (or to a
//      simulated vehicle's node) at truth_hz; released camera frames go to
//      the nodes.
// Differences from a process run, by construction: one exact clock (no
// synchronization error), the modeled t_c in place of the measured one, and
// no time budget on Ipopt (a wall-clock limit would make runs differ).
#pragma once

#include <string>

#include "common/config/scenario.h"

namespace drhc {

struct LockstepResult {
  std::int64_t steps = 0;             // node steps, all nodes
  std::int64_t missed = 0;            // missed deadlines, all nodes
  std::int64_t datagrams = 0;         // delivered
  std::int64_t radio_lost = 0;        // radio frames lost on the link
  double wall_s = 0.0;                // how long the run took
  std::vector<double> wall_solve_ms;  // Ipopt's wall time per step, all nodes
};

// Runs sc until end_s (global time) and writes into out_dir: the plant,
// camera and radio logs under the scenario's log names, node_ID.csv,
// node_ID_rx.csv and node_ID.out per vehicle. Throws std::runtime_error if a
// log cannot be written.
LockstepResult RunLockstepFleet(const Scenario& sc, const std::string& out_dir, double end_s);

}  // namespace drhc
