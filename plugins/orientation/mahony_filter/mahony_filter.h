// File: orientation/mahony_filter/mahony_filter.h
//
// orientation/Mahony: Mahony's explicit complementary filter (complementary/mahony.h) on the
// estimators' component shape (estimator_component.h), 6D or 9D, with BROAD's best common gains
// as the defaults, or SparkFun's variant of it with that library's gains (the soft-neck paper's).
// README.md ("Components") lists its parameters.
#pragma once

#include <memory>

#include "orientation/complementary/mahony.h"
#include "orientation/estimator_component/estimator_component.h"

namespace plexus::orientation {

class MahonyComponent final : public EstimatorComponent {
 public:
  MahonyComponent() : EstimatorComponent({}) {}

  Status CheckParameters() const override;

 private:
  // BROAD's best common gains; a SparkFun variant, which would not use kp and ki, refuses any
  // other value.
  static constexpr double kDefaultKp = 0.74;
  static constexpr double kDefaultKi = 0.0012;

  Result<std::unique_ptr<OrientationEstimator>> MakeEstimator(const ConfigureContext&) override;

  const double& kp_ = DeclareReal(
      "kp", {.default_value = kDefaultKp,
             .min = 0.0,
             .unit = "rad/s",
             .doc = "proportional gain per unit of direction error (variant standard); 0.74 is "
                    "BROAD's best common value"});
  const double& ki_ = DeclareReal(
      "ki", {.default_value = kDefaultKi,
             .min = 0.0,
             .unit = "rad/s^2",
             .doc = "integral gain per unit of direction error, the gyroscope bias estimate's "
                    "(variant standard); 0.0012 is BROAD's best common value, 0 estimates no "
                    "bias"});
  const bool& use_magnetometer_ = DeclareBool(
      "use_magnetometer",
      {.default_value = true,
       .doc = "9D: the magnetometer sets and corrects the heading; 6D (false): heading 0 at the "
              "start, then the gyroscope's"});
  const MahonyVariant& variant_ = DeclareEnum<MahonyVariant>(
      "variant",
      {.choices = {{"standard", MahonyVariant::kStandard},
                   {"sparkfun", MahonyVariant::kSparkFun},
                   {"sparkfun_zero_gyro", MahonyVariant::kSparkFunZeroGyro}},
       .default_value = MahonyVariant::kStandard,
       .doc = "standard: the published filter with kp and ki; sparkfun: SparkFun's MPU-9250 "
              "library (Kp 10, Ki 0, its integration order); sparkfun_zero_gyro: that with the "
              "gyroscope read as zero, as the soft-neck paper's sketch ran it"});
};

}  // namespace plexus::orientation
