// Tracking-loss detection: what counts as a loss, that one loss is one event until tracking
// resumes, and the innovation (χ² gate) criterion beside the observation count.
#include <gtest/gtest.h>

#include "spherebench/vio/pipeline/tracking_health.h"

namespace sb::vio {
namespace {

constexpr TimeNs kPeriod = 50'000'000;

eskf::FrameResult gate(int used, int rejected) {
  eskf::FrameResult r;
  r.landmarks_used = used;
  r.landmarks_rejected_chi2 = rejected;
  return r;
}

TEST(TrackingHealth, FewObservationsForLostFramesInARowAreOneEventUntilTrackingResumes) {
  TrackingHealth h(HealthConfig{});  // fewer than 10 in 5 frames
  const int counts[] = {200, 3, 0, 0, 0, 0, 0, 0, 0, 150, 140};
  int lost_at = -1;
  for (int f = 0; f < 11; ++f) {
    if (h.observe_frontend(f * kPeriod, counts[f])) lost_at = f;
  }
  ASSERT_EQ(h.events().size(), 1u);  // frames 6–8 are still the same loss
  EXPECT_EQ(lost_at, 5);             // the fifth starved frame
  EXPECT_EQ(h.events()[0].t_ns, 5 * kPeriod);
  EXPECT_EQ(h.events()[0].recovered_t_ns, 9 * kPeriod);
  EXPECT_NE(h.events()[0].reason.find("fewer than 10 observations in 5 frames in a row"), std::string::npos);
}

TEST(TrackingHealth, AShortDropIsNoLoss) {
  TrackingHealth h(HealthConfig{});
  for (int f = 0; f < 20; ++f) h.observe_frontend(f * kPeriod, f % 5 == 4 ? 200 : 0);  // 4 starved, 1 good
  EXPECT_TRUE(h.events().empty());
}

TEST(TrackingHealth, TheGateRejectingAQuarterOfTheLandmarksOverLostFramesIsALoss) {
  TrackingHealth h(HealthConfig{});  // more than 25 % of the landmarks tested over the last 5 frames
  for (int f = 0; f < 10; ++f) EXPECT_FALSE(h.observe_update(f * kPeriod, gate(8, 2)));  // 20 %: healthy
  // A fault: 40 % rejected, dipping to 10 % once. Pooled over 5 frames: 2+2+2+2+4 = 12 of 50, then
  // 2+2+2+4+1 = 11 (the dip), then 2+2+4+1+4 = 13 of 50, over a quarter.
  EXPECT_FALSE(h.observe_update(10 * kPeriod, gate(6, 4)));  // 12 of 50
  EXPECT_FALSE(h.observe_update(11 * kPeriod, gate(9, 1)));  // the dip: 11 of 50
  EXPECT_TRUE(h.observe_update(12 * kPeriod, gate(6, 4)));   // 13 of 50 = 26 %
  ASSERT_EQ(h.events().size(), 1u);
  EXPECT_EQ(h.events()[0].t_ns, 12 * kPeriod);
  EXPECT_NE(h.events()[0].reason.find("the chi-square gate rejected 13 of the 50 landmarks tested in the last 5 "
                                      "frames (more than 25 %)"),
            std::string::npos)
      << h.events()[0].reason;
}

TEST(TrackingHealth, OneBadFrameAmongGoodOnesIsNoLoss) {
  TrackingHealth h(HealthConfig{});
  for (int f = 0; f < 20; ++f) h.observe_update(f * kPeriod, f == 10 ? gate(0, 10) : gate(10, 0));  // 10 of 50
  EXPECT_TRUE(h.events().empty());
}

TEST(TrackingHealth, FramesTestingTooFewLandmarksDoNotCount) {
  TrackingHealth h(HealthConfig{});
  for (int f = 0; f < 20; ++f) h.observe_update(f * kPeriod, gate(0, 4));  // all rejected, but only 4 tested
  EXPECT_TRUE(h.events().empty());
}

TEST(TrackingHealth, ZeroMinObservationsAndAFractionOfOneNeverLose) {
  HealthConfig c;
  c.min_observations = 0;
  c.max_rejected_fraction = 1.0;
  TrackingHealth h(c);
  for (int f = 0; f < 20; ++f) {
    h.observe_frontend(f * kPeriod, 0);
    h.observe_update(f * kPeriod, gate(0, 50));
  }
  EXPECT_TRUE(h.events().empty());
}

}  // namespace
}  // namespace sb::vio
