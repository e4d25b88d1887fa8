#include "common/serial/reading_queue.h"

#include <gtest/gtest.h>

#include <vector>

namespace plexus::serial {
namespace {

std::vector<int> DrainAll(ReadingQueue<int, 4>& queue) {
  std::vector<int> taken;
  queue.Drain([&](int value) { taken.push_back(value); });
  return taken;
}

TEST(ReadingQueue, HandsOverInOrderAndDropsWhatDoesNotFit) {
  ReadingQueue<int, 4> queue;
  for (int value = 1; value <= 4; ++value) EXPECT_TRUE(queue.Push(value));
  EXPECT_FALSE(queue.Push(5));  // full: the new one is dropped
  EXPECT_EQ(queue.dropped(), 1u);
  EXPECT_EQ(DrainAll(queue), (std::vector<int>{1, 2, 3, 4}));
  EXPECT_TRUE(DrainAll(queue).empty());
}

TEST(ReadingQueue, WrapsRoundItsRingAndResetEmptiesIt) {
  ReadingQueue<int, 4> queue;
  for (int round = 0; round < 3; ++round) {
    EXPECT_TRUE(queue.Push(10 * round));
    EXPECT_TRUE(queue.Push(10 * round + 1));
    EXPECT_TRUE(queue.Push(10 * round + 2));
    EXPECT_EQ(DrainAll(queue), (std::vector<int>{10 * round, 10 * round + 1, 10 * round + 2}));
  }
  EXPECT_TRUE(queue.Push(7));
  EXPECT_FALSE(queue.Push(8) && queue.Push(9) && queue.Push(10) && queue.Push(11));
  queue.Reset();
  EXPECT_EQ(queue.dropped(), 0u);
  EXPECT_TRUE(DrainAll(queue).empty());
}

}  // namespace
}  // namespace plexus::serial
