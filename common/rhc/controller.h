// The receding-horizon controller of one vehicle: Step(t_s, x(t_s), context)
// -> plan. It never reads a clock and never touches a socket, so the node
// process and the in-process closed loop run the same code.
//
// Each step: refresh the cost terms for the horizon [t_s, t_s + T], warm
// start from the previous solution shifted to t_s (with Ipopt's multipliers),
// solve within the time budget. An unusable solve keeps the previous plan
// (which is in absolute time, so it is already "shifted"); after
// failures_before_neutral unusable solves in a row the plan is neutral. A
// solve cut short (iteration limit, budget) whose last iterate costs less
// than its start is applied (DescendedFromStart).
#pragma once

#include <Eigen/Core>
#include <optional>

#include "common/models/angle.h"
#include "common/models/hovercraft.h"
#include "common/models/wheeled.h"
#include "common/rhc/cost_set.h"
#include "common/rhc/flat_wheeled.h"
#include "common/rhc/plan.h"
#include "common/rhc/problem.h"
#include "common/rhc/shooting.h"
#include "common/solver/solver.h"

namespace drhc {

struct ControllerConfig {
  HorizonConfig horizon;  // T, N_c, N_i (58)/(80)
  double period_s = 0.1;  // δ
  SolverOptions solver;
  CostConfig cost;
  int failures_before_neutral = 3;
  // Start each solve from the previous plan shifted by δ (and Ipopt's
  // multipliers). false: every solve starts cold, as a naive baseline.
  bool warm_start = true;
  // How many starts a cold solve (no previous plan: the first step, or after
  // neutral) tries: the cold guess, then each input channel held constant at
  // a quarter of its range above or below the middle, in every sign pattern
  // (Policy::ColdGuess(p, k)). The lowest usable cost wins (SolveCold). A
  // cold problem is not convex: from rest at (77) the wheeled leader's first
  // problem has minima at 0.126, 0.159, 0.306, 0.373 and 0.410, and
  // projected Levenberg-Marquardt from zero inputs ends in the third
  // (DenseLmTest.ColdStartsTakeTheLeaderAtRestTo77sLowestMinimum). 0: the
  // backend's default, 5 on dense_lm, where a cold solve costs about 2.5 ms
  // (50 iterations), and 1 (the cold guess only) on Ipopt, where it costs
  // 30-60 iterations of about 1 ms and whose interior path from the cold
  // guess finds the lowest of those minima.
  int cold_starts = 0;
};

// ControllerConfig::cold_starts with its default resolved.
inline int ColdStartsOf(const ControllerConfig& c) {
  if (c.cold_starts > 0) return c.cold_starts;
  return c.solver.backend == SolverBackend::kDenseLm ? 5 : 1;
}

struct StepResult {
  Plan plan;  // what to apply from now on
  SolveResult solve;
  bool fallback = false;  // solve unusable: the previous plan is kept
  bool neutral = false;   // repeated failures (or none yet): neutral inputs
};

// Where each model keeps its position and heading.
template <class Model>
struct ModelLayout;
template <>
struct ModelLayout<WheeledModel> {
  static constexpr PositionIndex kPos{WheeledModel::kX, WheeledModel::kY};
  static constexpr int kTheta = WheeledModel::kTheta;
};
template <>
struct ModelLayout<HovercraftModel> {
  static constexpr PositionIndex kPos{HovercraftModel::kX, HovercraftModel::kY};
  static constexpr int kTheta = HovercraftModel::kTheta;
};
template <>
struct ModelLayout<AngleModel> {
  static constexpr PositionIndex kPos{AngleModel::kTheta, AngleModel::kTheta};  // no position
  static constexpr int kTheta = AngleModel::kTheta;
};

// Warm-start policies: how each parameterization re-anchors a previous
// decision vector at a later start time.
template <class Model>
struct ShootingPolicy {
  using Param = ShootingParameterization<Model>;
  static constexpr bool kColdGuessIsNeutral = true;  // zero inputs, in the box
  static Param Make(const Model& m, const ControllerConfig& c) { return Param(m, c.horizon); }
  static Eigen::VectorXd ColdGuess(const Param& p) {
    Eigen::VectorXd lo, hi;
    p.VariableBounds(&lo, &hi);
    return Eigen::VectorXd::Zero(p.num_variables()).cwiseMax(lo).cwiseMin(hi);
  }
  // Guess k ≥ 1 of a cold solve after ColdGuess: input channel c held at
  // mid_c ± range_c / 4 over the horizon, the sign of c from bit c of k − 1
  // (clear: +). nullopt past the 2^kNu sign patterns.
  static std::optional<Eigen::VectorXd> ColdGuess(const Param& p, int k) {
    if (k - 1 >= (1 << Model::kNu)) return std::nullopt;
    Eigen::VectorXd lo, hi;
    p.VariableBounds(&lo, &hi);
    const Eigen::VectorXd mid = 0.5 * (lo + hi), quarter = 0.25 * (hi - lo);
    const int nc = p.num_variables() / Model::kNu;
    Eigen::VectorXd g(p.num_variables());
    for (int c = 0; c < Model::kNu; ++c) {
      const double sign = ((k - 1) >> c) & 1 ? -1.0 : 1.0;
      g.segment(c * nc, nc) = mid.segment(c * nc, nc) + sign * quarter.segment(c * nc, nc);
    }
    return g;
  }
  // The previous control points shifted to start at t_s, clamped to the
  // box, into *out (no allocation in steady state: Param::Shift).
  static void Shifted(const Param& p, const Eigen::VectorXd& prev, double prev_start,
                      const Plan& /*last_plan*/, double t_s, Eigen::VectorXd* out) {
    p.Shift(prev, t_s - prev_start, out);
    p.ClampToBounds(out);
  }
};

struct FlatWheeledPolicy {
  using Param = FlatWheeledParameterization;
  static constexpr bool kColdGuessIsNeutral = false;  // a straight line of positions
  static Param Make(const WheeledModel& m, const ControllerConfig& c) {
    return Param(m, FlatWheeledConfig{c.horizon});
  }
  static Eigen::VectorXd ColdGuess(const Param& p) { return p.StraightLineGuess(); }
  // No guess after ColdGuess: the flat form's variables are positions, not inputs.
  static std::optional<Eigen::VectorXd> ColdGuess(const Param&, int) { return std::nullopt; }
  // The previous plan's predicted positions at the new knot times; past its
  // end they are extended along its final velocity (a held position would
  // mean stopping).
  static void Shifted(const Param& p, const Eigen::VectorXd& prev, double prev_start,
                      const Plan& last_plan, double t_s, Eigen::VectorXd* out);
};

template <class Model, class Policy = ShootingPolicy<Model>>
class RhcController {
 public:
  using State = typename Model::State;
  using Param = typename Policy::Param;

  RhcController(Model nominal, ControllerConfig cfg)
      : cfg_(std::move(cfg)),
        model_(nominal),
        param_(Policy::Make(nominal, cfg_)),
        costs_(cfg_.cost, Model::kNx, Model::kNu, ModelLayout<Model>::kPos,
               ModelLayout<Model>::kTheta),
        problem_(&param_, costs_.terms()),
        solver_(cfg_.solver),
        cold_starts_(ColdStartsOf(cfg_)) {}
  // The problem points into this object: neither copy nor move it.
  RhcController(const RhcController&) = delete;
  RhcController& operator=(const RhcController&) = delete;

  StepResult Step(double t_s, const State& x, const StepContext& ctx) {
    StepResult out;
    Step(t_s, x, ctx, &out);
    return out;
  }

  // The same step into *out, reusing its plan and solution buffers: with the
  // dense backend a steady-state step then allocates nothing (solver_bench
  // counts it). Every field of *out is written.
  void Step(double t_s, const State& x, const StepContext& ctx, StepResult* out) {
    param_.set_initial_state(x, t_s);
    costs_.Update(t_s, cfg_.horizon.horizon_s / cfg_.horizon.interpolation_points,
                  cfg_.horizon.interpolation_points, ctx);
    WarmStart& start = start_;
    const bool warm = last_ws_.p.size() > 0 && cfg_.warm_start;
    if (warm) {
      Policy::Shifted(param_, last_ws_.p, last_plan_.start_time_s, last_plan_, t_s, &start.p);
      start.z_lower = last_ws_.z_lower;
      start.z_upper = last_ws_.z_upper;
      start.lambda = last_ws_.lambda;
    } else {
      start.p = Policy::ColdGuess(param_);
      start.z_lower.resize(0);
      start.z_upper.resize(0);
      start.lambda.resize(0);
    }
    start.cold = !warm;
    out->fallback = out->neutral = false;
    if (warm || cold_starts_ <= 1) {
      solver_.Solve(problem_, start, &out->solve);
    } else {
      SolveCold(&out->solve);
    }
    if (IsUsable(out->solve.status) || DescendedFromStart(out->solve)) {
      consecutive_failures_ = 0;
      last_ws_ = out->solve.solution;
      MakePlan(out->solve.solution.p, &out->plan);
      last_plan_ = out->plan;
      return;
    }
    ++consecutive_failures_;
    if (consecutive_failures_ >= cfg_.failures_before_neutral || last_plan_.empty()) {
      out->neutral = true;
      out->plan = NeutralPlan(t_s, x);
      last_ws_ = {};  // re-start cold once it recovers
    } else {
      out->fallback = true;
      out->plan = last_plan_;
    }
  }

  // No state fit to plan from (the measurement is too old): neutral inputs
  // from t_s, the state x held, no solve. The controller forgets its plan,
  // so the next solve starts cold and a failure before a usable solve is
  // neutral, not an old plan.
  void Neutral(double t_s, const State& x, StepResult* out) {
    out->plan = NeutralPlan(t_s, x);
    out->neutral = true;
    out->fallback = false;
    out->solve.status = SolveStatus::kNotSolved;
    out->solve.iterations = 0;
    out->solve.solve_time_s = 0.0;
    out->solve.cost = 0.0;
    last_ws_ = {};
    last_plan_ = {};
    consecutive_failures_ = 0;
  }

  const RhcProblem& problem() const { return problem_; }
  // The warm start the last Step's solve began from.
  const WarmStart& last_start() const { return start_; }
  const ControllerConfig& config() const { return cfg_; }
  int consecutive_failures() const { return consecutive_failures_; }
  // The input disturbance d the estimator learned (offset-free control): the
  // horizon is predicted with f(x, u + d), for models that take one.
  void set_input_offset(const typename Model::Input& d) {
    if constexpr (requires(Model m, Param p) {
                    m.set_input_offset(d);
                    p.set_model(m);
                  }) {
      model_.set_input_offset(d);
      param_.set_model(model_);  // both are the nominal model
    }
  }
  // For tests and overload experiments: change the per-solve budget.
  void set_time_budget_s(double s) { solver_.set_time_budget_s(s); }

 private:
  // A cold solve from up to cold_starts_ guesses (start_ holding
  // Policy::ColdGuess, then Policy::ColdGuess(param_, k)) into *out: the
  // lowest usable cost, else the first guess's result. Iterations and wall
  // time add up over the guesses.
  // The first guess has the solver's whole budget; the others share what is
  // left of its first half (kColdGuessesShare), so that a cold step stays
  // well inside the budget on a loaded machine (48 nodes starting on two
  // cores: 1 ms an iteration), and a guess cut short there is dropped.
  static constexpr double kColdGuessesShare = 0.5;
  void SolveCold(SolveResult* out) {
    const double budget = solver_.options().time_budget_s;
    const double extra_until = kColdGuessesShare * budget;
    solver_.Solve(problem_, start_, out);
    int iterations = out->iterations;
    double time_s = out->solve_time_s;
    for (int k = 1; k < cold_starts_; ++k) {
      const std::optional<Eigen::VectorXd> guess = Policy::ColdGuess(param_, k);
      if (!guess || (budget > 0.0 && time_s >= extra_until)) break;
      if (budget > 0.0) solver_.set_time_budget_s(extra_until - time_s);
      solver_.Solve(problem_, WarmStart{*guess, {}, {}, {}, true}, &cold_trial_);
      iterations += cold_trial_.iterations;
      time_s += cold_trial_.solve_time_s;
      if (IsUsable(cold_trial_.status) && (!IsUsable(out->status) || cold_trial_.cost < out->cost)) {
        std::swap(*out, cold_trial_);
        start_.p = *guess;
      }
    }
    if (budget > 0.0) solver_.set_time_budget_s(budget);
    out->iterations = iterations;
    out->solve_time_s = time_s;
  }

  // A solve cut short (iteration limit or budget) whose last iterate costs
  // less than the point it started from (DescendedFromStart in solver.h):
  // the start is the previous plan shifted (what a fallback applies) or, for
  // a policy whose cold guess is zero inputs, what neutral applies, so the
  // iterate is the better plan of the two (a real-time iteration). The flat
  // form's cold guess is a straight line, not neutral: not compared.
  bool DescendedFromStart(const SolveResult& r) {
    if (start_.cold && !Policy::kColdGuessIsNeutral) return false;
    return drhc::DescendedFromStart(problem_, start_.p, r, &start_residuals_);
  }

  // The plan of decision vector p, into *plan (its matrices reused).
  void MakePlan(const Eigen::VectorXd& p, Plan* out) {
    param_.Evaluate(p, false, &plan_samples_);
    PlanOfSamples(model_, plan_samples_, out);
  }

  // Neutral: zero inputs (inside the limits), state held.
  Plan NeutralPlan(double t_s, const State& x) const {
    const HorizonConfig& h = cfg_.horizon;
    return NeutralPlanOf(model_, t_s, x, h.horizon_s / h.interpolation_points, h.interpolation_points);
  }

  Eigen::VectorXd start_residuals_;  // DescendedFromStart's buffer
  ControllerConfig cfg_;
  Model model_;
  Param param_;
  CostTermSet costs_;
  RhcProblem problem_;
  Solver solver_;
  WarmStart last_ws_;  // the last usable solution (empty: start cold)
  WarmStart start_;    // where the last solve began (a buffer reused every step)
  int cold_starts_;         // ColdStartsOf(cfg_)
  SolveResult cold_trial_;  // SolveCold's result for each guess after the first
  TrajectorySamples plan_samples_;  // MakePlan's samples, reused
  Plan last_plan_;     // its plan; starts at that solve's t_s
  int consecutive_failures_ = 0;
};

using FlatWheeledController = RhcController<WheeledModel, FlatWheeledPolicy>;

}  // namespace drhc
