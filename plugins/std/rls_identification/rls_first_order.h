// File: std/rls_identification/rls_first_order.h
//
// std/RlsFirstOrder: on-line identification of a first-order plant tau dy/dt = k u - y from its
// input and output samples at a fixed period Ts (40 Hz by default: Ts = 0.025 s, as the soft
// neck's Fig. 14), by recursive least squares (recursive_least_squares.h) on the exact
// zero-order-hold model y[n] = a y[n-1] + b u[n-1], converted to tau = -Ts / ln a and
// k = b / (1 - a). README.md gives the equations, the choices and the failure modes.
#pragma once

#include "plexus/component.h"
#include "plexus/msg/signals.h"
#include "std/rls_identification/recursive_least_squares.h"

namespace plexus::std_blocks {

class RlsFirstOrder final : public Component {
 public:
  static constexpr double kDefaultRateHz = 40.0;

  RlsFirstOrder();

  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;

 private:
  const double& forgetting_factor_;
  const double& initial_covariance_;
  const double& max_covariance_trace_;
  const double& initial_gain_;
  const double& initial_time_constant_;
  Input<msg::Scalar>& u_;
  Input<msg::Scalar>& y_;
  Output<msg::Scalar>& gain_;
  Output<msg::Scalar>& time_constant_;

  RecursiveLeastSquares rls_{{}};
  // The samples of the previous step: the regressor of this one.
  double previous_u_ = 0.0;
  double previous_y_ = 0.0;
  bool has_previous_ = false;
};

}  // namespace plexus::std_blocks
