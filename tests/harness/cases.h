// The closed-loop cases of the foundation, set up as the thesis writes them:
//   (a) section 2.5: two angle-only hovercraft, θ_r = π/2 (38), start (37),
//       N_c = 3 (36); H2 follows H1's shared plan with θ_12 = 0 (33).
//   (b) wheeled circle (76) with the desired angle (66), weights (75), start
//       (73), N_c = 4 (58).
//   (c) one hovercraft leader with cost (87) along (91) past the obstacle
//       (90), starting on the far side of the obstacle from (2.5, 2.75). It
//       runs 19 s: at 20 s (91) turns into a 1 m/s climb that leaves a 5 m
//       arena in two seconds, and a 1 s horizon starts chasing it at 19 s.
// Plants use true parameters perturbed from nominal by the seed.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include "common/cost/terms.h"
#include "common/rhc/presets.h"
#include "common/rhc/shooting.h"
#include "tests/harness/closed_loop.h"

namespace drhc {

struct CaseOptions : PresetOptions {
  std::uint64_t seed = 1;
  double duration_s = 0.0;  // 0: the case's default
  bool measured_compute_delay = true;
  double fixed_compute_delay_s = 0.005;
  bool flat = false;             // case (b): flat outputs instead of input splines
  double start_offset_m = 0.15;  // case (c): sideways offset of the start
  SolverBackend backend = SolverBackend::kIpopt;
  IpoptLinearSolver ipopt_linear_solver = IpoptLinearSolver::kDense;
  IpoptMuOracle ipopt_mu_oracle = IpoptMuOracle::kProbing;
  BoxBackendFactory external_backend;  // SolverOptions::external (Ceres)
  // The solver's wall-clock budget, where the case sets it (the hovercraft
  // obstacle and follower cases); none: the preset's.
  std::optional<double> time_budget_s;
  std::function<std::int64_t()> allocations;  // ClosedLoopConfig::allocations
  decltype(ClosedLoopConfig::on_step) on_step;  // ClosedLoopConfig::on_step
};

struct CaseResult {
  ClosedLoopLog log;
  // Obstacles of the case, for plots and checks (empty if none).
  std::vector<ObstacleConfig> obstacles;
};

CaseResult RunAngleRegulation(const CaseOptions& opt);
CaseResult RunWheeledCircle(const CaseOptions& opt);
CaseResult RunHovercraftObstacle(const CaseOptions& opt);
// The follower case's geometry: 1, 2 or 4 neighbours moving rigidly with
// the circle (76) round center, the follower's slot 0.2 rad behind on the
// circle, and r_ij, the slot's distances to the neighbours (reachable).
struct FollowerGeometry {
  Eigen::Vector2d center;
  std::function<Eigen::Vector2d(double)> slot;
  std::vector<std::function<Eigen::Vector2d(double)>> neighbours;
  std::vector<double> r_ij;
};
FollowerGeometry FollowerOnCircle(int neighbours);

// A wheeled follower (57) in FollowerOnCircle's geometry, starting
// slot_offset_m outward of its slot.
struct FollowerCase {
  CaseResult result;
  FollowerGeometry geometry;
};
FollowerCase RunFollowerOnCircle(const CaseOptions& opt, int neighbours, double slot_offset_m);

// The controllers of the cases are the presets (common/rhc/presets.h).
// On (76) at t = 0, heading along it at its speed: a start without the
// approach transient, for comparing parameterizations.
WheeledModel::State Circle76RollingStart();
// One CSV row per control step and vehicle: t_s, vehicle, state, reference,
// input, solver statistics.
void WriteCsv(const ClosedLoopLog& log, std::ostream& out);

}  // namespace drhc
