// Ceres Solver's Levenberg-Marquardt behind the Solver facade, for the
// comparison the dense backend is measured against (solver_bench's
// CASE/ceres, the frozen-problem test). The same problem, box and stops as
// dense_lm: bounds through Ceres's parameter bounds, the normal equations
// factored by a dense Cholesky, the relative-decrease stop as Ceres's
// function_tolerance, the wall-clock budget as max_solver_time_in_seconds,
// one thread. The Ceres problem is built once per structure and solved again
// from each warm start.
//
// Not linked into the fleet's binaries (solver.h's BoxBackend says why).
#pragma once

#include "common/solver/solver.h"

namespace drhc {

// Makes the Ceres backend for SolverOptions::external; it reads the options'
// lm_* stops and time budget.
BoxBackendFactory CeresBackend();

}  // namespace drhc
