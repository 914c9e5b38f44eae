// solver_bench: warm-started closed-loop step sequences, timed per controller
// step (cost refresh + warm start + Ipopt solve). Each benchmark runs one
// closed loop and reports the per-step median_ms, p99_ms and max_ms, the p99
// after the first 5 s (steady_p99_ms: without the start-up transient), the
// mean Ipopt iterations, and the tracking RMS over the second half.
//
//   build/bin/solver_bench --benchmark_format=json
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "common/models/perturb.h"
#include "common/rhc/reference.h"
#include "tests/harness/cases.h"
#include "tests/harness/metrics.h"
#include "common/util/percentile.h"

namespace drhc {
namespace {

constexpr double kDuration = 30.0;  // s of closed loop per benchmark (300 steps)
constexpr double kSettle = 5.0;     // s: steps after this count as steady state

void Report(benchmark::State& state, const ClosedLoopLog& log, PositionIndex pos) {
  std::vector<double> ms, steady_ms;
  double iterations = 0.0;
  for (const StepRecord& s : log.steps) {
    ms.push_back(s.step_ms);
    if (s.t_s >= kSettle) steady_ms.push_back(s.step_ms);
    iterations += s.iterations;
  }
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
  ClosedLoop<WheeledModel, Policy> loop(
      lc, [](int, double, const std::vector<Plan>&) { return CircleContext(); });
  const WheeledParams p = nominal_plant ? WheeledParams{} : PerturbWithinBounds(WheeledParams{}, 1);
  loop.AddVehicle(WheeledModel(p, Friction::kDiscontinuous), WheeledModel(), std::move(c), x0);
  return loop.Run();
}

const WheeledModel::State kStart73 = (WheeledModel::State() << 2.051, 0.815, 0, 0, 0).finished();

void BM_WheeledLeader(benchmark::State& state) {
  for (auto _ : state) {
    const ClosedLoopLog log = RunWheeled<ShootingPolicy<WheeledModel>>(WheeledCircleController({}),
                                                                       kStart73, false, kDuration);
    Report(state, log, {0, 1});
  }
}

void BM_WheeledLeaderFlat(benchmark::State& state) {
  // The flat form does not yet track under model mismatch (see README), so
  // it runs against the nominal plant from a rolling start on the circle.
  const ControllerConfig c = WheeledFlatController({});
  for (auto _ : state) {
    const ClosedLoopLog log =
        RunWheeled<FlatWheeledPolicy>(c, Circle76RollingStart(), true, kDuration);
    Report(state, log, {0, 1});
  }
}

// The same spline problem as WheeledLeader from the same rolling start and
// nominal plant as WheeledLeaderFlat, for a like-for-like comparison.
void BM_WheeledLeaderRollingStart(benchmark::State& state) {
  for (auto _ : state) {
    const ClosedLoopLog log = RunWheeled<ShootingPolicy<WheeledModel>>(
        WheeledCircleController({}), Circle76RollingStart(), true, kDuration);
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

void BM_HovercraftLeaderObstacle(benchmark::State& state) {
  for (auto _ : state) {
    const CaseResult r = RunHovercraftObstacle({});
    Report(state, r.log, {HovercraftModel::kX, HovercraftModel::kY});
  }
}

// A wheeled follower (57) with 1, 2 or 4 neighbours moving rigidly with the
// circle (76); r_ij are the distances of its desired slot (0.2 rad behind
// on the circle) to them, so the formation is reachable.
void BM_Follower(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Eigen::Vector2d c(1.6, 1.2);
  auto on_circle = [c](double radius, double lag_rad) {
    return [c, radius, lag_rad](double t) {
      return Eigen::Vector2d(c + radius *
                                     Eigen::Vector2d(std::cos(t - lag_rad), std::sin(t - lag_rad)));
    };
  };
  const auto slot = on_circle(0.75, 0.2);
  const std::vector<std::function<Eigen::Vector2d(double)>> all = {
      on_circle(0.75, 0.0), on_circle(0.9, 0.25), on_circle(0.75, 0.4), on_circle(0.6, 0.15)};
  std::vector<std::function<Eigen::Vector2d(double)>> neighbours(all.begin(), all.begin() + n);
  std::vector<double> r_ij;
  for (const auto& nb : neighbours) r_ij.push_back((slot(0.0) - nb(0.0)).norm());
  const ControllerConfig cfg = WheeledFollowerController(r_ij);
  ClosedLoopConfig lc;
  lc.duration_s = kDuration;
  for (auto _ : state) {
    ClosedLoop<WheeledModel> loop(lc, [neighbours](int, double, const std::vector<Plan>&) {
      StepContext ctx;
      ctx.neighbours = neighbours;
      return ctx;
    });
    const Eigen::Vector2d p0 = slot(0.0);
    WheeledModel::State x0;
    x0 << p0.x(), p0.y(), -0.2 + std::numbers::pi / 2, 13.0, 17.0;
    loop.AddVehicle(WheeledModel(PerturbWithinBounds(WheeledParams{}, 1), Friction::kDiscontinuous),
                    WheeledModel(), cfg, x0);
    const ClosedLoopLog log = loop.Run();
    Report(state, log, {0, 1});
    // Formation error at the end: mean |‖p − p_j‖ − r_ij| over the edges.
    const StepRecord& last = log.steps.back();
    double e = 0.0;
    for (int j = 0; j < n; ++j) {
      e += std::abs((last.x.head<2>() - neighbours[j](last.t_s)).norm() -
                    cfg.cost.formation[j].r_ij_m);
    }
    state.counters["formation_error_m"] = e / n;
  }
}

BENCHMARK(BM_WheeledLeader)->Name("WheeledLeader")->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WheeledLeaderFlat)
    ->Name("WheeledLeaderFlat")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WheeledLeaderRollingStart)
    ->Name("WheeledSplineRollingStart")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HovercraftLeaderObstacle)
    ->Name("HovercraftLeaderObstacle")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Follower)
    ->Name("Follower")
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NaiveIpopt)->Name("NaiveIpopt")->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace drhc

BENCHMARK_MAIN();
