#include "orientation/estimator_component/stamp_matcher.h"

#include <gtest/gtest.h>

#include <cstdint>

#include "plexus/msg/orientation.h"
#include "plexus/testing/allocation_counter.h"

namespace plexus::orientation {
namespace {

msg::ImuSample At(std::uint64_t stamp_ns, double rate = 0.0) {
  msg::ImuSample sample;
  sample.header().stamp_ns(stamp_ns);
  sample.angular_velocity().x(rate);
  return sample;
}

using Matcher = StampMatcher<msg::ImuSample, 3, 4>;
using Present = std::array<bool, 3>;
constexpr Present kAll = {true, true, true};

TEST(StampMatcher, PairsSamplesOfOneStampInWhateverOrderTheyCome) {
  Matcher matcher;
  std::array<msg::ImuSample, 3> matched;
  Present present;
  matcher.Push(2, At(10, 2.0));
  EXPECT_FALSE(matcher.Pop(matched, present));
  matcher.Push(0, At(10, 0.5));
  matcher.Push(2, At(20, 2.5));
  EXPECT_FALSE(matcher.Pop(matched, present));  // input 1 may still come
  matcher.Push(1, At(10, 1.0));
  ASSERT_TRUE(matcher.Pop(matched, present));
  EXPECT_EQ(present, kAll);
  EXPECT_EQ(matched[0].angular_velocity().x(), 0.5);
  EXPECT_EQ(matched[1].angular_velocity().x(), 1.0);
  EXPECT_EQ(matched[2].angular_velocity().x(), 2.0);
  EXPECT_FALSE(matcher.Pop(matched, present));  // 20 waits for inputs 0 and 1
  matcher.Push(0, At(20));
  matcher.Push(1, At(20));
  ASSERT_TRUE(matcher.Pop(matched, present));
  EXPECT_EQ(matched[2].angular_velocity().x(), 2.5);
  EXPECT_EQ(matcher.dropped(), 0u);
  EXPECT_EQ(matcher.missing(), 0u);
}

TEST(StampMatcher, AnInputWithoutASampleByInputZerosNextIsMissing) {
  Matcher matcher;
  std::array<msg::ImuSample, 3> matched;
  Present present;
  matcher.Push(0, At(10));
  matcher.Push(2, At(10));
  matcher.Push(1, At(5));  // older than the instant: never pairs
  EXPECT_FALSE(matcher.Pop(matched, present));
  matcher.Push(0, At(20));
  ASSERT_TRUE(matcher.Pop(matched, present));
  EXPECT_EQ(present, (Present{true, false, true}));
  EXPECT_EQ(matched[0].header().stamp_ns(), 10u);
  EXPECT_EQ(matcher.missing(), 1u);
  EXPECT_EQ(matcher.dropped(), 1u);
  EXPECT_FALSE(matcher.Pop(matched, present));  // 20 may still be completed
  matcher.Push(1, At(20));
  matcher.Push(2, At(20));
  ASSERT_TRUE(matcher.Pop(matched, present));
  EXPECT_EQ(present, kAll);
}

TEST(StampMatcher, AFullHistoryDropsItsOldest) {
  Matcher matcher;
  std::array<msg::ImuSample, 3> matched;
  Present present;
  for (std::uint64_t k = 1; k <= 5; ++k) matcher.Push(1, At(10 * k));  // 10 pushed out
  EXPECT_EQ(matcher.dropped(), 1u);
  matcher.Push(0, At(20));
  matcher.Push(2, At(20));
  ASSERT_TRUE(matcher.Pop(matched, present));
  EXPECT_EQ(present, kAll);
  matcher.Clear();
  EXPECT_EQ(matcher.dropped(), 0u);
  matcher.Push(1, At(10));
  EXPECT_FALSE(matcher.Pop(matched, present));  // cleared: input 0 holds nothing
}

TEST(StampMatcher, StampsWithinTheToleranceAreOneInstant) {
  // A hub that reads its sensors 1 ms apart, every 10 ms; a tolerance of 5 ms.
  Matcher matcher;
  matcher.SetWindow(5, 0);
  std::array<msg::ImuSample, 3> matched;
  Present present;
  for (std::uint64_t frame = 0; frame < 2; ++frame) {
    for (std::size_t input = 0; input < 3; ++input) matcher.Push(input, At(10 * frame + input));
  }
  ASSERT_TRUE(matcher.Pop(matched, present));
  EXPECT_EQ(matched[0].header().stamp_ns(), 0u);
  EXPECT_EQ(matched[2].header().stamp_ns(), 2u);
  ASSERT_TRUE(matcher.Pop(matched, present));
  EXPECT_EQ(matched[1].header().stamp_ns(), 11u);
  EXPECT_EQ(matcher.dropped(), 0u);
  // 6 from input 0's stamp is another instant.
  matcher.Push(0, At(30));
  matcher.Push(1, At(36));
  matcher.Push(2, At(30));
  EXPECT_FALSE(matcher.Pop(matched, present));
}

TEST(StampMatcher, AFrameSpanningMostOfThePeriodPairsByFrameEvenWithoutItsPalm) {
  // hand_hub_sim's timing scaled down: the palm (input 0) read first, the others 4 and 8 after it,
  // every 10; the span, 8, is more than half the period, so no tolerance about the palm's stamp
  // alone separates the frames (the previous frame's last read is 2 before this palm). The window
  // about the frame's middle, palm + 4, with half the period either side does.
  Matcher matcher;
  matcher.SetWindow(5, 8);
  std::array<msg::ImuSample, 3> matched;
  Present present;
  const auto frame = [&](std::uint64_t palm, bool with_palm) {
    if (with_palm) matcher.Push(0, At(palm));
    matcher.Push(1, At(palm + 4));
    matcher.Push(2, At(palm + 8));
  };
  frame(100, true);
  ASSERT_TRUE(matcher.Pop(matched, present));
  EXPECT_EQ(matched[2].header().stamp_ns(), 108u);
  frame(110, false);  // its palm sample lost: its phalanges pair with no later palm
  frame(120, true);
  ASSERT_TRUE(matcher.Pop(matched, present));
  EXPECT_EQ(present, kAll);
  EXPECT_EQ(matched[1].header().stamp_ns(), 124u);
  EXPECT_EQ(matched[2].header().stamp_ns(), 128u);
  EXPECT_EQ(matcher.dropped(), 2u);  // frame 110's two
  EXPECT_FALSE(matcher.Pop(matched, present));
  // A symmetric tolerance wide enough for the span (9 about the palm) pairs frame 110's last
  // read, 2 before palm 120, with it: one frame off.
  Matcher symmetric;
  symmetric.SetWindow(9, 0);
  symmetric.Push(1, At(114));
  symmetric.Push(2, At(118));
  symmetric.Push(0, At(120));
  symmetric.Push(1, At(124));
  symmetric.Push(2, At(128));
  ASSERT_TRUE(symmetric.Pop(matched, present));
  EXPECT_EQ(matched[2].header().stamp_ns(), 118u);
}

TEST(StampMatcher, AllocatesNothing) {
  Matcher matcher;
  std::array<msg::ImuSample, 3> matched;
  Present present;
  const plexus::testing::AllocationScope scope;
  for (std::uint64_t k = 1; k <= 100; ++k) {
    for (std::size_t input = 0; input < 3; ++input) matcher.Push(input, At(k));
    ASSERT_TRUE(matcher.Pop(matched, present));
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace plexus::orientation
