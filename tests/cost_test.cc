#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "common/cost/terms.h"
#include "common/models/hovercraft.h"
#include "common/models/wheeled.h"
#include "common/rhc/problem.h"
#include "common/rhc/shooting.h"
#include "tests/test_util.h"

namespace drhc {
namespace {

using testing::NumericJacobian;
using testing::RelativeError;

// Evaluates one term at (x, u) as a function, for finite differences.
Eigen::VectorXd EvalTerm(const CostTerm& t, bool terminal, const Eigen::VectorXd& x,
                         const Eigen::VectorXd& u, const Eigen::VectorXd& x0,
                         Eigen::MatrixXd* dx = nullptr, Eigen::MatrixXd* du = nullptr,
                         const Eigen::VectorXd* u_prev = nullptr,
                         Eigen::MatrixXd* du_prev = nullptr) {
  Stage s;
  s.k = 3;
  s.terminal = terminal;
  s.dt_s = 0.02;
  s.x = &x;
  s.u = &u;
  s.x0 = &x0;
  s.u_prev = u_prev;
  const int rows = terminal ? t.terminal_rows() : t.stage_rows();
  Eigen::VectorXd r = Eigen::VectorXd::Zero(rows);
  Eigen::MatrixXd jx = Eigen::MatrixXd::Zero(rows, x.size());
  Eigen::MatrixXd ju = Eigen::MatrixXd::Zero(rows, u.size());
  Eigen::MatrixXd jup = Eigen::MatrixXd::Zero(rows, u.size());
  t.Evaluate(s, r, jx, ju, jup);
  if (dx) *dx = jx;
  if (du) *du = ju;
  if (du_prev) *du_prev = jup;
  return r;
}

std::vector<std::unique_ptr<CostTerm>> AllTerms(int nx, int nu, PositionIndex pos, int theta) {
  std::vector<std::unique_ptr<CostTerm>> terms;
  auto tracking = std::make_unique<TrackingTerm>("tracking", Eigen::VectorXd::LinSpaced(nx, 0.5, 2),
                                                 Eigen::VectorXd::LinSpaced(nx, 1, 0.2));
  std::vector<Eigen::VectorXd> ref(51, Eigen::VectorXd::Constant(nx, 0.3));
  tracking->SetReference(ref, Eigen::VectorXd::Constant(nx, -0.2));
  terms.push_back(std::move(tracking));
  for (DesiredAngleMode mode :
       {DesiredAngleMode::kLiteral, DesiredAngleMode::kFrozen, DesiredAngleMode::kLateral}) {
    auto angle = std::make_unique<DesiredAngleTerm>("angle", mode, 0.5, 0.7, pos, theta, 0.1);
    angle->SetReference(std::vector<Eigen::Vector2d>(51, Eigen::Vector2d(1.9, -1.7)),
                        Eigen::Vector2d(2.1, 1.4));
    terms.push_back(std::move(angle));
  }
  terms.push_back(std::make_unique<InputEffortTerm>("effort", Eigen::VectorXd::Constant(nu, 0.3)));
  terms.push_back(std::make_unique<InputRateTerm>("rate", Eigen::VectorXd::Constant(nu, 0.01)));
  terms.push_back(
      std::make_unique<ObstacleTerm>("obstacle_out", pos, Eigen::Vector2d(5.0, 5.0), 0.4, 1.0));
  terms.push_back(
      std::make_unique<ObstacleTerm>("obstacle_in", pos, Eigen::Vector2d(0.1, 0.1), 1.5, 1.0));
  auto formation = std::make_unique<FormationTerm>("formation", pos, 0.1, 1.5, 1.2);
  formation->SetNeighbour(std::vector<Eigen::Vector2d>(51, Eigen::Vector2d(0.4, -0.3)),
                          Eigen::Vector2d(-0.5, 0.2));
  terms.push_back(std::move(formation));
  auto displacement = std::make_unique<FormationTerm>("formation_displacement", pos, 0.1, 1.5,
                                                      1.2, 1, 1e-3, Eigen::Vector2d(0.05, -0.0866));
  displacement->SetNeighbour(std::vector<Eigen::Vector2d>(51, Eigen::Vector2d(0.4, -0.3)),
                             Eigen::Vector2d(-0.5, 0.2));
  terms.push_back(std::move(displacement));
  auto heading = std::make_unique<HeadingAlignmentTerm>("heading", theta, 0.03);
  heading->SetNeighbourVelocity(std::vector<Eigen::Vector2d>(51, Eigen::Vector2d(0.6, -0.4)));
  terms.push_back(std::move(heading));
  auto facing =
      std::make_unique<FacingTerm>("facing", pos, theta, 30.0, std::vector<double>{0.1, 0.2});
  facing->SetNeighbours({Eigen::Vector2d(0.4, -0.3), Eigen::Vector2d(-0.2, 0.5)}, {true, true});
  terms.push_back(std::move(facing));
  // The path round an obstacle that hides the references from part of the
  // random states (and leaves the rest in sight).
  auto path = std::make_unique<PathTrackingTerm>(
      "path", pos, std::vector<Disk>{{Eigen::Vector2d(1.2, 1.2), 0.3}}, 1.3, 0.8);
  path->SetReference(std::vector<Eigen::Vector2d>(51, Eigen::Vector2d(2.0, 1.8)),
                     Eigen::Vector2d(1.9, 2.1));
  terms.push_back(std::move(path));
  auto path_facing = std::make_unique<PathFacingTerm>(
      "path_facing", pos, theta, std::vector<Disk>{{Eigen::Vector2d(1.2, 1.2), 0.3}}, 3.0);
  path_facing->SetTerminalReference(Eigen::Vector2d(1.9, 2.1));
  terms.push_back(std::move(path_facing));
  // Slots: one vehicle near enough to be active over most of the random
  // states, one empty, one too far to matter.
  auto separation = std::make_unique<SeparationTerm>("separation", pos, 3, 0.6, 1e4);
  separation->SetOthers({std::vector<Eigen::Vector2d>(51, Eigen::Vector2d(0.2, -0.1)),
                         {},
                         std::vector<Eigen::Vector2d>(51, Eigen::Vector2d(9.0, 9.0))});
  terms.push_back(std::move(separation));
  // The half-plane form, with its own last plan and without (then it keeps
  // the whole distance), two slots given sides for one.
  for (const bool with_self : {true, false}) {
    auto half = std::make_unique<SeparationTerm>(
        with_self ? "separation_halfplane" : "separation_halfplane_no_plan", pos, 2, 0.6, 1e4,
        SeparationForm::kHalfPlane);
    half->SetOthers({std::vector<Eigen::Vector2d>(51, Eigen::Vector2d(0.2, -0.1)), {}});
    half->SetSelf(with_self ? std::vector<Eigen::Vector2d>(51, Eigen::Vector2d(-0.1, 0.05))
                            : std::vector<Eigen::Vector2d>{},
                  {true});
    terms.push_back(std::move(half));
  }
  return terms;
}

TEST(CostTest, EveryTermsJacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const auto terms = AllTerms(5, 2, {0, 1}, 2);
  for (int trial = 0; trial < 30; ++trial) {
    Eigen::VectorXd x(5), u(2), up(2), x0(5);
    for (int i = 0; i < 5; ++i) x[i] = U(rng), x0[i] = U(rng);
    for (int i = 0; i < 2; ++i) u[i] = U(rng), up[i] = U(rng);
    for (const auto& t : terms) {
      for (bool terminal : {false, true}) {
        if ((terminal ? t->terminal_rows() : t->stage_rows()) == 0) continue;
        Eigen::MatrixXd jx, ju, jup;
        EvalTerm(*t, terminal, x, u, x0, &jx, &ju, &up, &jup);
        const auto fx = [&](const Eigen::VectorXd& xv) {
          return EvalTerm(*t, terminal, xv, u, x0, nullptr, nullptr, &up);
        };
        const auto fu = [&](const Eigen::VectorXd& uv) {
          return EvalTerm(*t, terminal, x, uv, x0, nullptr, nullptr, &up);
        };
        const auto fup = [&](const Eigen::VectorXd& uv) {
          return EvalTerm(*t, terminal, x, u, x0, nullptr, nullptr, &uv);
        };
        EXPECT_LT(RelativeError(jup, NumericJacobian(fup, up)), 1e-6)
            << t->name() << " " << terminal;
        EXPECT_LT(RelativeError(jx, NumericJacobian(fx, x)), 1e-6) << t->name() << " " << terminal;
        EXPECT_LT(RelativeError(ju, NumericJacobian(fu, u)), 1e-6) << t->name() << " " << terminal;
      }
    }
  }
}

TEST(CostTest, ObstacleCostGrowsAllTheWayToTheCentre) {
  // (85) alone would fall again inside the obstacle; ours keeps growing.
  const ObstacleTerm t("obstacle", {0, 1}, Eigen::Vector2d(0, 0), 0.4, 1.0);
  double previous = 0.0;
  for (double d = 2.0; d >= 0.0; d -= 0.01) {
    Eigen::VectorXd x(2), u(0), x0(2);
    x << d, 0.0;
    const double cost = EvalTerm(t, false, x, u, x0).squaredNorm();
    EXPECT_GT(cost, previous) << "at distance " << d;
    previous = cost;
  }
}

TEST(CostTest, FormationTermHasAGradientAtZeroDistance) {
  FormationTerm t("formation", {0, 1}, 0.1, 1.0, 1.0);
  t.SetNeighbour(std::vector<Eigen::Vector2d>(51, Eigen::Vector2d(1.0, 2.0)),
                 Eigen::Vector2d(1.0, 2.0));
  Eigen::VectorXd x(2), u(0), x0(2);
  x << 1.0, 2.0;  // exactly on the neighbour, as (77)/(78) start
  Eigen::MatrixXd jx, ju;
  const Eigen::VectorXd r = EvalTerm(t, false, x, u, x0, &jx, &ju);
  EXPECT_TRUE(r.allFinite());
  EXPECT_TRUE(jx.allFinite());
}

TEST(CostTest, HeadingAlignmentIsZeroBothWaysAndLargestSideways) {
  // Neighbour moving along +x at 0.5 m/s: heading 0 or π costs nothing,
  // ±π/2 costs w·dt·|v|²; a neighbour at rest costs nothing at all.
  HeadingAlignmentTerm t("heading", 2, 0.03);
  t.SetNeighbourVelocity(std::vector<Eigen::Vector2d>(51, Eigen::Vector2d(0.5, 0.0)));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(5), u = Eigen::VectorXd::Zero(2), x0 = x;
  auto cost = [&](double theta) {
    x[2] = theta;
    return EvalTerm(t, false, x, u, x0).squaredNorm();
  };
  EXPECT_NEAR(cost(0.0), 0.0, 1e-15);
  EXPECT_NEAR(cost(M_PI), 0.0, 1e-15);
  EXPECT_NEAR(cost(M_PI / 2), 0.03 * 0.02 * 0.25, 1e-12);
  EXPECT_GT(cost(M_PI / 2), cost(M_PI / 4));
  t.SetNeighbourVelocity(std::vector<Eigen::Vector2d>(51, Eigen::Vector2d::Zero()));
  EXPECT_EQ(cost(1.0), 0.0);
}

TEST(PathAroundTest, StraightInSightRoundTheDiskBehindIt) {
  const Disk d{Eigen::Vector2d::Zero(), 1.0};
  // In sight: the straight distance, its gradient the unit vector from g.
  const PathAround clear = PathLength({-2.0, 2.0}, {2.0, 2.0}, d);
  EXPECT_FALSE(clear.around);
  EXPECT_DOUBLE_EQ(clear.length_m, 4.0);
  EXPECT_TRUE(clear.gradient.isApprox(Eigen::Vector2d(-1.0, 0.0)));
  // Straight behind (the tie): two tangents of √3 and the arc between them,
  // π − 2·acos(1/2), taken counter-clockwise from p (below the centre).
  const PathAround behind = PathLength({-2.0, 0.0}, {2.0, 0.0}, d);
  EXPECT_TRUE(behind.around);
  EXPECT_NEAR(behind.length_m, 2.0 * std::sqrt(3.0) + M_PI / 3.0, 1e-12);
  EXPECT_TRUE(behind.waypoint.isApprox(Eigen::Vector2d(-0.5, -std::sqrt(3.0) / 2)));
  EXPECT_NEAR(behind.gradient.norm(), 1.0, 1e-12);
  EXPECT_NEAR(behind.gradient.dot(behind.waypoint), 0.0, 1e-12);  // along the tangent
  // Off the line, the shorter side: g a little above goes over the top.
  EXPECT_GT(PathLength({-2.0, 0.0}, {2.0, 0.1}, d).waypoint.y(), 0.0);
  EXPECT_LT(PathLength({-2.0, 0.0}, {2.0, -0.1}, d).waypoint.y(), 0.0);
  // Continuous where the segment grazes the disk (y = 1), and ∂L/∂p is
  // the length's gradient on both sides of it.
  for (double y : {0.999, 1.0, 1.001, 0.5}) {
    const Eigen::Vector2d p(-2.0, y), g(2.0, y);
    const PathAround at = PathLength(p, g, d);
    const double h = 1e-6;
    for (int i = 0; i < 2; ++i) {
      Eigen::Vector2d e = Eigen::Vector2d::Zero();
      e[i] = h;
      const double fd = (PathLength(p + e, g, d).length_m - PathLength(p - e, g, d).length_m) / (2 * h);
      EXPECT_NEAR(at.gradient[i], fd, 1e-5) << y << " " << i;
    }
    if (y > 0.99) {
      EXPECT_NEAR(at.length_m, 4.0, 0.01) << y;
    }
  }
  // Several disks: the longest single-disk path; inside one: straight.
  const PathAround two = PathLength({-2.0, 0.0}, {2.0, 0.0},
                                    std::vector<Disk>{d, {Eigen::Vector2d(0.0, 3.0), 0.5}});
  EXPECT_DOUBLE_EQ(two.length_m, behind.length_m);
  EXPECT_FALSE(PathLength({0.1, 0.0}, {2.0, 0.0}, d).around);
}

TEST(CostTest, PathFacingPointsTheLeaderAlongItsFirstLeg) {
  // The goal behind the disk: the first leg runs to the tangent point, not
  // at the goal.
  const std::vector<Disk> disks{{Eigen::Vector2d::Zero(), 1.0}};
  PathFacingTerm t("path_facing", {0, 1}, 2, disks, 3.0);
  t.SetTerminalReference(Eigen::Vector2d(2.0, 0.0));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(5), u = Eigen::VectorXd::Zero(2), x0 = x;
  x0[0] = -2.0;
  x[0] = -2.0;
  const Eigen::Vector2d leg = PathLength({-2.0, 0.0}, {2.0, 0.0}, disks).waypoint -
                              Eigen::Vector2d(-2.0, 0.0);
  const double psi = std::atan2(leg.y(), leg.x());
  auto cost = [&](double theta) {
    x[2] = theta;
    return EvalTerm(t, true, x, u, x0).squaredNorm();
  };
  EXPECT_NEAR(cost(psi), 0.0, 1e-15);
  EXPECT_GT(cost(0.0), 0.0);  // straight at the goal (and the disk) is not the way
  EXPECT_NEAR(cost(psi + M_PI), 3.0 * leg.squaredNorm(), 1e-9);
}

TEST(CostTest, FacingIsZeroTowardsTheFormationAndLargestFacingAway) {
  // One neighbour at (1, 0), r = 0.1, the vehicle starting at the origin: it
  // should go towards +x (ψ = 0). Facing away costs w·‖g‖² = 30·0.9²; in
  // formation it costs nothing whatever the heading.
  FacingTerm t("facing", {0, 1}, 2, 30.0, {0.1});
  t.SetNeighbours({Eigen::Vector2d(1.0, 0.0)}, {true});
  Eigen::VectorXd x = Eigen::VectorXd::Zero(5), u = Eigen::VectorXd::Zero(2), x0 = x;
  auto cost = [&](double theta) {
    x[2] = theta;
    return EvalTerm(t, true, x, u, x0).squaredNorm();
  };
  EXPECT_NEAR(cost(0.0), 0.0, 1e-15);
  EXPECT_NEAR(cost(M_PI), 30.0 * 0.81, 1e-9);
  EXPECT_NEAR(cost(2 * M_PI), 0.0, 1e-12);  // the heading's winding does not matter
  EXPECT_GT(cost(2.0), cost(1.0));
  EXPECT_NEAR(cost(1.0), cost(-1.0), 1e-12);
  EXPECT_EQ(EvalTerm(t, false, x, u, x0).size(), 0);  // terminal only
  t.SetNeighbours({Eigen::Vector2d(0.1, 0.0)}, {true});
  EXPECT_EQ(cost(2.0), 0.0);
  t.SetNeighbours({Eigen::Vector2d(1.0, 0.0)}, {false});  // a LOST neighbour
  EXPECT_EQ(cost(2.0), 0.0);
}

TEST(CostTest, ShiftedTermsStartLaterInTheHorizon) {
  // (88): the shifted window starts at first_stage.
  InputEffortTerm effort("effort", Eigen::Vector2d(1, 1), 5);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(5), u = Eigen::Vector2d(1, 1), x0 = x;
  Stage s;
  s.dt_s = 0.02;
  s.x = &x;
  s.u = &u;
  s.x0 = &x0;
  Eigen::VectorXd r = Eigen::VectorXd::Zero(2);
  Eigen::MatrixXd jx = Eigen::MatrixXd::Zero(2, 5), ju = Eigen::MatrixXd::Zero(2, 2), jup = ju;
  s.k = 4;
  effort.Evaluate(s, r, jx, ju, jup);
  EXPECT_EQ(r.squaredNorm(), 0.0);
  s.k = 5;
  effort.Evaluate(s, r, jx, ju, jup);
  EXPECT_GT(r.squaredNorm(), 0.0);
}

template <class Model>
void CheckProblemDerivatives(std::uint64_t seed, const typename Model::State& x0, PositionIndex pos,
                             int theta) {
  ShootingParameterization<Model> param(Model(), HorizonConfig{1.0, 4, 50});
  param.set_initial_state(x0, 2.0);
  const auto terms = AllTerms(Model::kNx, Model::kNu, pos, theta);
  std::vector<const CostTerm*> views;
  for (const auto& t : terms) views.push_back(t.get());
  const RhcProblem problem(&param, views);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd p(param.num_variables());
    for (int i = 0; i < p.size(); ++i) p[i] = U(rng);
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    problem.Residuals(p, &r, &J);
    const auto res = [&](const Eigen::VectorXd& pv) {
      Eigen::VectorXd rv;
      problem.Residuals(pv, &rv, nullptr);
      return rv;
    };
    EXPECT_LT(RelativeError(J, NumericJacobian(res, p)), 1e-6);
    // The gradient the solver uses, 2 Jᵀ r, against finite differences of Σ r².
    const auto cost = [&](const Eigen::VectorXd& pv) {
      return Eigen::VectorXd::Constant(1, problem.Cost(pv));
    };
    const Eigen::RowVectorXd grad = (2.0 * J.transpose() * r).transpose();
    EXPECT_LT(RelativeError(grad, NumericJacobian(cost, p)), 1e-6);
  }
}

TEST(CostTest, WheeledProblemJacobianAndGradientMatchFiniteDifferences) {
  CheckProblemDerivatives<WheeledModel>(31,
                                        (WheeledModel::State() << 0.2, -0.1, 0.4, 3, 5).finished(),
                                        {WheeledModel::kX, WheeledModel::kY}, WheeledModel::kTheta);
}

TEST(CostTest, HovercraftProblemJacobianAndGradientMatchFiniteDifferences) {
  CheckProblemDerivatives<HovercraftModel>(
      32, (HovercraftModel::State() << 0.1, 0.02, 0.3, 0.5, 0.4, 1.0).finished(),
      {HovercraftModel::kX, HovercraftModel::kY}, HovercraftModel::kTheta);
}

TEST(CostTest, GaussNewtonHessianIsExactAtAZeroResidualSolution) {
  // Track a trajectory the model can follow exactly: the residuals vanish at
  // p*, where 2 JᵀJ equals the true Hessian of Σ r².
  ShootingParameterization<WheeledModel> param(WheeledModel(), HorizonConfig{1.0, 4, 50});
  const WheeledModel::State x0 = (WheeledModel::State() << 0.5, 0.5, 0.3, 4.0, 6.0).finished();
  param.set_initial_state(x0, 0.0);
  Eigen::VectorXd p_star(8);
  p_star << 1.0, 2.0, 1.5, 0.5, 2.0, 1.0, 3.0, 2.5;
  TrajectorySamples s;
  param.Evaluate(p_star, false, &s);
  const Eigen::VectorXd w = Eigen::VectorXd::Ones(5);
  TrackingTerm tracking("tracking", w, w);
  tracking.SetReference(s.x, s.x.back());
  const RhcProblem problem(&param, {&tracking});
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  problem.Residuals(p_star, &r, &J);
  EXPECT_LT(r.norm(), 1e-12);
  const Eigen::MatrixXd gn = 2.0 * J.transpose() * J;
  const auto grad = [&](const Eigen::VectorXd& pv) {
    Eigen::VectorXd rv;
    Eigen::MatrixXd Jv;
    problem.Residuals(pv, &rv, &Jv);
    return Eigen::VectorXd(2.0 * Jv.transpose() * rv);
  };
  EXPECT_LT(RelativeError(gn, NumericJacobian(grad, p_star, 1e-5)), 1e-6);
}

}  // namespace
}  // namespace drhc
