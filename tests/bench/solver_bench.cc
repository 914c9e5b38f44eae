// solver_bench: warm-started closed-loop step sequences, timed per controller
// step (cost refresh + warm start + solve). Each benchmark runs one closed
// loop and reports the per-step median_ms, p99_ms and max_ms, the p99 after
// the first 5 s (steady_p99_ms: without the start-up transient), the mean
// solver iterations, the heap allocations per step after 5 s (allocs, every
// malloc of the process, counted below), and the tracking RMS over the
// second half.
// Every case runs with each backend in one run: CASE/ipopt (the lean Ipopt
// path: dense LDLᵀ linear solver, probing μ oracle), CASE/ipopt_mumps (the
// path before it: MUMPS, quality-function oracle), CASE/ipopt_mumps_probing
// (MUMPS with the probing oracle: the two changes' shares apart),
// CASE/dense_lm (the dense Levenberg-Marquardt) and CASE/ceres (Ceres
// Solver's Levenberg-Marquardt with the same stops, tests/bench/ceres_lm.h).
//
//   build/bin/solver_bench --benchmark_format=json
#include <benchmark/benchmark.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cerrno>
#include <numbers>

#include "common/models/perturb.h"
#include "common/rhc/reference.h"
#include "common/util/percentile.h"
#include "tests/bench/ceres_lm.h"
#include "tests/harness/cases.h"
#include "tests/harness/metrics.h"

namespace drhc {

// Every heap allocation of this process, counted (the steps' allocations are
// the counter's difference around them).
std::atomic<std::int64_t> g_allocations{0};

}  // namespace drhc

// The counter sits under malloc itself, so that it sees every allocation:
// operator new (which calls malloc), Eigen's dynamic matrices (which call
// malloc directly, not operator new) and Ipopt's. These definitions in the
// executable take the place of glibc's for the whole process; each counts,
// then calls glibc's own implementation. free needs no counting.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);

void* malloc(std::size_t size) {
  drhc::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  drhc::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  drhc::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  drhc::g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  return memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  void* p = memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}

namespace drhc {
namespace {

std::int64_t Allocations() { return g_allocations.load(std::memory_order_relaxed); }

constexpr double kDuration = 30.0;  // s of closed loop per benchmark (300 steps)
constexpr double kSettle = 5.0;     // s: steps after this count as steady state

void Report(benchmark::State& state, const ClosedLoopLog& log, PositionIndex pos) {
  std::vector<double> ms, steady_ms;
  double iterations = 0.0, steady_allocations = 0.0, allocating_steps = 0.0;
  for (const StepRecord& s : log.steps) {
    ms.push_back(s.step_ms);
    if (s.t_s >= kSettle) {
      steady_ms.push_back(s.step_ms);
      steady_allocations += static_cast<double>(s.allocations);
      if (s.allocations > 0) allocating_steps += 1.0;
    }
    iterations += s.iterations;
  }
  state.counters["allocs"] = steady_ms.empty() ? 0.0 : steady_allocations / steady_ms.size();
  // Steps after 5 s that allocated at all: a mean of a few can be one step.
  state.counters["allocating_steps"] = allocating_steps;
  state.counters["steady_p99_ms"] = Percentile(steady_ms, 0.99).value_or(0.0);
  state.counters["median_ms"] = Percentile(ms, 0.5).value_or(0.0);
  state.counters["p99_ms"] = Percentile(ms, 0.99).value_or(0.0);
  state.counters["max_ms"] = *std::max_element(ms.begin(), ms.end());
  state.counters["iterations"] = iterations / log.steps.size();
  state.counters["steps"] = static_cast<double>(log.steps.size());
  state.counters["unusable"] = ComputeMetrics(log, pos, 0.0, {}).unusable_solves;
  const double end = log.steps.back().t_s;
  state.counters["rms_m"] = ComputeMetrics(log, pos, end / 2, {}).tracking_rms_window_m;
}

StepContext CircleContext() {
  StepContext ctx;
  ctx.reference = PositionStateReference(ThesisCircle76(), WheeledModel::kNx);
  return ctx;
}

// The wheeled leader of case (b): circle (76), start (73), seeded true plant.
template <class Policy>
ClosedLoopLog RunWheeled(ControllerConfig c, const WheeledModel::State& x0, bool nominal_plant,
                         double duration_s) {
  ClosedLoopConfig lc;
  lc.duration_s = duration_s;
  lc.allocations = Allocations;
  ClosedLoop<WheeledModel, Policy> loop(
      lc, [](int, double, const std::vector<Plan>&) { return CircleContext(); });
  const WheeledParams p = nominal_plant ? WheeledParams{} : PerturbWithinBounds(WheeledParams{}, 1);
  loop.AddVehicle(WheeledModel(p, Friction::kDiscontinuous), WheeledModel(), std::move(c), x0);
  return loop.Run();
}

const WheeledModel::State kStart73 = (WheeledModel::State() << 2.051, 0.815, 0, 0, 0).finished();

// One backend of the comparison, as it appears in the benchmark's name.
struct Backend {
  std::string name;
  SolverBackend solver;
  IpoptLinearSolver linear = IpoptLinearSolver::kDense;
  IpoptMuOracle oracle = IpoptMuOracle::kProbing;
  BoxBackendFactory external;  // Ceres
};

ControllerConfig With(ControllerConfig c, const Backend& b) {
  c.solver.backend = b.solver;
  c.solver.ipopt_linear_solver = b.linear;
  c.solver.ipopt_mu_oracle = b.oracle;
  c.solver.external = b.external;
  return c;
}

CaseOptions Options(const Backend& b) {
  CaseOptions opt;
  opt.backend = b.solver;
  opt.ipopt_linear_solver = b.linear;
  opt.ipopt_mu_oracle = b.oracle;
  opt.external_backend = b.external;
  opt.allocations = Allocations;
  return opt;
}

void BM_WheeledLeader(benchmark::State& state, const Backend& backend) {
  for (auto _ : state) {
    const ClosedLoopLog log = RunWheeled<ShootingPolicy<WheeledModel>>(
        With(WheeledCircleController({}), backend), kStart73, false, kDuration);
    Report(state, log, {0, 1});
  }
}

void BM_WheeledLeaderFlat(benchmark::State& state, const Backend& backend) {
  // The flat form does not yet track under model mismatch (docs/limits.md), so
  // it runs against the nominal plant from a rolling start on the circle.
  const ControllerConfig c = With(WheeledFlatController({}), backend);
  for (auto _ : state) {
    const ClosedLoopLog log =
        RunWheeled<FlatWheeledPolicy>(c, Circle76RollingStart(), true, kDuration);
    Report(state, log, {0, 1});
  }
}

// The same spline problem as WheeledLeader from the same rolling start and
// nominal plant as WheeledLeaderFlat, for a like-for-like comparison.
void BM_WheeledLeaderRollingStart(benchmark::State& state, const Backend& backend) {
  for (auto _ : state) {
    const ClosedLoopLog log = RunWheeled<ShootingPolicy<WheeledModel>>(
        With(WheeledCircleController({}), backend), Circle76RollingStart(), true,
        kDuration);
    Report(state, log, {0, 1});
  }
}

// Ipopt as it comes: L-BFGS Hessian, default options, every solve cold (zero
// inputs), no time budget. Fewer steps: it is slow.
void BM_NaiveIpopt(benchmark::State& state) {
  ControllerConfig c = WheeledCircleController({});
  c.solver.hessian = HessianMode::kLimitedMemory;
  c.solver.defaults_only = true;
  c.solver.time_budget_s = 0.0;
  c.warm_start = false;
  for (auto _ : state) {
    const ClosedLoopLog log = RunWheeled<ShootingPolicy<WheeledModel>>(c, kStart73, false, 10.0);
    Report(state, log, {0, 1});
  }
}

void BM_HovercraftLeaderObstacle(benchmark::State& state, const Backend& backend) {
  for (auto _ : state) {
    const CaseResult r = RunHovercraftObstacle(Options(backend));
    Report(state, r.log, {HovercraftModel::kX, HovercraftModel::kY});
  }
}

// A wheeled follower (57) with 1, 2 or 4 neighbours moving rigidly with the
// circle (76), starting in its slot (tests/harness/cases.h).
void BM_Follower(benchmark::State& state, const Backend& backend, int n) {
  CaseOptions opt = Options(backend);
  opt.duration_s = kDuration;
  for (auto _ : state) {
    const FollowerCase f = RunFollowerOnCircle(opt, n, 0.0);
    const ClosedLoopLog& log = f.result.log;
    Report(state, log, {0, 1});
    // Formation error at the end: mean |‖p − p_j‖ − r_ij| over the edges.
    const StepRecord& last = log.steps.back();
    double e = 0.0;
    for (int j = 0; j < n; ++j) {
      e += std::abs((last.x.head<2>() - f.geometry.neighbours[j](last.t_s)).norm() -
                    f.geometry.r_ij[j]);
    }
    state.counters["formation_error_m"] = e / n;
  }
}

// CASE/ipopt, CASE/ipopt_mumps, CASE/dense_lm and CASE/ceres for every case
// the dense backends can take (the flat form has general constraints: Ipopt only; the
// naive baseline is Ipopt as it comes, MUMPS included).
const bool kRegistered = [] {
  const auto ms = [](benchmark::internal::Benchmark* b) {
    b->Iterations(1)->Unit(benchmark::kMillisecond);
  };
  const std::vector<Backend> backends = {
      {"ipopt", SolverBackend::kIpopt, IpoptLinearSolver::kDense, IpoptMuOracle::kProbing, {}},
      {"ipopt_mumps", SolverBackend::kIpopt, IpoptLinearSolver::kMumps,
       IpoptMuOracle::kQualityFunction, {}},
      {"ipopt_mumps_probing", SolverBackend::kIpopt, IpoptLinearSolver::kMumps,
       IpoptMuOracle::kProbing, {}},
      {"dense_lm", SolverBackend::kDenseLm, IpoptLinearSolver::kDense, IpoptMuOracle::kProbing,
       {}},
      {"ceres", SolverBackend::kDenseLm, IpoptLinearSolver::kDense, IpoptMuOracle::kProbing,
       CeresBackend()}};
  for (const Backend& backend : backends) {
    const std::string& b = backend.name;
    ms(benchmark::RegisterBenchmark(("WheeledLeader/" + b).c_str(), BM_WheeledLeader, backend));
    ms(benchmark::RegisterBenchmark(("WheeledSplineRollingStart/" + b).c_str(),
                                    BM_WheeledLeaderRollingStart, backend));
    ms(benchmark::RegisterBenchmark(("HovercraftLeaderObstacle/" + b).c_str(),
                                    BM_HovercraftLeaderObstacle, backend));
    for (const int n : {1, 2, 4}) {
      ms(benchmark::RegisterBenchmark(("Follower/" + std::to_string(n) + "/" + b).c_str(),
                                      BM_Follower, backend, n));
    }
  }
  ms(benchmark::RegisterBenchmark("WheeledLeaderFlat/ipopt", BM_WheeledLeaderFlat,
                                  backends[0]));
  ms(benchmark::RegisterBenchmark("WheeledLeaderFlat/ipopt_mumps", BM_WheeledLeaderFlat,
                                  backends[1]));
  ms(benchmark::RegisterBenchmark("NaiveIpopt", BM_NaiveIpopt));
  return true;
}();

}  // namespace
}  // namespace drhc

BENCHMARK_MAIN();
