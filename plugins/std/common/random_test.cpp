#include "std/common/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace plexus::std_blocks {
namespace {

TEST(SeededRandom, SameSeedSameNumbersOtherSeedOthers) {
  SeededRandom a(7), b(7), c(8);
  for (int i = 0; i < 100; ++i) {
    const double x = a.Normal();
    EXPECT_EQ(x, b.Normal());
    EXPECT_NE(x, c.Normal());
  }
}

TEST(SeededRandom, NumbersAreFixedAcrossStandardLibraries) {
  // mt19937_64's first output from seed 5489 is 14514284786278117030, whatever the library (the
  // standard fixes the sequence); its top 53 bits scaled to [0, 1):
  SeededRandom random(5489);
  EXPECT_EQ(random.Uniform(), 0.7868209548678019);
}

TEST(SeededRandom, UniformAndNormalHaveTheirMoments) {
  SeededRandom random(1);
  constexpr int kCount = 200000;
  double uniform_sum = 0, normal_sum = 0, normal_squares = 0, uniform_min = 1, uniform_max = 0;
  for (int i = 0; i < kCount; ++i) {
    const double u = random.Uniform();
    uniform_sum += u;
    uniform_min = std::min(uniform_min, u);
    uniform_max = std::max(uniform_max, u);
    const double n = random.Normal();
    normal_sum += n;
    normal_squares += n * n;
  }
  EXPECT_GE(uniform_min, 0.0);
  EXPECT_LT(uniform_max, 1.0);
  // Standard errors: 0.29 / sqrt(N) = 6.5e-4 for the uniform mean, 1 / sqrt(N) = 2.2e-3 for the
  // normal's; the bounds are five of them.
  EXPECT_NEAR(uniform_sum / kCount, 0.5, 3.3e-3);
  EXPECT_NEAR(normal_sum / kCount, 0.0, 1.1e-2);
  EXPECT_NEAR(normal_squares / kCount, 1.0, 1.6e-2);
}

}  // namespace
}  // namespace plexus::std_blocks
