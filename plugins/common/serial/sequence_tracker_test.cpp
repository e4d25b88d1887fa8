#include "common/serial/sequence_tracker.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace plexus::serial {
namespace {

TEST(SequenceTracker, JudgesEachFrameAgainstThePreviousOne) {
  using Tracker = SequenceTracker<std::uint32_t>;
  using Verdict = Tracker::Verdict;
  using Result = Tracker::Result;
  Tracker tracker;
  EXPECT_EQ(tracker.Observe(5), (Result{Verdict::kFirst}));
  EXPECT_EQ(tracker.Observe(6), (Result{Verdict::kNext, 5}));
  EXPECT_EQ(tracker.Observe(10), (Result{Verdict::kSkipped, 6, 3}));
  EXPECT_EQ(tracker.Observe(10), (Result{Verdict::kRepeated, 10}));
  EXPECT_EQ(tracker.Observe(4), (Result{Verdict::kBackwards, 10}));
  EXPECT_EQ(tracker.Observe(0), (Result{Verdict::kRestarted, 4}));
  tracker.Restart();
  EXPECT_EQ(tracker.Observe(0), (Result{Verdict::kFirst}));
}

TEST(SequenceTracker, FollowsA32BitCounterAcrossItsWrap) {
  using Tracker = SequenceTracker<std::uint32_t>;
  Tracker tracker;
  tracker.Observe(UINT32_MAX - 1);
  EXPECT_EQ(tracker.Observe(UINT32_MAX).verdict, Tracker::Verdict::kNext);
  EXPECT_EQ(tracker.Observe(0).verdict, Tracker::Verdict::kNext);  // not a restart
  tracker.Observe(UINT32_MAX);
  EXPECT_EQ(tracker.Observe(2).missed, 2u);
  // Half the range ahead is still a gap; one more is behind.
  tracker.Observe(0);
  EXPECT_EQ(tracker.Observe(1u + (UINT32_MAX / 2)).verdict, Tracker::Verdict::kSkipped);
  tracker.Observe(0);
  EXPECT_EQ(tracker.Observe(2u + (UINT32_MAX / 2)).verdict, Tracker::Verdict::kBackwards);
}

TEST(SequenceTracker, FollowsA16BitCounterAcrossItsWrap) {
  using Tracker = SequenceTracker<std::uint16_t>;
  using Result = Tracker::Result;
  Tracker tracker;
  tracker.Observe(65535);
  EXPECT_EQ(tracker.Observe(0), (Result{Tracker::Verdict::kNext, 65535}));
  EXPECT_EQ(tracker.Observe(3), (Result{Tracker::Verdict::kSkipped, 0, 2}));
  EXPECT_EQ(tracker.Observe(65530).verdict, Tracker::Verdict::kBackwards);
  tracker.Observe(65534);
  EXPECT_EQ(tracker.Observe(1), (Result{Tracker::Verdict::kSkipped, 65534, 2}));
}

}  // namespace
}  // namespace plexus::serial
