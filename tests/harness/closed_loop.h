// In-process closed loop in virtual time: the plants integrate the true
// models (RK4 at 1 kHz, discontinuous Coulomb friction) and every controller
// steps each δ with the on-the-fly rule (18): the state is sampled at t_s,
// the previous plan keeps being applied until the new one is ready at
// t_s + t_c, then the new plan takes over. Neighbours see each other's plans
// from the previous step (what they would have received over the network).
//
// t_c is the measured controller step time (as on the testbed) or a fixed value, for
// runs that must repeat bit for bit. This is the seed of the lockstep mode.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/models/integrate.h"
#include "common/rhc/controller.h"

namespace drhc {

struct ClosedLoopConfig {
  double duration_s = 30.0;
  double period_s = 0.1;        // δ
  double plant_step_s = 0.001;  // RK4 step of the plant
  bool measured_compute_delay = true;
  double fixed_compute_delay_s = 0.005;
  // A counter read before and after each controller step (the benchmark's
  // count of operator new calls), or none.
  std::function<std::int64_t()> allocations;
  // Called after each controller step with the problem it has just solved
  // (frozen until that vehicle's next step) and the warm start its solve
  // began from: the frozen-problem tests solve it again with every backend.
  std::function<void(int vehicle, double t_s, const LeastSquaresNlp& problem,
                     const WarmStart& start)>
      on_step;
};

// One control step of one vehicle.
struct StepRecord {
  double t_s = 0.0;
  int vehicle = 0;
  Eigen::VectorXd x;             // true state at t_s (what the controller sampled)
  Eigen::VectorXd ref;           // reference state at t_s (empty if none)
  Eigen::VectorXd u;             // first input of the plan it produced
  double solve_ms = 0.0;         // Ipopt's solve, wall clock
  double step_ms = 0.0;          // the whole controller step (cost refresh, warm start, solve)
  double compute_delay_s = 0.0;  // t_c used by the on-the-fly switch
  int iterations = 0;
  SolveStatus status = SolveStatus::kSuccess;
  double cost = 0.0;
  bool fallback = false, neutral = false;
  std::int64_t allocations = 0;  // heap allocations during the step (when counted)
};

struct ClosedLoopLog {
  std::vector<std::string> state_names, input_names;
  std::vector<StepRecord> steps;
  int num_vehicles = 0;
  // Records of one vehicle, in time order.
  std::vector<const StepRecord*> Vehicle(int i) const {
    std::vector<const StepRecord*> out;
    for (const StepRecord& s : steps) {
      if (s.vehicle == i) out.push_back(&s);
    }
    return out;
  }
};

template <class Model, class Policy = ShootingPolicy<Model>>
class ClosedLoop {
 public:
  using State = typename Model::State;
  using Input = typename Model::Input;
  using Controller = RhcController<Model, Policy>;
  // Builds vehicle i's context at t_s from everyone's latest shared plans.
  using ContextFn = std::function<StepContext(int i, double t_s, const std::vector<Plan>& shared)>;

  struct Vehicle {
    Vehicle(Model p, Model nominal, ControllerConfig c, State x0)
        : plant(p), controller(nominal, std::move(c)), x(x0) {}
    Model plant;  // true parameters, discontinuous friction
    Controller controller;
    State x;
    StepResult result;  // the last step's, its buffers reused by the next
  };

  ClosedLoop(ClosedLoopConfig cfg, ContextFn context) : cfg_(cfg), context_(std::move(context)) {}

  void AddVehicle(Model plant, Model nominal, ControllerConfig ctrl, State x0) {
    vehicles_.push_back(std::make_unique<Vehicle>(plant, nominal, std::move(ctrl), x0));
  }

  ClosedLoopLog Run() {
    ClosedLoopLog log;
    log.num_vehicles = static_cast<int>(vehicles_.size());
    const size_t n = vehicles_.size();
    std::vector<Plan> active(n), shared(n), next(n);
    std::vector<double> switch_time(n, 0.0);
    const int steps = static_cast<int>(std::llround(cfg_.duration_s / cfg_.period_s));
    const int substeps =
        std::max(1, static_cast<int>(std::llround(cfg_.period_s / cfg_.plant_step_s)));
    const double h = cfg_.period_s / substeps;
    for (int k = 0; k < steps; ++k) {
      const double t_s = k * cfg_.period_s;
      for (size_t i = 0; i < n; ++i) {
        Vehicle& v = *vehicles_[i];
        const StepContext ctx = context_(static_cast<int>(i), t_s, shared);
        const std::int64_t allocations_before = cfg_.allocations ? cfg_.allocations() : 0;
        const auto t0 = std::chrono::steady_clock::now();
        StepResult& r = v.result;
        v.controller.Step(t_s, v.x, ctx, &r);
        const double step_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const std::int64_t allocations = cfg_.allocations ? cfg_.allocations() - allocations_before : 0;
        if (cfg_.on_step) {
          cfg_.on_step(static_cast<int>(i), t_s, v.controller.problem(), v.controller.last_start());
        }
        const double t_c = std::clamp(
            cfg_.measured_compute_delay ? step_s : cfg_.fixed_compute_delay_s, 0.0, cfg_.period_s);
        StepRecord rec;
        rec.t_s = t_s;
        rec.vehicle = static_cast<int>(i);
        rec.x = v.x;
        if (ctx.reference) rec.ref = ctx.reference(t_s);
        rec.u = r.plan.InputAt(t_s);
        rec.solve_ms = 1e3 * r.solve.solve_time_s;
        rec.step_ms = 1e3 * step_s;
        rec.compute_delay_s = t_c;
        rec.iterations = r.solve.iterations;
        rec.status = r.solve.status;
        rec.cost = r.solve.cost;
        rec.fallback = r.fallback;
        rec.neutral = r.neutral;
        rec.allocations = allocations;
        log.steps.push_back(std::move(rec));
        next[i] = r.plan;
        switch_time[i] = t_s + t_c;
      }
      for (size_t i = 0; i < n; ++i) {
        Vehicle& v = *vehicles_[i];
        for (int j = 0; j < substeps; ++j) {
          const double t = t_s + j * h;
          const Plan& plan = t < switch_time[i] ? active[i] : next[i];
          Input u = plan.empty() ? Input::Zero() : Input(plan.InputAt(t));
          u = u.cwiseMax(v.plant.InputLower()).cwiseMin(v.plant.InputUpper());
          const State before = v.x;
          v.x = Rk4Step(v.plant, v.x, u, h);
          v.plant.ApplyStiction(before, u, &v.x);
        }
        active[i] = next[i];
      }
      shared = active;
    }
    return log;
  }

  const Vehicle& vehicle(int i) const { return *vehicles_[i]; }

 private:
  ClosedLoopConfig cfg_;
  ContextFn context_;
  std::vector<std::unique_ptr<Vehicle>> vehicles_;
};

}  // namespace drhc
