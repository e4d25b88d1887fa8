#include "std/fractional_pi/fractional_pi_law.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "std/fractional_pi/loop_analysis.h"

namespace plexus::std_blocks {
namespace {

using Discretisation = FractionalPiLaw::Discretisation;

TEST(FractionalPiLaw, IsTheGrunwaldLetnikovSumOfTheFractionalIntegralWhileTheMemoryLasts) {
  // Splitting ki s^-lambda into (1/s) ki s^(1 - lambda) is exact for the untruncated sums:
  // the running sum of the coefficients of order 1 - lambda are those of order -lambda.
  const double h = 0.025;
  FractionalPiLaw law({.kp = 0.0, .ki = 1.5, .lambda = 0.9, .memory = 50, .bumpless_start = false});
  law.SetPeriod(h);
  GrunwaldLetnikov direct(-0.9, 50);
  direct.SetPeriod(h);
  for (int n = 0; n < 50; ++n) {
    const double error = std::sin(0.3 * n) + 0.5;
    EXPECT_NEAR(law.Step(error, 0.0, h), 1.5 * direct.Step(error), 1e-12) << "n = " << n;
  }
}

TEST(FractionalPiLaw, OrderOneIsPidLawsPi) {
  FractionalPiLaw fractional({.kp = 2.0, .ki = 3.0, .lambda = 1.0, .bumpless_start = false});
  fractional.SetPeriod(0.01);
  PidLaw pid;
  for (int n = 0; n < 100; ++n) {
    const double measurement = 0.01 * n;
    EXPECT_NEAR(fractional.Step(1.0, measurement, 0.01),
                pid.Step(1.0, measurement, 0.01, {.kp = 2.0, .ki = 3.0}), 1e-12);
  }
}

TEST(FractionalPiLaw, BumplessStartBeginsAtTheFeedforward) {
  for (const Discretisation discretisation :
       {Discretisation::kGrunwaldLetnikov, Discretisation::kOustaloup}) {
    FractionalPiLaw law(
        {.kp = 5.0, .ki = 2.0, .lambda = 0.8, .discretisation = discretisation, .memory = 100});
    law.SetPeriod(0.01);
    EXPECT_DOUBLE_EQ(law.Step(3.0, 1.0, 0.01, 0.25), 0.25);  // not 0.25 + 5 * 2
    // From there the integral acts: the command moves, but by a step's worth only.
    const double next = law.Step(3.0, 1.0, 0.01, 0.25);
    EXPECT_GT(next, 0.25);
    EXPECT_LT(next, 0.25 + 0.1);
  }
}

TEST(FractionalPiLaw, ClampingHoldsTheIntegralWhileTheCommandSaturates) {
  FractionalPiLaw law({.kp = 1.0,
                       .ki = 10.0,
                       .lambda = 0.5,
                       .memory = 400,
                       .limits = {.min = -1.0, .max = 1.0},
                       .bumpless_start = false});
  law.SetPeriod(0.01);
  for (int n = 0; n < 100; ++n) law.Step(0.5, 0.0, 0.01);
  const double held = law.terms().integral;
  EXPECT_EQ(law.terms().command, 1.0);
  for (int n = 0; n < 100; ++n) law.Step(0.5, 0.0, 0.01);
  EXPECT_EQ(law.terms().integral, held);
  // Back out at once when the error turns: the integral term falls in the first step.
  law.Step(-0.5, 0.0, 0.01);
  EXPECT_LT(law.terms().integral, held);
}

// The paper's two loops at the paper's rates: the motor loop (eq. 4, 5) at 100 Hz, the IMU
// loop (eq. 17, 18) at Ts = 0.025 s. The plant is integrated exactly over each held command.
struct PaperLoop {
  const char* name;
  FractionalPiGains gains;
  bool motor;
  double gain;  // k (first order) or k_enc (motor)
  double pole;  // 1/tau or a, rad/s
  double period;
  double duration;
};

constexpr PaperLoop kMotorLoop{"motor", {1.7595866, 4.7817906, 0.8}, true, 6.0, 54.89, 0.01, 5.0};
constexpr PaperLoop kImuLoop{"imu", {0.2702503, 1.4920678, 0.9}, false, 0.65, 1 / 0.156, 0.025,
                             30.0};

Plant PlantOf(const PaperLoop& loop) {
  return loop.motor ? Plant::Motor(loop.pole, loop.gain)
                    : Plant::FirstOrder(loop.gain, 1.0 / loop.pole);
}

// y[n] of the sampled loop after a unit reference step, n = 0 .. duration / period.
std::vector<double> SampledStepResponse(const PaperLoop& loop, FractionalPiLaw::Options options) {
  options.kp = loop.gains.kp;
  options.ki = loop.gains.ki;
  options.lambda = loop.gains.lambda;
  options.bumpless_start = false;  // the linear loop that the exact response is of
  FractionalPiLaw law(options);
  law.SetPeriod(loop.period);
  const int steps = static_cast<int>(std::lround(loop.duration / loop.period));
  const double decay = std::exp(-loop.pole * loop.period);
  std::vector<double> y(steps + 1, 0.0);
  double speed = 0.0;  // the motor's
  for (int n = 0; n < steps; ++n) {
    const double u = law.Step(1.0, y[n], loop.period);
    if (loop.motor) {
      y[n + 1] = y[n] + loop.gain * (u * loop.period + (speed - u) * (1 - decay) / loop.pole);
      speed = u + (speed - u) * decay;
    } else {
      y[n + 1] = loop.gain * u + (y[n] - loop.gain * u) * decay;
    }
  }
  return y;
}

std::vector<double> ExactStepResponse(const PaperLoop& loop) {
  const int steps = static_cast<int>(std::lround(loop.duration / loop.period));
  std::vector<double> y(steps + 1, 0.0);
  for (int n = 1; n <= steps; ++n) {
    y[n] = ClosedLoopStepResponse(loop.gains, PlantOf(loop), n * loop.period);
  }
  return y;
}

double MaxDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double difference = 0.0;
  for (std::size_t n = 0; n < a.size(); ++n)
    difference = std::max(difference, std::abs(a[n] - b[n]));
  return difference;
}

TEST(FractionalPiLaw, DefaultMemoryIsAsCloseToTheExactLoopAsSamplingAllows) {
  // The floor: a memory as long as the run, which never truncates. What remains is the
  // sampling (hold and delay) and the first-order error of Grünwald-Letnikov itself.
  for (const PaperLoop& loop : {kMotorLoop, kImuLoop}) {
    SCOPED_TRACE(loop.name);
    const std::vector<double> exact = ExactStepResponse(loop);
    const double floor = MaxDifference(SampledStepResponse(loop, {.memory = exact.size()}), exact);
    const double chosen = MaxDifference(SampledStepResponse(loop, {}), exact);
    const double short_memory = MaxDifference(SampledStepResponse(loop, {.memory = 1}), exact);
    EXPECT_LT(chosen, 1.001 * floor);
    EXPECT_GT(short_memory, 1.5 * floor);         // what a too short memory costs
    EXPECT_LT(floor, loop.motor ? 0.05 : 0.011);  // the README's table
  }
}

TEST(FractionalPiLaw, DefaultMemoryKeepsTheIntegralActionWhereADirectTruncationLosesIt) {
  // The IMU loop, 60 s after a unit step. Truncating s^-lambda itself to L samples leaves a
  // finite DC gain ki h^lambda S_L (S_L the sum of its L coefficients), so the loop settles at
  // the error 1 / (1 + k (kp + ki h^lambda S_L)): derived here, and then simulated.
  const PaperLoop loop{"imu", kImuLoop.gains, false, 0.65, 1 / 0.156, 0.025, 60.0};
  const std::size_t memory = FractionalPiLaw::kDefaultMemory;
  GrunwaldLetnikov direct(-loop.gains.lambda, memory);
  direct.SetPeriod(loop.period);
  double coefficient_sum = 0.0;
  for (const double w : direct.coefficients()) coefficient_sum += w;
  const double dc_gain =
      loop.gains.kp + loop.gains.ki * std::pow(loop.period, loop.gains.lambda) * coefficient_sum;
  const double truncated_error = 1.0 / (1.0 + loop.gain * dc_gain);
  double y = 0.0;
  const double decay = std::exp(-loop.pole * loop.period);
  for (int n = 0; n < 40'000; ++n) {  // 1000 s: settled
    const double error = 1.0 - y;
    const double u = loop.gains.kp * error + loop.gains.ki * direct.Step(error);
    y = loop.gain * u + (y - loop.gain * u) * decay;
  }
  EXPECT_NEAR(1.0 - y, truncated_error, 1e-6);
  EXPECT_GT(truncated_error, 0.1);  // about 11 %: no integral action left
  // The split keeps an ordinary integrator: its error is below even the exact fractional
  // loop's, whose algebraic tail decays like t^-lambda.
  const std::vector<double> split = SampledStepResponse(loop, {.memory = memory});
  const double exact_error = 1.0 - ClosedLoopStepResponse(loop.gains, PlantOf(loop), 60.0);
  EXPECT_GT(exact_error, 1e-3);
  EXPECT_LT(std::abs(1.0 - split.back()), exact_error);
  EXPECT_LT(std::abs(1.0 - split.back()), 1e-4);
}

TEST(FractionalPiLaw, OustaloupDefaultsAreAsCloseToTheExactLoopAsGrunwaldLetnikov) {
  for (const PaperLoop& loop : {kMotorLoop, kImuLoop}) {
    SCOPED_TRACE(loop.name);
    const std::vector<double> exact = ExactStepResponse(loop);
    const double grunwald_letnikov = MaxDifference(SampledStepResponse(loop, {}), exact);
    const double oustaloup = MaxDifference(
        SampledStepResponse(loop, {.discretisation = Discretisation::kOustaloup}), exact);
    EXPECT_LT(oustaloup, 1.05 * grunwald_letnikov);
  }
}

}  // namespace
}  // namespace plexus::std_blocks
