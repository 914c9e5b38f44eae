// The lockstep run: a whole scenario in one process, in virtual time, with
// the cores the processes run (PlantCore, VisionCore, RadioCore and one
// NodeCore per vehicle) exchanging the same envelopes through the seeded link
// model (common/link/seeded_network.h), and writing the same logs and
// summaries as the processes into a run folder. This file is only a
// scheduler: every behaviour is in the cores. Faster than real time and deterministic: a scenario and seed
// fix every log (the compute time is modeled; see LockstepSettings).
//
// Every 1 ms plant step (global time t, from LockstepSettings::start_s):
//   1. datagrams due by t are delivered to their cores;
//   2. on a radio frame, the radio core ticks;
//   3. at t = k·δ (t ≥ 0) every node steps; what it sends leaves at
//      t + t_c; every 10 ms the nodes' neighbour watchdogs run;
//   4. the plant core steps from t; the vision core ticks at t + step.
// Envelopes to a party the scenario does not have (a node of a vehicle
// outside the fleet) are not sent.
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
