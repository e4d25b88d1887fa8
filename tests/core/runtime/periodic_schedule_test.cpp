#include "runtime/periodic_schedule.h"

#include <gtest/gtest.h>

namespace plexus::internal {
namespace {

TEST(PeriodicSchedule, ARateWhosePeriodIsNoWholeNumberOfNanosecondsDoesNotDrift) {
  const PeriodicSchedule schedule{.start_ns = 1'000, .rate_hz = 30.0};
  EXPECT_EQ(schedule.DueTime(1), 1'000 + 33'333'333);
  EXPECT_EQ(schedule.DueTime(2), 1'000 + 66'666'667);
  EXPECT_EQ(schedule.DueTime(30'000), 1'000 + 1'000'000'000'000);
}

// The executor gives both, the period rounded to nanoseconds: when it is exact the due times are
// its multiples (an integer product), the same as the rate's, however long the run.
TEST(PeriodicSchedule, ARateWhosePeriodIsAWholeNumberOfNanosecondsRunsOnThatPeriod) {
  for (const double rate : {1000.0, 40.0, 200.0, 1.0}) {
    const auto period = static_cast<TimeNs>(1e9 / rate);
    const PeriodicSchedule exact{.start_ns = 7, .rate_hz = rate, .period_ns = period};
    const PeriodicSchedule by_rate{.start_ns = 7, .rate_hz = rate};
    for (const std::uint64_t k : {1ull, 2ull, 999ull, 123'456ull, 5'000'000ull}) {
      EXPECT_EQ(exact.DueTime(k), 7 + static_cast<TimeNs>(k) * period) << rate << " Hz, " << k;
      EXPECT_EQ(exact.DueTime(k), by_rate.DueTime(k)) << rate << " Hz, " << k;
    }
  }
  // A period rounded from a rate without a whole one is not used: the rate keeps it in step.
  const PeriodicSchedule rounded{.start_ns = 0, .rate_hz = 30.0, .period_ns = 33'333'333};
  EXPECT_EQ(rounded.DueTime(30'000), 1'000'000'000'000);
}

TEST(PeriodicSchedule, APeriodInNanosecondsWithoutARate) {
  const PeriodicSchedule schedule{.start_ns = 5, .period_ns = 10};
  EXPECT_EQ(schedule.DueTime(3), 35);
  EXPECT_EQ(schedule.FirstActivationAfter(35), 4u);
  EXPECT_EQ(schedule.FirstActivationAfter(34), 3u);
}

// A component that fell behind goes on with the first activation due strictly after now: one
// due exactly now has come and is skipped too, or it would run late, or twice at one time. The
// estimate from the rate lands on either side of each due time (33 333 333 ns * 30 Hz is just
// below 1), so every activation of a long run is tried at, and just before, its due time.
TEST(PeriodicSchedule, TheNextActivationAfterATimeIsDueStrictlyAfterIt) {
  for (const double rate : {30.0, 7.0, 1000.0, 3.3}) {
    const PeriodicSchedule schedule{.start_ns = 123, .rate_hz = rate};
    for (std::uint64_t k = 1; k <= 20'000; ++k) {
      const TimeNs due = schedule.DueTime(k);
      ASSERT_EQ(schedule.FirstActivationAfter(due), k + 1) << rate << " Hz, activation " << k;
      ASSERT_EQ(schedule.FirstActivationAfter(due - 1), k) << rate << " Hz, activation " << k;
    }
  }
  const PeriodicSchedule schedule{.start_ns = 123, .rate_hz = 30.0};
  EXPECT_EQ(schedule.FirstActivationAfter(0), 1u);  // before the start
}

}  // namespace
}  // namespace plexus::internal
