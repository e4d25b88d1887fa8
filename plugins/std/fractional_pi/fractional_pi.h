// File: std/fractional_pi/fractional_pi.h
//
// std/FractionalPi: the fractional-order PI controller C(s) = kp + ki s^-lambda (0 < lambda < 2)
// with output limits, anti-windup, a bumpless start and an optional feedforward, discretised by
// Grünwald-Letnikov over a memory of past samples or by Oustaloup's recursive filter; the law is
// FractionalPiLaw (fractional_pi_law.h). The ports and limits are std/Pid's. README.md gives the
// equations, the measured choice of the defaults, parameters and failure modes.
#pragma once

#include <cstdint>
#include <optional>

#include "plexus/component.h"
#include "plexus/msg/signals.h"
#include "std/fractional_pi/fractional_pi_law.h"

namespace plexus::std_blocks {

class FractionalPi final : public Component {
 public:
  static constexpr double kDefaultRateHz = 100.0;

  FractionalPi();

  Status CheckParameters() const override;
  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;

 private:
  // The one reading of the parameters, for CheckParameters() and Configure().
  Status ReadOptions(FractionalPiLaw::Options& options) const;

  const double& kp_;
  const double& ki_;
  const double& lambda_;
  const FractionalPiLaw::Discretisation& discretisation_;
  const std::int64_t& memory_;
  const double& oustaloup_low_frequency_;
  const double& oustaloup_high_frequency_;
  const std::int64_t& oustaloup_order_;
  const double& output_min_;
  const double& output_max_;
  const PidLaw::AntiWindup& anti_windup_;
  const double& back_calculation_gain_;
  const bool& bumpless_start_;
  Input<msg::Scalar>& reference_;
  Input<msg::Scalar>& measurement_;
  Input<msg::Scalar>& feedforward_;
  Output<msg::Scalar>& command_;

  std::optional<FractionalPiLaw> law_;
  // The nominal period the law is discretised at; 0 until the first step that runs it.
  TimeNs period_ns_ = 0;
};

}  // namespace plexus::std_blocks
