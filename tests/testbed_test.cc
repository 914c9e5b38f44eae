#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "common/models/perturb.h"
#include "common/sim/plant.h"
#include "common/sim/radio.h"
#include "common/sim/vision.h"

namespace drhc {
namespace {

TEST(PlantTest, OneKilohertzMatchesAFinerReference) {
  const WheeledModel true_model(PerturbWithinBounds(WheeledParams{}, 3), Friction::kDiscontinuous);
  Plant coarse(1e-3), fine(1e-5);
  Eigen::VectorXd x0(5);
  x0 << 1.0, 1.0, 0.3, 0.0, 0.0;
  coarse.AddVehicle(true_model, x0);
  fine.AddVehicle(true_model, x0);
  for (int k = 0; k < 50; ++k) {  // 5 s of changing inputs
    const Eigen::Vector2d u(3.0 * std::sin(0.7 * k), 4.0 + 2.0 * std::cos(0.3 * k));
    coarse.SetInput(0, u);
    fine.SetInput(0, u);
    coarse.Advance(0.1);
    fine.Advance(0.1);
  }
  EXPECT_NEAR(coarse.time_s(), 5.0, 1e-12);
  EXPECT_LT((coarse.vehicle(0).x - fine.vehicle(0).x).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(PlantTest, StepVoltageGivesTheMotorsFirstOrderResponse) {
  // (43) with ω > 0: ω(t) = (a1 U − a3)/a2 (1 − e^{−a2 t}). The plant's first
  // 1 ms step starts at ω = 0, where sgn(0) = 0, which is worth ≈ a3·h/6 =
  // 1.6e-6 rad/s; hence 1e-5 (0.001 % of the final speed).
  const WheeledParams p = PerturbWithinBounds(WheeledParams{}, 5);
  Plant plant;
  plant.AddVehicle(WheeledModel(p, Friction::kDiscontinuous), Eigen::VectorXd::Zero(5));
  const double U = 0.4;  // IC#3's step
  plant.SetInput(0, Eigen::Vector2d(U, U));
  for (int k = 1; k <= 40; ++k) {
    plant.Advance(0.005);
    const double t = 0.005 * k;
    const double expected_l =
        (p.a1_left * U - p.a3_left) / p.a2_left * (1 - std::exp(-p.a2_left * t));
    const double expected_r =
        (p.a1_right * U - p.a3_right) / p.a2_right * (1 - std::exp(-p.a2_right * t));
    EXPECT_NEAR(plant.vehicle(0).x[WheeledModel::kOmegaL], expected_l, 1e-5) << t;
    EXPECT_NEAR(plant.vehicle(0).x[WheeledModel::kOmegaR], expected_r, 1e-5) << t;
  }
}

TEST(PlantTest, ClampsInputsAndIgnoresNonFiniteOnes) {
  Plant plant;
  plant.AddVehicle(HovercraftModel(), Eigen::VectorXd::Zero(6));
  plant.SetInput(0, Eigen::Vector2d(99.0, -99.0));
  EXPECT_EQ(plant.vehicle(0).u, Eigen::Vector2d(3.0, -3.0));
  plant.SetInput(0, Eigen::Vector2d(std::nan(""), 1.0));
  EXPECT_EQ(plant.vehicle(0).u, Eigen::Vector2d(3.0, 1.0));
}

// A vehicle moving on a known path, sampled by the camera.
struct CameraRun {
  std::vector<VisionFrame> frames;
  std::uint64_t captured = 0, dropped = 0;
};

CameraRun RunCamera(const VisionConfig& cfg, double duration_s) {
  VisionEmulator cam(cfg);
  CameraRun run;
  for (std::int64_t t = 0; t <= static_cast<std::int64_t>(duration_s * 1e6); t += 10'000) {
    const double s = t * 1e-6;
    cam.AddTruth(t, {1.0 + 0.2 * s, 2.0 - 0.1 * s, 0.5 + 0.3 * s});  // 100 Hz truth
    for (const VisionFrame& f : cam.Poll(t)) run.frames.push_back(f);
  }
  run.captured = cam.frames_captured();
  run.dropped = cam.frames_dropped();
  return run;
}

TEST(VisionTest, DelaysStayWithinBoundsAndFramesNeverReorder) {
  VisionConfig cfg;
  cfg.seed = 11;
  const CameraRun run = RunCamera(cfg, 60.0);
  ASSERT_GT(run.frames.size(), 1400u);
  for (size_t i = 0; i < run.frames.size(); ++i) {
    const VisionFrame& f = run.frames[i];
    EXPECT_LE(f.injected_delay_s, cfg.delay_max_s + 1e-9);
    EXPECT_GE(f.injected_delay_s, cfg.delay_min_s - 1e-9);
    EXPECT_EQ(f.capture_us % 40'000, 0);  // 25 Hz frame instants
    if (i > 0) {
      EXPECT_GT(f.capture_us, run.frames[i - 1].capture_us);
      EXPECT_GE(f.release_us, run.frames[i - 1].release_us);
    }
  }
}

TEST(VisionTest, NoiseMatchesTheConfiguredSigma) {
  VisionConfig cfg;
  cfg.sigma_position_m = 0.003;
  cfg.sigma_angle_rad = 0.02;
  cfg.seed = 12;
  const CameraRun run = RunCamera(cfg, 200.0);  // 5000 frames
  double sx = 0, sy = 0, sth = 0;
  for (const VisionFrame& f : run.frames) {
    const double t = f.capture_us * 1e-6;
    sx += std::pow(f.pose.x - (1.0 + 0.2 * t), 2);
    sy += std::pow(f.pose.y - (2.0 - 0.1 * t), 2);
    sth += std::pow(std::remainder(f.pose.theta - (0.5 + 0.3 * t), 2 * std::numbers::pi), 2);
  }
  const double n = static_cast<double>(run.frames.size());
  // The sample σ of n Gaussian draws is within ≈ 4/√(2n) of σ (relative) almost surely.
  const double tol = 4.0 / std::sqrt(2.0 * n);
  EXPECT_NEAR(std::sqrt(sx / n) / cfg.sigma_position_m, 1.0, tol);
  EXPECT_NEAR(std::sqrt(sy / n) / cfg.sigma_position_m, 1.0, tol);
  EXPECT_NEAR(std::sqrt(sth / n) / cfg.sigma_angle_rad, 1.0, tol);
}

TEST(VisionTest, DropRateIsWithinBinomialBounds) {
  VisionConfig cfg;
  cfg.drop_probability = 0.1;
  cfg.seed = 13;
  const CameraRun run = RunCamera(cfg, 200.0);
  const double n = static_cast<double>(run.dropped + run.frames.size());
  const double p = run.dropped / n;
  EXPECT_NEAR(p, 0.1, 4.0 * std::sqrt(0.1 * 0.9 / n));  // 4 binomial σ
}

TEST(VisionTest, FiniteDifferencesOfAKnownMotionAreCorrect) {
  for (Differencing d : {Differencing::kCentral, Differencing::kBackward}) {
    VisionConfig cfg;
    cfg.sigma_position_m = 0.0;
    cfg.sigma_angle_rad = 0.0;
    cfg.differencing = d;
    const CameraRun run = RunCamera(cfg, 5.0);
    ASSERT_GT(run.frames.size(), 100u);
    for (const VisionFrame& f : run.frames) {
      EXPECT_NEAR(f.velocity.x, 0.2, 1e-9);
      EXPECT_NEAR(f.velocity.y, -0.1, 1e-9);
      EXPECT_NEAR(f.velocity.theta, 0.3, 1e-9);
    }
    // Central differences cost one frame: the frame leaves after the next capture.
    if (d == Differencing::kCentral) {
      for (const VisionFrame& f : run.frames)
        EXPECT_GE(f.release_us - f.capture_us, 40'000 + 20'000);
    }
  }
}

TEST(VisionTest, ATruthGapMakesNoFramesInsideIt) {
  // A second of truth, then none for 10 s (the plant stopped, or a Truth's
  // time jumped), then a second more: the camera makes no frame inside the
  // gap, and the first frames after it are not differenced across it.
  VisionConfig cfg;
  cfg.sigma_position_m = 0.0;
  cfg.sigma_angle_rad = 0.0;
  VisionEmulator cam(cfg);
  std::vector<VisionFrame> frames;
  auto feed = [&](std::int64_t from_us, std::int64_t to_us) {
    for (std::int64_t t = from_us; t <= to_us; t += 10'000) {
      const double s = t * 1e-6;
      cam.AddTruth(t, {0.2 * s, 0.0, 0.0});
      for (const VisionFrame& f : cam.Poll(t)) frames.push_back(f);
    }
  };
  feed(0, 1'000'000);
  const std::size_t before = frames.size();
  feed(11'000'000, 12'000'000);
  EXPECT_EQ(cam.truth_gaps(), 1u);
  ASSERT_GT(frames.size(), before + 15);
  for (const VisionFrame& f : frames) {
    EXPECT_TRUE(f.capture_us <= 1'000'000 || f.capture_us > 11'000'000) << f.capture_us;
    EXPECT_NEAR(f.velocity.x, 0.2, 1e-9);  // never (x after − x before) / dt
  }
  // Nor is a huge jump a flood: one truth 1e12 µs later makes no frames at all
  // until the next brackets a frame instant.
  cam.AddTruth(1'000'000'000'000, {});
  EXPECT_LT(cam.frames_captured(), 100u);
}

RadioConfig TestRadio() {
  RadioConfig c;
  c.neutral_v = Eigen::Vector2d(0.5, -0.5);  // neutral need not be 0 V
  c.command_timeout_s = 0.1;                 // T_cmd; commands come every 10 ms here
  c.max_command_age_s = 0.1;
  return c;
}

wire::Command Cmd(std::int64_t start_us, float a, float b, int samples = 50) {
  wire::Command c;
  c.vehicle = 1;
  c.start_us = start_us;
  c.dt_us = 20'000;
  c.num_inputs = 2;
  for (int k = 0; k < samples; ++k) c.inputs.insert(c.inputs.end(), {a, b});
  return c;
}

TEST(RadioTest, QuantizesAndSaturatesExactly) {
  RadioChannel r(TestRadio());
  const double lsb = 20.0 / 4095.0;
  EXPECT_DOUBLE_EQ(r.Lsb(), lsb);
  EXPECT_DOUBLE_EQ(r.Quantize(-10.0), -10.0);
  EXPECT_DOUBLE_EQ(r.Quantize(10.0), 10.0);
  EXPECT_DOUBLE_EQ(r.Quantize(25.0), 10.0);
  EXPECT_DOUBLE_EQ(r.Quantize(-1e30), -10.0);
  EXPECT_DOUBLE_EQ(r.Quantize(0.0), -10.0 + std::round(10.0 / lsb) * lsb);
  const double g = r.Quantize(1.0);  // a grid value: within ±LSB/2 it maps to itself
  EXPECT_LE(std::abs(g - 1.0), 0.5 * lsb + 1e-12);
  EXPECT_DOUBLE_EQ(r.Quantize(g + 0.4 * lsb), g);
  EXPECT_DOUBLE_EQ(r.Quantize(g - 0.4 * lsb), g);
  EXPECT_NEAR(r.Quantize(g + 0.6 * lsb), g + lsb, 1e-12);
}

TEST(RadioTest, StartsNeutralAndArmsAfterKValidCommands) {
  RadioChannel r(TestRadio());
  EXPECT_TRUE(r.neutral());
  EXPECT_EQ(r.Frame(0), Eigen::Vector2d(r.Quantize(0.5), r.Quantize(-0.5)));
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(r.Frame(k * 20'000), Eigen::Vector2d(r.Quantize(0.5), r.Quantize(-0.5))) << k;
    ASSERT_TRUE(r.OnCommand(Cmd(k * 20'000, 2.0f, 2.0f), k * 20'000));
  }
  EXPECT_TRUE(r.armed());
  const Eigen::VectorXd out = r.Frame(60'000);
  EXPECT_FALSE(r.neutral());
  EXPECT_GT(out[0], 0.5);
}

// Retarded actuation (17): a command that starts one period later waits for
// its start while the current one keeps playing.
TEST(RadioTest, ACommandStartingLaterWaitsForItsStart) {
  RadioConfig cfg = TestRadio();
  cfg.rate_limit_v_per_s = 1e6;  // see the step itself
  RadioChannel r(cfg);
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(r.OnCommand(Cmd(k * 20'000, 2.0f, 2.0f), k * 20'000));
  EXPECT_DOUBLE_EQ(r.Frame(60'000)[0], r.Quantize(2.0));
  ASSERT_TRUE(r.OnCommand(Cmd(160'000, -3.0f, -3.0f), 60'000));  // starts in 100 ms
  for (std::int64_t t = 80'000; t < 160'000; t += 20'000) {
    EXPECT_DOUBLE_EQ(r.Frame(t)[0], r.Quantize(2.0)) << t;
  }
  // The next one arrives after the pending one's start, before a frame
  // promoted it: the pending one still takes over, then waits its turn.
  ASSERT_TRUE(r.OnCommand(Cmd(260'000, 1.0f, 1.0f), 165'000));
  EXPECT_DOUBLE_EQ(r.Frame(180'000)[0], r.Quantize(-3.0));
  EXPECT_DOUBLE_EQ(r.Frame(260'000)[0], r.Quantize(1.0));
  EXPECT_FALSE(r.neutral());
}

// Arms the channel, then feeds commands every 10 ms until a random instant,
// after which 'cause' stops any valid command reaching it; returns how long
// after the last valid command the output was neutral. Cause 4: global time
// holds still from then on (a backward clock correction, a restarted master)
// while local time runs, and the nodes, whose time stands too, send nothing.
double TimeToNeutral(std::mt19937_64& rng, int cause) {
  RadioConfig cfg = TestRadio();
  RadioChannel r(cfg);
  std::uniform_int_distribution<int> phase(0, 19'999);
  const std::int64_t last = 200'000 + phase(rng);
  std::int64_t last_valid = -1;
  std::int64_t next_frame = 0;
  for (std::int64_t t = 0; t < last + 400'000; t += 1'000) {
    const std::int64_t global = cause == 4 && t > last ? last : t;
    if (t % 10'000 == 0 || t == last) {
      wire::Command c = Cmd(global, 3.0f, -3.0f);
      bool deliver = true;
      if (t > last) {
        switch (cause) {
          case 0:
            deliver = false;
            break;  // silence
          case 1:
            c.start_us = t - 500'000;
            break;  // stale timestamps
          case 2:
            deliver = false;
            break;  // bad tag: the decoder drops it
          case 3:
            c.inputs[0] = std::numeric_limits<float>::quiet_NaN();
            break;  // garbage
          case 4:
            deliver = false;
            break;  // global time stands still
        }
      }
      if (deliver && r.OnCommand(c, global, t)) last_valid = t;
    }
    if (t == next_frame) {
      r.Frame(global, t);
      next_frame += 20'000;
      if (t > last && r.neutral()) return (t - last_valid) * 1e-6;
    }
  }
  return 1e9;
}

TEST(RadioTest, GoesNeutralWithinTCmdPlusAFrameWhateverTheCause) {
  std::mt19937_64 rng(21);
  for (int cause = 0; cause < 5; ++cause) {
    double worst = 0;
    for (int trial = 0; trial < 200; ++trial) worst = std::max(worst, TimeToNeutral(rng, cause));
    EXPECT_LE(worst, 0.1 + 0.02 + 1e-9) << "cause " << cause;
    EXPECT_GT(worst, 0.08) << "cause " << cause;  // and not long before T_cmd either
  }
}

TEST(RadioTest, OutputsStayWithinLimitsAndRateLimitsForAdversarialCommands) {
  RadioChannel r(TestRadio());
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<float> U(-20.0f, 20.0f);
  std::uniform_int_distribution<int> kind(0, 9);
  const float specials[] = {std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            1e30f,
                            -1e30f,
                            0.0f};
  Eigen::VectorXd prev = r.Frame(0);
  const double step = 200.0 / 50.0 + 1e-9;
  for (int i = 1; i <= 100'000; ++i) {
    const std::int64_t t = i * 20'000LL;
    wire::Command c = Cmd(t - 5'000, U(rng), U(rng), 1 + i % 50);
    const int k = kind(rng);
    if (k == 0) c.inputs[i % c.inputs.size()] = specials[i % 6];
    if (k == 1) c.inputs.assign(c.inputs.size(), (i % 2) ? 1e30f : -1e30f);  // jumps
    if (k == 2) c.num_inputs = 3;
    r.OnCommand(c, t);
    const Eigen::VectorXd out = r.Frame(t);
    ASSERT_TRUE(out.allFinite()) << i;
    ASSERT_LE(out.cwiseAbs().maxCoeff(), 10.0) << i;
    if (!r.neutral()) {
      ASSERT_LE((out - prev).cwiseAbs().maxCoeff(), step) << i;
    }
    prev = out;
  }
}

}  // namespace
}  // namespace drhc
