// File: std/tuning/coordinate_descent_tuner.h
//
// std/CoordinateDescentTuner: tunes a PID on the running graph by Algorithm 1 of the PneuNet
// study (coordinate_descent.h), one experiment per evaluation of its metric (5). Each experiment
// rests the plant at a rest reference, then steps the reference through a sequence (the study's
// 15, 45, 75 and 90 degrees), with the candidate gains on the PID's "gains" input, and measures
//   M(K) = 1/n sum_i ( |e_i| + |de_i / dt_i| )
// over the sequence. When the search stops by its rule, the best gains stay on the output, the
// convergence trace is written to a CSV file, and the run ends (StepResult::kFinished). The same
// graph tunes a simulated plant in lockstep time and the rig on the wall clock. README.md gives
// the experiment, the choices and the trace format.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "plexus/component.h"
#include "plexus/msg/control.h"
#include "plexus/msg/signals.h"
#include "std/tuning/coordinate_descent.h"

namespace plexus::std_blocks {

class CoordinateDescentTuner final : public Component {
 public:
  static constexpr double kDefaultRateHz = 100.0;

  CoordinateDescentTuner();

  Status CheckParameters() const override;
  Status Configure(const ConfigureContext& context) override;
  Status Activate() override;
  StepResult Step(const StepContext& context) override;
  void Deactivate() override;

 private:
  // The search's options the parameters and `seed` make (the one reading of the parameters,
  // for CheckParameters() and Configure()).
  Status ReadOptions(std::uint64_t seed, CoordinateDescent::Options& options) const;
  // Where the experiment in progress is.
  struct Experiment {
    TimeNs start_ns = 0;        // start of its rest
    double error_sum = 0.0;     // sum of |e| + |de/dt| over the sequence so far
    std::uint64_t samples = 0;  // n
    std::optional<double> previous_error;
    TimeNs previous_ns = 0;
  };

  // The candidate K as gains (kp, ki, kd; a shorter K leaves the rest at their parameters).
  msg::PidGains GainsOf(const std::vector<double>& k) const;
  bool Feasible(const std::vector<double>& k) const;
  // Tells infeasible candidates +inf until one can be run or the search stops.
  void SkipInfeasible();
  Status WriteTrace() const;

  const std::vector<double>& references_;
  const double& hold_time_;
  const double& rest_reference_;
  const double& rest_time_;
  const std::vector<double>& initial_gains_;
  const std::vector<double>& initial_step_;
  const std::vector<double>& random_low_;
  const std::vector<double>& random_high_;
  const std::vector<double>& random_max_step_;
  const std::vector<double>& min_gains_;
  const double& stop_threshold_;
  const std::int64_t& max_iterations_;
  const std::string& trace_file_;
  const bool& finish_;
  Input<msg::Scalar>& measurement_;
  Output<msg::Scalar>& reference_;
  Output<msg::PidGains>& gains_;
  Output<msg::Scalar>& metric_;
  Output<msg::Scalar>& best_metric_;

  CoordinateDescent::Options options_;
  std::optional<CoordinateDescent> search_;
  Experiment experiment_;
  std::string trace_path_;
  std::uint64_t seed_ = 0;
  bool reported_done_ = false;
};

}  // namespace plexus::std_blocks
