#include "neck/simulated_neck/simulated_neck.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "plexus/testing/component_harness.h"
#include "std/common/test_util.h"

namespace plexus::neck {
namespace {

using plexus::msg::ImuSample;
using plexus::msg::Scalar;
using plexus::std_blocks::test::Sample;
using plexus::testing::ComponentHarness;
using ::testing::HasSubstr;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kRate = 1000.0;
constexpr TimeNs kPeriod = 1'000'000;
// The motor position loops (an FOPI at crossover 12 rad/s on eq. 4), taken as the first-order lag
// of their closed loop for this test; the graph-level tests run the drives themselves.
constexpr double kMotorLag = 1.0 / 12.0;

using Parameters = std::vector<std::pair<std::string, std::string>>;

// The neck stepped at 1 kHz behind ideal motors: the target bend through the inverse kinematics
// and a first-order lag per motor.
class Chain {
 public:
  explicit Chain(double payload_g, const Parameters& parameters = {}) {
    EXPECT_TRUE(neck_.Set("payload", std::to_string(payload_g)).ok());
    for (const auto& [name, value] : parameters) EXPECT_TRUE(neck_.Set(name, value).ok()) << name;
    EXPECT_TRUE(neck_.Start({.simulated = true, .seed = 1}).ok());
  }
  // Steps for `seconds` with the target (deg); returns the inclination after each step.
  std::vector<double> Run(double inclination, double orientation, double seconds) {
    const CableTriple target = MotorAnglesOf(
        SpineGeometry{},
        CableLengths(SpineGeometry{}, Bend::FromAngles(inclination * kDeg, orientation * kDeg)));
    const double decay = std::exp(-1.0 / (kRate * kMotorLag));
    std::vector<double> response;
    const int steps = static_cast<int>(std::lround(seconds * kRate));
    for (int k = 0; k < steps; ++k) {
      for (int i = 0; i < 3; ++i) {
        motors_[i] = target[i] + (motors_[i] - target[i]) * decay;
        neck_.Feed("motor" + std::to_string(i + 1), Sample(motors_[i]));
      }
      EXPECT_EQ(neck_.Step(++k_ * kPeriod), StepResult::kOk);
      response.push_back(Inclination());
    }
    return response;
  }
  double Inclination() { return neck_.Latest<Scalar>("inclination").value(); }
  double Orientation() { return neck_.Latest<Scalar>("orientation").value(); }
  ComponentHarness& harness() { return neck_; }

 private:
  ComponentHarness neck_{std::make_unique<SimulatedNeck>()};
  CableTriple motors_{};
  std::int64_t k_ = 0;
};

struct FirstOrder {
  double gain = 0;
  double time_constant = 0;
};

// Least-squares fit of y(t) = k A (1 - exp(-t / tau)) to a step response sampled every 1 ms from
// the step: k in closed form for each tau, tau by golden-section search on the squared error.
FirstOrder FitStep(const std::vector<double>& response, double amplitude) {
  const auto fit = [&](double tau) {
    double yx = 0, xx = 0, yy = 0;
    for (std::size_t k = 0; k < response.size(); ++k) {
      const double x = amplitude * (1.0 - std::exp(-static_cast<double>(k + 1) / kRate / tau));
      yx += response[k] * x;
      xx += x * x;
      yy += response[k] * response[k];
    }
    const double gain = yx / xx;
    return std::pair{gain, yy - gain * yx};
  };
  double lo = 0.005, hi = 3.0;
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int i = 0; i < 100; ++i) {
    const double a = hi - ratio * (hi - lo), b = lo + ratio * (hi - lo);
    if (fit(a).second < fit(b).second)
      hi = b;
    else
      lo = a;
  }
  const double tau = 0.5 * (lo + hi);
  return {fit(tau).first, tau};
}

FirstOrder StepFit(double payload_g, double inclination, double orientation = 0.0) {
  Chain chain(payload_g);
  return FitStep(chain.Run(inclination, orientation, 4.0), inclination);
}

double StaticGain(double payload_g, double inclination) {
  Chain chain(payload_g);
  return chain.Run(inclination, 30.0, 8.0).back() / inclination;
}

// (a) Sections 6 and 7: low payloads bend less than the kinematics says, high ones more.
TEST(SimulatedNeck, StaticGainIsBelowOneAtLowPayloadAndRisesPastOneWithPayload) {
  double previous = 0;
  for (double payload : {0.0, 200.0, 400.0, 500.0, 600.0, 800.0, 1000.0}) {
    const double gain = StaticGain(payload, 15.0);
    EXPECT_GT(gain, previous) << payload;
    previous = gain;
  }
  EXPECT_LT(StaticGain(0.0, 15.0), 0.6);
  EXPECT_LT(StaticGain(200.0, 15.0), 0.7);
  EXPECT_GT(StaticGain(1000.0, 15.0), 1.02);  // exceeds the target (section 6, Fig. 11)
}

// (b) Eq. 17: kn 0.65, tau 0.156 s at 500 g, from a 10 deg step (the paper identified during a
// 0-10 deg ramp). Tolerance: 0.03 on the gain, 0.02 s on the time constant.
TEST(SimulatedNeck, PlantFromCommandToInclinationIsEq17At500Grams) {
  const FirstOrder fit = StepFit(500.0, 10.0);
  std::printf("500 g, 10 deg step: kn %.3f, tau %.3f s\n", fit.gain, fit.time_constant);
  EXPECT_NEAR(fit.gain, 0.65, 0.03);
  EXPECT_NEAR(fit.time_constant, 0.156, 0.02);
}

// (c) Fig. 14 and section 7: the time constant grows with the inclination, and payload changes
// both. Prints the table README.md shows.
TEST(SimulatedNeck, GainAndTimeConstantVaryWithPayloadAndInclination) {
  const std::vector<double> payloads = {0, 200, 400, 500, 600, 800, 1000};
  const std::vector<double> inclinations = {5, 10, 15, 20, 25};
  std::printf("| payload (g) |");
  for (double inclination : inclinations) std::printf(" %g deg: kn, tau (s) |", inclination);
  std::printf("\n");
  std::vector<std::vector<FirstOrder>> table;
  for (double payload : payloads) {
    std::printf("| %g |", payload);
    table.emplace_back();
    for (double inclination : inclinations) {
      table.back().push_back(StepFit(payload, inclination));
      std::printf(" %.2f, %.3f |", table.back().back().gain, table.back().back().time_constant);
    }
    std::printf("\n");
  }
  for (std::size_t p = 0; p < payloads.size(); ++p) {
    for (std::size_t i = 1; i < inclinations.size(); ++i) {
      EXPECT_GT(table[p][i].time_constant, table[p][i - 1].time_constant)
          << payloads[p] << " g, " << inclinations[i] << " deg";
    }
  }
  for (std::size_t i = 0; i < inclinations.size(); ++i) {
    for (std::size_t p = 1; p < payloads.size(); ++p) {
      EXPECT_GT(table[p][i].gain, table[p - 1][i].gain)
          << payloads[p] << " g, " << inclinations[i] << " deg";
      EXPECT_GT(table[p][i].time_constant, table[p - 1][i].time_constant)
          << payloads[p] << " g, " << inclinations[i] << " deg";
    }
  }
}

// (d) Section 7.1: orientation is accurate enough in open loop.
TEST(SimulatedNeck, OrientationFollowsTheKinematicsInOpenLoop) {
  for (double payload : {0.0, 500.0, 1000.0}) {
    Chain chain(payload);
    for (double orientation : {0.0, 45.0, 90.0, 200.0, 300.0}) {
      chain.Run(15.0, orientation, 3.0);
      EXPECT_NEAR(std::remainder(chain.Orientation() - orientation, 360.0), 0.0, 0.1)
          << payload << " g, " << orientation << " deg";
    }
  }
}

TEST(SimulatedNeck, ImuAtRestSeesGravityTheFieldAndTheBias) {
  Chain chain(500.0, {{"gyro_noise_density", "0"},
                      {"accel_noise_density", "0"},
                      {"magnetometer_noise", "0"},
                      {"hard_iron", "0, 0, 0"}});
  chain.Run(20.0, 90.0, 6.0);  // settled, bent toward +y
  const ImuSample& imu = chain.harness().Latest<ImuSample>("imu");
  const double alpha = chain.Inclination() * kDeg;
  // Bent by alpha about -x (orientation 90): the up direction in the platform frame.
  EXPECT_NEAR(imu.specific_force().x(), 0.0, 1e-6);
  EXPECT_NEAR(imu.specific_force().y(), -9.80665 * std::sin(alpha), 1e-4);  // +y tipped down
  EXPECT_NEAR(imu.specific_force().z(), 9.80665 * std::cos(alpha), 1e-4);
  EXPECT_NEAR(imu.angular_velocity().x(), 0.3 * kDeg, 1e-6);
  EXPECT_NEAR(imu.angular_velocity().y(), -0.2 * kDeg, 1e-6);
  EXPECT_NEAR(imu.angular_velocity().z(), 0.1 * kDeg, 1e-6);
  // Earth's field turned into the platform frame: its norm is kept.
  const double norm =
      std::hypot(imu.magnetic_field().x(), imu.magnetic_field().y(), imu.magnetic_field().z());
  EXPECT_NEAR(norm, std::hypot(0.28, 25.5, 36.5), 1e-9);
  EXPECT_EQ(imu.calibration().system(), 255);
}

TEST(SimulatedNeck, GyroscopeSeesTheBendRateWhileMoving) {
  Chain chain(500.0, {{"gyro_noise_density", "0"}, {"gyro_bias", "0, 0, 0"}, {"imu_rate", "1000"}});
  // Bending toward +x (orientation 0) turns the platform about +y at the inclination's rate.
  const double before = chain.Run(10.0, 0.0, 0.148).back();
  chain.Run(10.0, 0.0, 0.001);
  const ImuSample imu = chain.harness().Latest<ImuSample>("imu");
  const double after = chain.Run(10.0, 0.0, 0.001).back();
  const double rate = (after - before) / 0.002 * kDeg;
  EXPECT_GT(rate, 0.1);
  EXPECT_NEAR(imu.angular_velocity().y(), rate, 0.02 * rate);
  EXPECT_NEAR(imu.angular_velocity().x(), 0.0, 1e-9);
}

TEST(SimulatedNeck, ImuNoiseHasTheDatasheetSpreadAndTheSeedReproducesIt) {
  const auto gyro_x = [](std::uint64_t seed) {
    ComponentHarness neck(std::make_unique<SimulatedNeck>());
    EXPECT_TRUE(neck.Set("gyro_bias", "0, 0, 0").ok());
    EXPECT_TRUE(neck.Set("imu_rate", "1000").ok());
    EXPECT_TRUE(neck.Start({.simulated = true, .seed = seed}).ok());
    std::vector<double> values;
    for (int k = 0; k < 20000; ++k) {
      neck.Step(k * kPeriod);
      values.push_back(neck.Latest<ImuSample>("imu").angular_velocity().x());
    }
    return values;
  };
  const std::vector<double> a = gyro_x(7);
  EXPECT_EQ(a, gyro_x(7));
  EXPECT_NE(a, gyro_x(8));
  double squares = 0;
  for (double value : a) squares += value * value;
  // 0.01 deg/s/sqrt(Hz) over 41 Hz.
  EXPECT_NEAR(std::sqrt(squares / a.size()), 0.01 * kDeg * std::sqrt(41.0),
              0.03 * 0.01 * kDeg * 6.4);
}

TEST(SimulatedNeck, ImuComesAtItsRateAndTheMagnetometerAtItsOwn) {
  ComponentHarness neck(std::make_unique<SimulatedNeck>());
  ASSERT_TRUE(neck.Start({.simulated = true}).ok());
  int fresh_fields = 0;
  for (int k = 0; k < 1000; ++k) {
    neck.Step(k * kPeriod);
    if (neck.Written("imu") > 0 && neck.Latest<ImuSample>("imu").magnetic_field_new() &&
        neck.Latest<ImuSample>("imu").header().stamp_ns() ==
            static_cast<std::uint64_t>(k * kPeriod)) {
      ++fresh_fields;
    }
  }
  EXPECT_EQ(neck.Written("imu"), 200u);  // 200 Hz over 1 s
  EXPECT_EQ(fresh_fields, 100);          // 100 Hz
}

TEST(SimulatedNeck, TheImuFallsSilentForTheTimeAskedAndTheRestGoesOn) {
  ComponentHarness neck(std::make_unique<SimulatedNeck>());
  ASSERT_TRUE(neck.Set("imu_silent_at", "0.3").ok());
  ASSERT_TRUE(neck.Set("imu_silent_for", "0.2").ok());
  ASSERT_TRUE(neck.Start({.simulated = true}).ok());
  std::uint64_t before = 0;
  std::uint64_t during = 0;
  for (int k = 0; k < 1000; ++k) {
    neck.Step(k * kPeriod);
    if (k == 299) before = neck.Written("imu");
    if (k == 499) during = neck.Written("imu") - before;
  }
  EXPECT_EQ(before, 60u);                // 200 Hz over [0, 0.3) s
  EXPECT_EQ(during, 0u);                 // silent over [0.3, 0.5) s
  EXPECT_EQ(neck.Written("imu"), 160u);  // and back for the last 0.5 s
  EXPECT_EQ(neck.Written("inclination"), 1000u);
}

TEST(SimulatedNeck, RefusesASpringThatTheHeaviestPayloadWouldClose) {
  ComponentHarness neck(std::make_unique<SimulatedNeck>());
  ASSERT_TRUE(neck.Set("spine_length", "0.04").ok());
  EXPECT_THAT(neck.Configure().message(),
              HasSubstr("spine_length (0.04 m) is too short for this spring"));
  ComponentHarness wire(std::make_unique<SimulatedNeck>());
  ASSERT_TRUE(wire.Set("wire_diameter", "0.01").ok());
  ASSERT_TRUE(wire.Set("coil_diameter", "0.005").ok());
  EXPECT_THAT(wire.Configure().message(),
              HasSubstr("wire_diameter (0.01) must be less than coil_diameter (0.005)"));
  EXPECT_THAT(neck.Set("payload", "1500").message(), HasSubstr("payload"));
}

TEST(SimulatedNeck, FaultsOnANonFiniteMotorAngle) {
  ComponentHarness neck(std::make_unique<SimulatedNeck>());
  ASSERT_TRUE(neck.Start({.simulated = true}).ok());
  neck.Feed("motor2", Sample(std::nan("")));
  EXPECT_EQ(neck.Step(0), StepResult::kError);
}

TEST(SimulatedNeck, StepsAllocateNothing) {
  ComponentHarness neck(std::make_unique<SimulatedNeck>());
  ASSERT_TRUE(neck.Start({.simulated = true}).ok());
  neck.Step(0);
  const std::uint64_t allocations =
      std_blocks::test::AllocationsInSteps(neck, 5000, kPeriod, kPeriod, [&](int k) {
        neck.Feed("motor1", Sample(40.0 * std::sin(0.003 * k)));
        neck.Feed("motor2", Sample(-20.0 * std::sin(0.003 * k)));
        neck.Feed("motor3", Sample(-20.0 * std::sin(0.003 * k)));
      });
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace plexus::neck
