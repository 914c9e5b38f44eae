// Identification (common/sysid): the least-squares core, and the whole
// pipeline on the committed step-test scenarios run in lockstep through the
// emulated radio, plant and camera.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>

#include "common/config/scenario.h"
#include "common/testbed/testbed_parts.h"
#include "common/models/integrate.h"
#include "common/app/lockstep_fleet.h"
#include "common/sysid/identify.h"
#include "tests/process_util.h"

namespace drhc {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;

TEST(SysidTest, LeastSquaresRecoversParametersWithHonestStandardErrors) {
  // y = 2 a − 0.5 b + noise (σ = 0.1): over many draws the estimates scatter
  // by about the standard error the fit reports.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::uniform_real_distribution<double> U(-1, 1);
  double sum_sq = 0, reported = 0;
  const int trials = 200;
  for (int t = 0; t < trials; ++t) {
    Eigen::MatrixXd A(100, 2);
    Eigen::VectorXd b(100);
    for (int i = 0; i < 100; ++i) {
      A(i, 0) = U(rng);
      A(i, 1) = U(rng);
      b[i] = 2 * A(i, 0) - 0.5 * A(i, 1) + noise(rng);
    }
    const LsFit f = SolveLeastSquares(A, b);
    sum_sq += (f.theta[0] - 2) * (f.theta[0] - 2);
    reported += f.std_error[0];
  }
  const double spread = std::sqrt(sum_sq / trials), mean_reported = reported / trials;
  EXPECT_NEAR(spread / mean_reported, 1.0, 0.15) << spread << " vs " << mean_reported;
}

// A committed step-test scenario run in lockstep into dir, optionally with
// the camera's noise and delay off; returns the scenario as run.
Scenario RunStepTests(const std::string& name, const fs::path& dir, bool ideal_camera) {
  std::string text = ReadFile(DRHC_SCENARIO_DIR "/" + name + ".yaml");
  if (ideal_camera) {
    const std::string key = "vision_emulator:\n";
    text.insert(
        text.find(key) + key.size(),
        "  sigma_position_m: 0\n  sigma_angle_rad: 0\n  delay_min_s: 0\n  delay_max_s: 0\n");
  }
  fs::create_directories(dir);
  const fs::path file = dir / (name + ".yaml");
  std::ofstream(file) << text;
  Scenario sc = LoadScenario(file.string());
  RunLockstepFleet(sc, dir.string(), sc.duration_s);
  sc.testbed.vision.log = (dir / "vision.csv").string();
  sc.testbed.radio.log = (dir / "radio.csv").string();
  return sc;
}

std::vector<IdDataSet> DataSets(const Scenario& sc, bool validation) {
  std::vector<IdDataSet> out;
  for (const FleetVehicle& v : sc.vehicles) {
    if (v.validation_run != validation) continue;
    out.push_back(LoadDataSet(sc.testbed.vision.log, sc.testbed.radio.log, v.id,
                              sc.testbed.radio.latency_s + sc.testbed.plant.step_s));
  }
  return out;
}

// The plant's true parameters of the scenario's (one) vehicle.
template <class Model>
typename Model::Params Truth(const Scenario& sc) {
  return std::get<Model>(TrueModel(sc.testbed.plant.vehicles.front())).params();
}

// Every parameter named in `names` is identified within tolerance(name,
// estimate) of the truth.
template <class Params, class Tolerance>
void ExpectIdentified(const ParamSet& id, const Params& truth,
                      const std::vector<std::string>& names, Tolerance tolerance) {
  for (const auto& [name, field] : IdentifiedFields(&truth)) {
    if (std::find(names.begin(), names.end(), name) == names.end()) continue;
    ASSERT_TRUE(id.count(name)) << name;
    EXPECT_NEAR(id.at(name).value, truth.*field, tolerance(truth.*field, id.at(name))) << name;
  }
}

const auto kOnePercent = [](double truth, const ParamEstimate&) { return 0.01 * truth; };
const auto kThreeStdErrors = [](double, const ParamEstimate& e) { return 3 * e.std_error; };

TEST(SysidTest, IdealCameraRecoversTheHovercraftWithinOnePercent) {
  const fs::path dir = fs::temp_directory_path() / ("drhc_sysid_h_" + std::to_string(getpid()));
  const Scenario sc = RunStepTests("sysid_hovercraft", dir, true);
  const ParamSet id = IdentifyHovercraft(DataSets(sc, false));
  ExpectIdentified(id, Truth<HovercraftModel>(sc), IdentifiedNames(ModelKind::kHovercraft), kOnePercent);
  fs::remove_all(dir);
}

TEST(SysidTest, IdealCameraRecoversTheWheeledMotorsWithinOnePercent) {
  const fs::path dir = fs::temp_directory_path() / ("drhc_sysid_w_" + std::to_string(getpid()));
  const Scenario sc = RunStepTests("sysid_wheeled", dir, true);
  const WheeledParams n;
  const ParamSet id = IdentifyWheeled(DataSets(sc, false), n.wheel_radius_m, n.half_axle_m);
  const WheeledParams t = Truth<WheeledModel>(sc);
  ExpectIdentified(id, t, {"a1_left", "a2_left", "a1_right", "a2_right"}, kOnePercent);
  // The Coulomb term a3 (0.0094 rad/s² against a1 U ≈ 23 rad/s²) within
  // 6 %, the documented bound: 4.4 % (left) is 2·10⁻⁵ of the drive, where
  // the data's timing (1 ms plant steps, the D/A's rate limit) shows.
  ExpectIdentified(id, t, {"a3_left", "a3_right"},
                   [](double truth, const ParamEstimate&) { return 0.06 * truth; });
  fs::remove_all(dir);
}

TEST(SysidTest, DefaultCameraHovercraftWithinThreeStandardErrorsAndValidates) {
  // Table 6 gives no error bounds: every parameter within 3 standard errors
  // of the truth (about 0.2-0.6 %), and within 2 % of it, and the identified
  // model tracks the held-out IC#14 run.
  const fs::path dir = fs::temp_directory_path() / ("drhc_sysid_hn_" + std::to_string(getpid()));
  const Scenario sc = RunStepTests("sysid_hovercraft", dir, false);
  const ParamSet id = IdentifyHovercraft(DataSets(sc, false));
  ExpectIdentified(id, Truth<HovercraftModel>(sc), IdentifiedNames(ModelKind::kHovercraft), kThreeStdErrors);
  ExpectIdentified(id, Truth<HovercraftModel>(sc), IdentifiedNames(ModelKind::kHovercraft),
                   [](double truth, const ParamEstimate&) { return 0.02 * truth; });
  const std::vector<IdDataSet> held_out = DataSets(sc, true);
  ASSERT_EQ(held_out.size(), 1u);
  const ValidationResult r =
      Validate(HovercraftModel(WithIdentified(HovercraftParams{}, id)), held_out[0]);
  std::printf("IC#14 position RMS %.2f cm, heading RMS %.3f rad\n", 100 * r.position_rms_m,
              r.heading_rms_rad);
  EXPECT_LT(r.position_rms_m, 0.05);  // the documented bound (docs/sysid.md): 5 cm over 20 s
  EXPECT_LT(r.heading_rms_rad, 0.1);
  fs::remove_all(dir);
}

// The identification data sets (or held-out runs) of a scenario's rig
// motors of one side, and that side's true parameters.
std::vector<IdDataSet> MotorDataSets(const Scenario& sc, bool validation, const std::string& side) {
  std::vector<IdDataSet> out;
  for (const FleetVehicle& v : sc.vehicles) {
    const auto pv = std::find_if(sc.testbed.plant.vehicles.begin(), sc.testbed.plant.vehicles.end(),
                                 [&](const VehicleConfig& c) { return c.id == v.id; });
    if (v.validation_run != validation || SideOf(*pv) != side) continue;
    out.push_back(LoadDataSet(sc.testbed.vision.log, sc.testbed.radio.log, v.id,
                              sc.testbed.radio.latency_s + sc.testbed.plant.step_s));
  }
  return out;
}
MotorParams MotorTruth(const Scenario& sc, const std::string& side) {
  for (const VehicleConfig& v : sc.testbed.plant.vehicles) {
    if (SideOf(v) == side) return std::get<MotorModel>(TrueModel(v)).params();
  }
  throw std::runtime_error("no " + side + " motor");
}

TEST(SysidTest, IdealCameraRecoversTheRigMotorsWithinOnePercent) {
  const fs::path dir = fs::temp_directory_path() / ("drhc_sysid_m_" + std::to_string(getpid()));
  const Scenario sc = RunStepTests("sysid_motor", dir, true);
  for (const std::string side : {"left", "right"}) {
    const std::vector<IdDataSet> sets = MotorDataSets(sc, false, side);
    ASSERT_EQ(sets.size(), 2u) << side;  // IC#1, IC#2
    ExpectIdentified(IdentifyMotor(sets), MotorTruth(sc, side), IdentifiedNames(ModelKind::kMotor),
                     kOnePercent);
  }
  fs::remove_all(dir);
}

TEST(SysidTest, DefaultCameraRigMotorsWithinTheBoundsOfTablesOneAndTwoAndValidate) {
  const fs::path dir = fs::temp_directory_path() / ("drhc_sysid_mn_" + std::to_string(getpid()));
  const Scenario sc = RunStepTests("sysid_motor", dir, false);
  for (const std::string side : {"left", "right"}) {
    const MotorParamBounds bound =
        side == "left" ? MotorParamBounds::Left() : MotorParamBounds::Right();
    const ParamSet id = IdentifyMotor(MotorDataSets(sc, false, side));
    const MotorParams truth = MotorTruth(sc, side);
    ExpectIdentified(id, truth, {"a1"}, [&](double, const ParamEstimate&) { return bound.a1; });
    ExpectIdentified(id, truth, {"a2"}, [&](double, const ParamEstimate&) { return bound.a2; });
    ExpectIdentified(id, truth, {"a3"}, [&](double, const ParamEstimate&) { return bound.a3; });
    // The held-out IC#5 (0.5 sin(0.3 t) V, 20 s): the wheel's angle and
    // speed simulated with the identified parameters against the camera's.
    const std::vector<IdDataSet> held_out = MotorDataSets(sc, true, side);
    ASSERT_EQ(held_out.size(), 1u);
    const ValidationResult r = Validate(MotorModel(WithIdentified(truth, id)), held_out[0]);
    std::printf("%s IC#5: angle RMS %.4f rad, speed RMS %.3f rad/s\n", side.c_str(),
                r.heading_rms_rad, r.rate_rms_rad_s);
    // Documented bounds (docs/sysid.md): 0.05 rad on φ (the camera's noise is
    // 0.01 rad); 0.25 rad/s on ω, whose finite differences alone carry
    // 0.18 rad/s of the camera's noise.
    EXPECT_LT(r.heading_rms_rad, 0.05) << side;
    EXPECT_LT(r.rate_rms_rad_s, 0.25) << side;
    EXPECT_THROW(IdentifyMotor(held_out), std::invalid_argument) << "a sine is no step test";
  }
  fs::remove_all(dir);
}

// Step tests of one rig motor simulated directly (1 ms RK4, the plant's
// friction) and seen at 25 Hz with white noise of σ on the wheel's angle,
// wrapped as the camera wraps it; inputs exact.
IdDataSet SyntheticStepTest(const MotorModel& m, double volts, double sigma, std::mt19937_64* rng) {
  std::normal_distribution<double> noise(0.0, sigma);
  IdDataSet out;
  MotorModel::State x = MotorModel::State::Zero();
  constexpr int kStepsPerFrame = 40;
  for (int frame = 0; frame <= 500; ++frame) {
    const double t = 0.04 * frame;
    IdSample s;
    s.t_s = t;
    s.theta = std::remainder(x[MotorModel::kPhi] + noise(*rng), 2 * M_PI);
    s.u[0] = t >= 5.0 ? volts : 0.0;
    s.u_integral[0] = volts * std::max(0.0, t - 5.0);
    s.sgn_u_integral[0] = std::max(0.0, t - 5.0);
    out.push_back(s);
    for (int k = 0; k < kStepsPerFrame; ++k) {
      const double tk = t + 1e-3 * k;
      const MotorModel::Input u(tk >= 5.0 - 1e-9 ? volts : 0.0);
      const MotorModel::State before = x;
      x = Rk4Step(m, x, u, 1e-3);
      m.ApplyStiction(before, u, &x);
    }
  }
  return out;
}

TEST(SysidTest, RigMotorStandardErrorsMatchTheSpreadOverNoiseDraws) {
  // The modulating-function rows overlap, so their residuals are
  // correlated; the reported standard errors must still be about the
  // estimates' real scatter, not a fraction of it.
  const MotorModel m(MotorParams::Left());
  std::mt19937_64 rng(3);
  const int trials = 40;
  std::map<std::string, double> sq, reported;
  for (int t = 0; t < trials; ++t) {
    const ParamSet id = IdentifyMotor(
        {SyntheticStepTest(m, 0.2, 0.01, &rng), SyntheticStepTest(m, 0.3, 0.01, &rng)});
    for (const auto& [name, field] : IdentifiedFields(&m.params())) {
      const double e = id.at(name).value - m.params().*field;
      sq[name] += e * e;
      reported[name] += id.at(name).std_error / trials;
    }
  }
  for (const std::string name : {"a1", "a2", "a3"}) {
    const double spread = std::sqrt(sq[name] / trials);
    std::printf("%s: spread %.3g, reported standard error %.3g\n", name.c_str(), spread,
                reported[name]);
    EXPECT_GT(spread / reported[name], 0.7) << name;
    EXPECT_LT(spread / reported[name], 1.4) << name;
  }
}

TEST(SysidTest, BenchFansDutyCycleComesFromTheStaircaseNotTheThesisSteps) {
  // The fan tests run open loop through the radio to the bench (no camera:
  // the nodes play their schedules unseen); the plant log holds the meter.
  const fs::path dir = fs::temp_directory_path() / ("drhc_sysid_f_" + std::to_string(getpid()));
  const Scenario sc = RunStepTests("sysid_fan", dir, false);
  const std::string plant_log = (dir / "plant.csv").string();
  for (const std::string side : {"tail", "main"}) {
    std::vector<BenchDataSet> steps, all;
    std::optional<FanBenchParams> truth;
    for (const VehicleConfig& v : sc.testbed.plant.vehicles) {
      if (SideOf(v) != side) continue;
      all.push_back(LoadBenchDataSet(plant_log, v.id));
      // The schedule of IC#7-IC#9 is one step; the staircase has many.
      const FleetVehicle* fv = sc.Find(v.id);
      if (fv->schedule->segments.size() == 1) steps.push_back(all.back());
      truth = std::get<FanBenchModel>(TrueModel(v)).params();
    }
    ASSERT_EQ(steps.size(), 2u) << side;  // IC#7 and IC#8 (tail) or IC#9 (main)
    // Two step levels for five coefficients: not identifiable, and said so.
    EXPECT_TRUE(IdentifyFanMap(steps).empty()) << side;
    // With the staircase, (52) recovers the bench's true map; the meter is
    // exact, so the bound is what its 20 ms average leaves: 0.1 %.
    ExpectIdentified(IdentifyFanMap(all), *truth, IdentifiedNames(ModelKind::kFan),
                     [](double t, const ParamEstimate&) { return 1e-3 * std::abs(t); });
  }
  fs::remove_all(dir);
}

TEST(SysidTest, ABadParameterFileIsNamed) {
  const fs::path dir = fs::temp_directory_path() / ("drhc_sysid_bad_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::string text = ReadFile(DRHC_SCENARIO_DIR "/compute_time.yaml");
  const std::string leader = "{id: 1, role: leader, reference: {type: line91}";
  text.replace(text.find(leader), leader.size(), leader + ", nominal_params: p.yaml");
  std::ofstream(dir / "s.yaml") << text;
  std::ofstream(dir / "p.yaml") << "model: wheeled\np1: 1\n";
  try {
    LoadScenario((dir / "s.yaml").string());
    ADD_FAILURE() << "a wheeled parameter file was accepted for a hovercraft";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("model"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("p.yaml"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace drhc
