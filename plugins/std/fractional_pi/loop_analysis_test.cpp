#include "std/fractional_pi/loop_analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "std/fractional_pi/fractional_pi_law.h"

namespace plexus::std_blocks {
namespace {

TEST(InverseLaplace, RecoversKnownTransforms) {
  for (const double t : {0.1, 1.0, 5.0}) {
    EXPECT_NEAR(InverseLaplace([](std::complex<double> s) { return 1.0 / (s + 1.0); }, t),
                std::exp(-t), 1e-9);
    // s^-(1 + lambda), the step response of s^-lambda: t^lambda / Gamma(1 + lambda).
    EXPECT_NEAR(InverseLaplace([](std::complex<double> s) { return std::pow(s, -1.8); }, t),
                std::pow(t, 0.8) / std::tgamma(1.8), 1e-9 * std::pow(t, 0.8));
  }
}

TEST(LoopAnalysis, PlantsAreTheirTransferFunctions) {
  const std::complex<double> s(0.3, 2.0);
  const std::complex<double> first_order = 0.65 / (0.156 * s + 1.0);
  const std::complex<double> motor = 54.89 / (54.89 + s) * 6.0 / s;
  EXPECT_NEAR(std::abs(Plant::FirstOrder(0.65, 0.156).Response(s) - first_order), 0.0, 1e-14);
  EXPECT_NEAR(std::abs(Plant::Motor(54.89, 6.0).Response(s) - motor), 0.0, 1e-14);
  // The motor's phase keeps going below -180 deg instead of wrapping.
  EXPECT_NEAR(Plant::Motor(54.89, 6.0).Phase(1e6) * 180.0 / M_PI, -180.0, 0.01);
}

// The designs of the soft-neck paper and their specifications. Tolerances: 1 % of the
// crossover, 0.2 deg of phase margin, and a phase that changes by less than 1 deg over the
// decade around the crossover; each design is measured well inside them (README.md's table).
struct Design {
  const char* name;
  FractionalPiGains gains;
  Plant plant;
  double crossover;
  double phase_margin_deg;
};

TEST(LoopAnalysis, ThePapersDesignsMeetTheirSpecifications) {
  const Plant motor = Plant::Motor(54.89, 6.0);
  const Plant neck = Plant::FirstOrder(0.65, 0.156);
  for (const Design& design :
       {Design{"motor, eq. 5", {1.7595866, 4.7817906, 0.8}, motor, 12.0, 60.0},
        Design{"motor, text", {1.7807044, 4.8890371, 0.81}, motor, 12.0, 60.0},
        Design{"imu, eq. 18", {0.2702503, 1.4920678, 0.9}, neck, 1.0, 100.0}}) {
    SCOPED_TRACE(design.name);
    const std::optional<LoopMargins> margins = AnalyseLoop(design.gains, design.plant);
    ASSERT_TRUE(margins.has_value());
    EXPECT_NEAR(margins->crossover, design.crossover, 0.01 * design.crossover);
    EXPECT_NEAR(margins->phase_margin_deg, design.phase_margin_deg, 0.2);
    EXPECT_LT(std::abs(margins->phase_slope_deg_per_decade), 1.0);
  }
}

TEST(LoopAnalysis, AnIntegerPiMeetingTheSameCrossoverAndMarginHasNoFlatPhase) {
  // The flatness test can fail: with two gains an integer-order PI meets two of the three
  // specifications (kp 2, ki 8: 12.3 rad/s, 59.4 deg), and its phase then changes by about
  // 10 deg per decade at the crossover. The third parameter, lambda, is what buys the flat phase.
  const std::optional<LoopMargins> margins =
      AnalyseLoop({.kp = 2.0, .ki = 8.0, .lambda = 1.0}, Plant::Motor(54.89, 6.0));
  ASSERT_TRUE(margins.has_value());
  EXPECT_NEAR(margins->crossover, 12.0, 0.5);
  EXPECT_NEAR(margins->phase_margin_deg, 60.0, 1.0);
  EXPECT_GT(std::abs(margins->phase_slope_deg_per_decade), 5.0);
}

TEST(LoopAnalysis, NoCrossoverIsNoMargins) {
  EXPECT_FALSE(
      AnalyseLoop({.kp = 1e-9, .ki = 0.0, .lambda = 1.0}, Plant::FirstOrder(1.0, 1.0)).has_value());
}

TEST(LoopAnalysis, ExactStepResponseIsTheLimitOfTheSampledLoop) {
  // The IMU loop simulated with the untruncated Grünwald-Letnikov law at 1 ms converges on
  // the Talbot inversion; at 0.1 ms the difference has shrunk in proportion.
  const FractionalPiGains gains{0.2702503, 1.4920678, 0.9};
  const Plant plant = Plant::FirstOrder(0.65, 0.156);
  auto max_difference = [&](double h) {
    const int steps = static_cast<int>(std::lround(2.0 / h));
    FractionalPiLaw law({.kp = gains.kp,
                         .ki = gains.ki,
                         .lambda = gains.lambda,
                         .memory = static_cast<std::size_t>(steps + 1),
                         .bumpless_start = false});
    law.SetPeriod(h);
    const double decay = std::exp(-h / 0.156);
    double y = 0.0;
    double difference = 0.0;
    for (int n = 0; n < steps; ++n) {
      const double u = law.Step(1.0, y, h);
      y = 0.65 * u + (y - 0.65 * u) * decay;
      if ((n + 1) % static_cast<int>(std::lround(0.1 / h)) == 0) {
        difference =
            std::max(difference, std::abs(y - ClosedLoopStepResponse(gains, plant, (n + 1) * h)));
      }
    }
    return difference;
  };
  const double coarse = max_difference(1e-3);
  const double fine = max_difference(1e-4);
  EXPECT_LT(coarse, 2e-3);
  EXPECT_LT(fine, 0.2 * coarse);
}

}  // namespace
}  // namespace plexus::std_blocks
