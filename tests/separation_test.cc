// The separation term keeps two vehicles whose references cross apart: two
// wheeled leaders swap places head-on (each reference is the other's start),
// decentralized (each controller predicts the other from its last plan, as
// a node does from a shared one) and centralized. Without the term they meet.
#include <gtest/gtest.h>

#include <limits>
#include <numbers>

#include "common/models/integrate.h"
#include "common/rhc/centralized.h"
#include "common/rhc/presets.h"
#include "common/rhc/reference.h"

namespace drhc {
namespace {

constexpr PositionIndex kPos = ModelLayout<WheeledModel>::kPos;
const Eigen::Vector2d kA(1.0, 1.0), kB(2.0, 1.0);  // head-on

ControllerConfig Leader(double separation_m, SeparationForm form) {
  ControllerConfig c = WheeledCircleController();
  c.cost.separation_m = separation_m;
  c.cost.separation_slots = 1;
  c.cost.separation_form = form;
  return c;
}

std::vector<WheeledModel::State> Starts() {
  std::vector<WheeledModel::State> x(2);
  x[0] << kA.x(), kA.y(), 0.0, 0.0, 0.0;
  x[1] << kB.x(), kB.y(), std::numbers::pi, 0.0, 0.0;
  return x;
}

std::function<ReferenceState(double)> To(const Eigen::Vector2d& p) {
  return PositionStateReference(ConstantReference(p), WheeledModel::kNx, kPos.x, kPos.y);
}

// 6 s of 0.1 s steps against the nominal model; the closest the two came.
template <class StepFleet>
double ClosestApproach(StepFleet step) {
  auto x = Starts();
  const WheeledModel plant;
  double closest = std::numeric_limits<double>::infinity();
  std::vector<Plan> plans(2);
  for (int k = 0; k < 60; ++k) {
    const double t = k * 0.1;
    step(t, x, &plans);
    for (int i = 0; i < 100; ++i) {
      for (int v = 0; v < 2; ++v) {
        x[v] = Rk4Step(plant, x[v], plans[v].InputAt(t + i * 1e-3), 1e-3);
      }
      closest = std::min(closest, (x[0].head<2>() - x[1].head<2>()).norm());
    }
  }
  EXPECT_LT((x[0].head<2>() - kB).norm(), 0.1) << "vehicle 1 did not get to its reference";
  EXPECT_LT((x[1].head<2>() - kA).norm(), 0.1) << "vehicle 2 did not get to its reference";
  return closest;
}

double Decentralized(double separation_m, SeparationForm form = SeparationForm::kDistance) {
  RhcController<WheeledModel> a(WheeledModel(), Leader(separation_m, form));
  RhcController<WheeledModel> b(WheeledModel(), Leader(separation_m, form));
  StepContext ca, cb;
  ca.reference = To(kB);
  cb.reference = To(kA);
  std::vector<Plan> last(2);
  const auto other = [&](int v) {
    return [&last, v](double t) -> Eigen::Vector2d {
      const Eigen::VectorXd s = last[v].StateAt(t);
      return Eigen::Vector2d(s[kPos.x], s[kPos.y]);
    };
  };
  return ClosestApproach([&](double t, const auto& x, std::vector<Plan>* plans) {
    if (separation_m > 0 && !last[0].empty()) {
      ca.others = {other(1)};
      cb.others = {other(0)};
      // The half-planes' own side: each its own last plan, as shared.
      ca.self_last_plan = other(0);
      cb.self_last_plan = other(1);
      ca.others_first = {true};
      cb.others_first = {false};
    }
    (*plans)[0] = a.Step(t, x[0], ca).plan;
    (*plans)[1] = b.Step(t, x[1], cb).plan;
    last = *plans;  // each hears the other's plan of this step by the next
  });
}

double Centralized(double separation_m, SeparationForm form = SeparationForm::kDistance) {
  std::vector<CentralizedMember<WheeledModel>> m(2);
  m[0].controller = Leader(separation_m, form);
  m[0].reference = To(kB);
  m[1].controller = Leader(separation_m, form);
  m[1].reference = To(kA);
  CentralizedController<WheeledModel> c(m);
  std::vector<StepResult> out;
  return ClosestApproach([&](double t, const auto& x, std::vector<Plan>* plans) {
    c.Step(t, x, &out);
    for (int v = 0; v < 2; ++v) (*plans)[v] = out[v].plan;
  });
}

TEST(SeparationTest, TwoVehiclesSwappingPlacesKeepTheSafetyDistance) {
  const double without = Decentralized(0.0), with = Decentralized(0.05);
  std::cout << "decentralized: closest approach " << without << " m without, " << with
            << " m with separation 0.05 m\n";
  EXPECT_LT(without, 0.05);
  EXPECT_GE(with, 0.05);
}

TEST(SeparationTest, TheCentralizedControllerKeepsItToo) {
  const double without = Centralized(0.0), with = Centralized(0.05);
  std::cout << "centralized: closest approach " << without << " m without, " << with
            << " m with separation 0.05 m\n";
  EXPECT_LT(without, 0.05);
  EXPECT_GE(with, 0.05);
}

// The half-plane form: each keeps half the distance on its side of the plane
// between the two last plans, so what both keep adds up to the whole.
TEST(SeparationTest, HalfPlanesBetweenTheTwoPlansKeepItToo) {
  const double decentralized = Decentralized(0.05, SeparationForm::kHalfPlane);
  const double centralized = Centralized(0.05, SeparationForm::kHalfPlane);
  std::cout << "half-planes: closest approach " << decentralized << " m decentralized, "
            << centralized << " m centralized, separation 0.05 m\n";
  EXPECT_GE(decentralized, 0.05);
  EXPECT_GE(centralized, 0.05);
}

}  // namespace
}  // namespace drhc
