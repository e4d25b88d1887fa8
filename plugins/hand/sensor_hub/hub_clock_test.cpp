#include "hand/sensor_hub/hub_clock.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace plexus::hand::hub {
namespace {

// A hub whose clock runs `rate` times the host's from host time `boot_ns`, sending a frame every
// 10 ms of hub time that arrives after a delay of 0.2 ms plus exponential jitter (mean 0.5 ms),
// and, with `bursts`, one frame in 50 held up by 40 ms.
struct SyntheticHub {
  double rate = 1.0 + 250e-6;
  std::int64_t boot_ns = 5'000'000'000;
  bool bursts = true;
  std::mt19937 random{15};
  std::exponential_distribution<double> jitter{1.0 / 0.5e-3};

  std::int64_t TrueHost(std::uint64_t hub_us) const {
    return boot_ns + std::llround(static_cast<double>(hub_us) * 1000.0 / rate);
  }
  std::int64_t Arrival(std::uint64_t hub_us, int frame) {
    double delay = 0.2e-3 + jitter(random);
    if (bursts && frame % 50 == 17) delay += 40e-3;
    return TrueHost(hub_us) + std::llround(delay * 1e9);
  }
};

TEST(HubClock, FollowsADriftingClockThroughJitterAndDelayedFrames) {
  SyntheticHub hub;
  HubClock clock;
  double worst_late_ms = 0.0;
  for (int frame = 0; frame < 60 * 100; ++frame) {
    const std::uint64_t hub_us = 10'000ull * static_cast<unsigned>(frame);
    const HubClock::Mapping at = clock.Observe(hub_us, hub.Arrival(hub_us, frame));
    EXPECT_EQ(at.restarted, frame == 0);
    if (frame < 3 * 100) continue;  // three buckets to fit a drift
    const double late_ms = (at.host_ns - hub.TrueHost(hub_us)) * 1e-6;
    // Never before the truth plus the least delay less the jitter's smallest; never late by a
    // delayed frame's 40 ms.
    EXPECT_GT(late_ms, 0.15) << frame;
    worst_late_ms = std::max(worst_late_ms, late_ms);
  }
  EXPECT_LT(worst_late_ms, 0.4);
  // The host's clock runs 1/rate - 1 = -250 ppm against the hub's.
  EXPECT_NEAR(clock.drift(), 1.0 / hub.rate - 1.0, 5e-6);
}

TEST(HubClock, AnOffsetAloneBeforeTwoBuckets) {
  HubClock clock;
  EXPECT_EQ(clock.ToHost(7), 7000);
  clock.Observe(1'000, 2'000'000);
  clock.Observe(2'000, 2'500'000);  // less delayed: the minimum
  EXPECT_EQ(clock.ToHost(3'000), 3'000'000 + 500'000);
  EXPECT_EQ(clock.drift(), 0.0);
  // A frame is never mapped after it arrived.
  EXPECT_EQ(clock.Observe(10'000, 9'000'000).host_ns, 9'000'000);
}

TEST(HubClock, StartsANewMapWhenTheHubResets) {
  SyntheticHub hub{.bursts = false};
  HubClock clock;
  for (int frame = 0; frame < 2000; ++frame) {
    const std::uint64_t hub_us = 10'000ull * static_cast<unsigned>(frame);
    clock.Observe(hub_us, hub.Arrival(hub_us, frame));
  }
  // The hub reboots 20 s later (host time) with its clock at 0 and another rate.
  SyntheticHub reborn{
      .rate = 1.0 - 400e-6, .boot_ns = hub.boot_ns + 40'000'000'000, .bursts = false};
  bool restarted = false;
  for (int frame = 0; frame < 1000; ++frame) {
    const std::uint64_t hub_us = 10'000ull * static_cast<unsigned>(frame);
    const HubClock::Mapping at = clock.Observe(hub_us, reborn.Arrival(hub_us, frame));
    if (frame == 0) restarted = at.restarted;
    if (frame >= 300) {
      EXPECT_NEAR((at.host_ns - reborn.TrueHost(hub_us)) * 1e-6, 0.3, 0.2) << frame;
    }
  }
  EXPECT_TRUE(restarted);
  EXPECT_NEAR(clock.drift(), 1.0 / reborn.rate - 1.0, 10e-6);
}

TEST(HubClock, AHubClockAheadOfTheHostsIsANewHub) {
  HubClock clock;
  clock.Observe(1'000'000, 1'000'000'000);
  // 100 s of hub time within 1 s of host time: no clock drifts that fast.
  EXPECT_TRUE(clock.Observe(101'000'000, 2'000'000'000).restarted);
  EXPECT_FALSE(clock.Observe(101'010'000, 2'010'000'000).restarted);
  clock.Restart();
  EXPECT_TRUE(clock.Observe(101'020'000, 2'020'000'000).restarted);
}

}  // namespace
}  // namespace plexus::hand::hub
