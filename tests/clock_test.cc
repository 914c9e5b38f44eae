#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "common/clock/clock_estimator.h"
#include "common/clock/global_time.h"
#include "common/clock/sync_requests.h"

namespace drhc {
namespace {

// A follower clock L(t) = (1 + skew) t + offset against the master's t, and a
// network whose round trip jitters by 0-30 ms (uniform one-way delays in
// [0, 15 ms] each way) with independent loss in each direction, all in
// virtual time (µs).
struct VirtualLink {
  double offset_us = 0.5e6;
  double skew_ppm = 200.0;
  double jitter_us = 15e3;  // per direction
  bool one_sided = false;   // the jitter on the requests only (as the fault layer's)
  double loss = 0.2;
  double master_step_us = 0.0;  // added to the master clock from step_at_us on
  double step_at_us = 1e18;
  std::mt19937_64 rng{7};

  double Local(double t) const { return (1.0 + skew_ppm * 1e-6) * t + offset_us; }
  double Master(double t) const { return t + (t >= step_at_us ? master_step_us : 0.0); }
  // One exchange started at true time t; nullopt when lost.
  std::optional<SyncSample> Exchange(double t) {
    std::uniform_real_distribution<double> U(0.0, 1.0);
    if (U(rng) < loss || U(rng) < loss) return std::nullopt;
    const double up = jitter_us * U(rng), turn = 50.0;
    const double down = one_sided ? 30.0 : jitter_us * U(rng);
    SyncSample s;
    s.t1_us = std::llround(Local(t));
    s.t2_us = std::llround(Master(t + up));
    s.t3_us = std::llround(Master(t + up + turn));
    s.t4_us = std::llround(Local(t + up + turn + down));
    return s;
  }
};

// Error of the estimate at true time t: estimated global − master time.
double Error(const ClockEstimator& e, const VirtualLink& link, double t) {
  return static_cast<double>(*e.ToGlobal(std::llround(link.Local(t)))) - link.Master(t);
}

TEST(ClockTest, ConvergesUnderOffsetSkewJitterAndLoss) {
  // +0.5 s offset, +200 ppm skew, 0-30 ms jitter, 20 % loss, 10 exchanges/s.
  VirtualLink link;
  ClockEstimator est;
  std::vector<double> errors;
  for (double t = 0; t < 300e6; t += 100e3) {
    if (auto s = link.Exchange(t)) est.AddSample(*s);
    if (t >= 10e6) {
      ASSERT_EQ(est.Status(std::llround(link.Local(t))), SyncStatus::kSynced) << t;
      errors.push_back(std::abs(Error(est, link, t)));
      // The bound is a bound: the truth is never outside it.
      ASSERT_LE(errors.back(), est.ErrorBound(std::llround(link.Local(t)))) << t;
    }
  }
  std::sort(errors.begin(), errors.end());
  std::printf("p50 %.0f p99 %.0f max %.0f µs, drift %.2f ppm\n", errors[errors.size() / 2],
              errors[errors.size() * 99 / 100], errors.back(), est.drift_ppm());
  EXPECT_LE(errors[errors.size() * 99 / 100], 1000.0) << "p99 |error| µs";
  // The estimated drift of global against local time is −skew/(1 + skew).
  EXPECT_NEAR(est.drift_ppm(), -200.0 / (1 + 200e-6), 5.0);
}

// Delays on one side only bias every sample's offset by half its delay, the
// same way: a fit to the samples' middles is off by that bias and its spread
// says nothing of it. The interval estimate takes no side: the truth stays
// inside the bound, and sync is kept, for every seed.
// Requests go as SyncedClock sends them: at 50 Hz until synced, then 10 Hz.
TEST(ClockTest, TheBoundHoldsWhenOnlyTheRequestsAreDelayed) {
  std::vector<double> errors, first_sync_s;
  double worst_ratio = 0.0;
  for (int seed = 1; seed <= 10; ++seed) {
    VirtualLink link;  // +0.5 s, +200 ppm, 20 % loss
    link.rng.seed(seed);
    link.one_sided = true;
    link.jitter_us = 30e3;  // requests U(0, 30 ms), replies 30 µs
    GlobalTime gt;
    int tick = 0;
    for (double t = 0; t < 50e6; t += 20e3) {
      const bool synced = gt.health().synced;
      if (!synced || ++tick % 5 == 0) {
        if (auto s = link.Exchange(t)) gt.AddSample(*s);
      }
      const std::int64_t local = std::llround(link.Local(t));
      const auto g = gt.Synced(local);
      if (!g) continue;
      if (!synced) first_sync_s.push_back(t * 1e-6);
      const double error = std::abs(static_cast<double>(*g) - link.Master(t));
      errors.push_back(error);
      worst_ratio = std::max(worst_ratio, error / gt.estimator().ErrorBound(local));
    }
    EXPECT_EQ(gt.health().losses, 0) << "seed " << seed << ": " << gt.health().last_loss;
  }
  std::sort(errors.begin(), errors.end());
  std::sort(first_sync_s.begin(), first_sync_s.end());
  ASSERT_EQ(first_sync_s.size(), 10u);  // each seed synced once and never lost it
  std::printf(
      "|error| p50 %.0f p99 %.0f max %.0f µs, at most %.2f of the bound, first synced at "
      "%.1f s median, %.1f s at the latest\n",
      errors[errors.size() / 2], errors[errors.size() * 99 / 100], errors.back(), worst_ratio,
      first_sync_s[5], first_sync_s.back());
  EXPECT_LE(worst_ratio, 1.0);
  EXPECT_LE(first_sync_s.back(), 6.0);
  EXPECT_LE(errors[errors.size() * 99 / 100], 1200.0);
}

TEST(ClockTest, DetectsAMasterStepAndResyncsWithinFiveSamples) {
  VirtualLink link;
  link.master_step_us = 1e6;
  link.step_at_us = 40e6;
  link.loss = 0.0;
  ClockEstimator est;
  int samples_after_step = 0;
  bool resynced = false;
  for (double t = 0; t < 60e6; t += 100e3) {
    if (auto s = link.Exchange(t)) {
      est.AddSample(*s);
      if (t >= link.step_at_us && !resynced) {
        ++samples_after_step;
        resynced = std::abs(Error(est, link, t)) < 20e3;
      }
    }
  }
  EXPECT_EQ(est.steps_detected(), 1);
  EXPECT_TRUE(resynced);
  EXPECT_LE(samples_after_step, 5);
  EXPECT_LT(std::abs(Error(est, link, 59.9e6)), 1000.0);
}

TEST(ClockTest, GoesUnsyncedWhenHoldoverExceedsItsBound) {
  VirtualLink link;
  ClockEstimator est;  // 10 ppm assumed holdover drift, 2 ms limit
  double t = 0;
  for (; t < 30e6; t += 100e3) {
    if (auto s = link.Exchange(t)) est.AddSample(*s);
  }
  const auto local = [&](double tt) { return std::llround(link.Local(tt)); };
  ASSERT_EQ(est.Status(local(t)), SyncStatus::kSynced);
  const double bound_at_loss = est.ErrorBound(local(t));
  // The master is gone: the bound grows with time since the last sample.
  double unsynced_at = -1;
  for (double tt = t; tt < t + 1000e6; tt += 1e6) {
    if (est.Status(local(tt)) == SyncStatus::kUnsynced) {
      unsynced_at = tt;
      break;
    }
    EXPECT_LE(est.ErrorBound(local(tt)), 2000.0);
  }
  ASSERT_GT(unsynced_at, 0);
  EXPECT_GT(est.ErrorBound(local(unsynced_at)), 2000.0);
  // The bound grows at the assumed 10 ppm plus half the range of drifts the
  // samples admit (the lines through the samples fan out as time goes on).
  const double ppm = 10.0 + est.drift_halfwidth_ppm();
  std::printf("bound at loss %.0f µs, drift ±%.2f ppm, unsynced after %.0f s\n", bound_at_loss,
              est.drift_halfwidth_ppm(), (unsynced_at - t) / 1e6);
  EXPECT_NEAR((unsynced_at - t) / 1e6, (2000.0 - bound_at_loss) / ppm, 2.0);
}

// A restarted clock_master (its time starts again 11 s back): the process
// loses global time for good within the estimator's three step samples,
// while the holdover carries the old timeline on for the plant.
TEST(ClockTest, AMasterThatRestartsEndsSyncForGoodWhileTheHoldoverRunsOn) {
  VirtualLink link;  // a LAN: 0-2 ms round trips
  link.loss = 0.0;
  link.jitter_us = 1e3;
  link.master_step_us = -11e6;
  link.step_at_us = 20e6;
  GlobalTime gt;
  const auto local = [&](double t) { return std::llround(link.Local(t)); };
  std::optional<double> lost_at;
  std::int64_t last_held = INT64_MIN;
  for (double t = 0; t < 30e6; t += 100e3) {
    if (auto s = link.Exchange(t)) gt.AddSample(*s);
    const auto synced = gt.Synced(local(t));
    const auto held = gt.Holdover(local(t));
    if (t < 5e6) continue;
    if (t < link.step_at_us) {
      ASSERT_TRUE(synced) << t;
      EXPECT_NEAR(static_cast<double>(*synced) - link.Master(t), 0.0, 5e3) << t;
    }
    if (!synced && !lost_at) lost_at = t;
    // The holdover never stops, never runs backwards, and stays on the old
    // timeline (true time t) to the skew over 10 s (200 ppm: 2 ms).
    ASSERT_TRUE(held) << t;
    EXPECT_GE(*held, last_held);
    last_held = *held;
    EXPECT_NEAR(static_cast<double>(*held) - t, 0.0, 5e3) << t;
  }
  ASSERT_TRUE(lost_at);
  EXPECT_GE(*lost_at, link.step_at_us);
  EXPECT_LE(*lost_at, link.step_at_us + 0.5e6);  // three samples at 10 Hz
  const SyncHealth& h = gt.health();
  EXPECT_TRUE(h.ever_synced);
  EXPECT_TRUE(h.master_stepped);
  EXPECT_EQ(h.losses, 1);
  EXPECT_NE(h.last_loss.find("stepped by -11"), std::string::npos) << h.last_loss;
  EXPECT_FALSE(gt.Synced(local(29.9e6)));  // for good, though the new fit is good
}

// A correction under the limit (1.5 ms against 2 ms) is absorbed: global
// time holds still until the estimate catches up, and sync is not lost.
TEST(ClockTest, AMasterCorrectionUnderTheLimitIsAbsorbed) {
  VirtualLink link;
  link.loss = 0.0;
  link.jitter_us = 100.0;
  link.master_step_us = -1.5e3;
  link.step_at_us = 20e6;
  GlobalTime gt;
  std::int64_t last = INT64_MIN;
  for (double t = 0; t < 30e6; t += 100e3) {
    if (auto s = link.Exchange(t)) gt.AddSample(*s);
    const auto g = gt.Synced(std::llround(link.Local(t)));
    if (t < 5e6) continue;
    ASSERT_TRUE(g) << t;
    EXPECT_GE(*g, last);
    last = *g;
  }
  EXPECT_EQ(gt.estimator().steps_detected(), 1);  // it was seen
  EXPECT_EQ(gt.health().losses, 0);
  EXPECT_FALSE(gt.health().master_stepped);
}

// The master goes silent until holdover runs out (a loss, with its reason),
// then comes back on the same timeline: synced again, the loss remembered.
TEST(ClockTest, HoldoverRunningOutIsALossAndSyncCanReturn) {
  VirtualLink link;  // a LAN: 0-2 ms round trips
  link.loss = 0.0;
  link.jitter_us = 1e3;
  GlobalTime gt;
  const auto local = [&](double t) { return std::llround(link.Local(t)); };
  double t = 0;
  for (; t < 10e6; t += 100e3) {
    if (auto s = link.Exchange(t)) gt.AddSample(*s);
  }
  ASSERT_TRUE(gt.Synced(local(t)));
  const double silent_until = t + 300e6;  // 2 ms at 10 ppm: ~200 s of holdover
  for (; t < silent_until; t += 1e6) gt.Synced(local(t));
  EXPECT_FALSE(gt.Synced(local(t)));
  EXPECT_EQ(gt.health().losses, 1);
  EXPECT_NE(gt.health().last_loss.find("holdover ran out"), std::string::npos)
      << gt.health().last_loss;
  ASSERT_TRUE(gt.Holdover(local(t)));
  for (const double end = t + 5e6; t < end; t += 100e3) {
    if (auto s = link.Exchange(t)) gt.AddSample(*s);
  }
  EXPECT_TRUE(gt.Synced(local(t)));
  EXPECT_TRUE(gt.health().synced);
  EXPECT_EQ(gt.health().losses, 1);
  EXPECT_FALSE(gt.health().master_stepped);
}

TEST(ClockTest, IsUnsyncedBeforeAnySampleAndDropsImpossibleOnes) {
  ClockEstimator est;
  EXPECT_EQ(est.Status(0), SyncStatus::kUnsynced);
  EXPECT_FALSE(est.ToGlobal(0));
  EXPECT_FALSE(est.AddSample({100, 50, 60, 90}));  // T4 − T1 < T3 − T2: negative delay
}

TEST(ClockTest, AReplyMatchesOneOutstandingRequestOnce) {
  OutstandingSyncRequests r;
  EXPECT_FALSE(r.Match(100));  // nothing sent yet: a forged reply
  r.Sent(100);
  r.Sent(200);
  EXPECT_FALSE(r.Match(150));  // a t1 never sent
  EXPECT_TRUE(r.Match(200));   // replies may come out of order
  EXPECT_FALSE(r.Match(200));  // a replay of it
  EXPECT_TRUE(r.Match(100));
  // Only the last kSize requests stay outstanding.
  for (int i = 0; i < OutstandingSyncRequests::kSize + 1; ++i) r.Sent(1000 + i);
  EXPECT_FALSE(r.Match(1000));
  EXPECT_TRUE(r.Match(1001));
  EXPECT_TRUE(r.Match(1000 + OutstandingSyncRequests::kSize));
}

TEST(ClockTest, MonotonicGlobalTimeNeverRunsBackwards) {
  MonotonicGlobalClock clock;
  EXPECT_EQ(clock.Now(1000), 1000);
  EXPECT_EQ(clock.Now(900), 1000);  // the estimate moved back: hold
  EXPECT_EQ(clock.Now(1100), 1100);
}

}  // namespace
}  // namespace drhc
