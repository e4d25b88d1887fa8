#include "std/tuning/coordinate_descent.h"

#include <algorithm>
#include <cmath>

#include "plexus/parameters.h"
#include "std/common/random.h"

namespace plexus::std_blocks {

Status CoordinateDescent::Check(const Options& options) {
  if (options.initial.empty()) return Status::Error("no parameter to tune: the initial K is empty");
  if (options.initial_step.size() != options.initial.size()) {
    return Status::Error("the initial step has " + std::to_string(options.initial_step.size()) +
                         " values but K has " + std::to_string(options.initial.size()));
  }
  for (std::size_t i = 0; i < options.initial.size(); ++i) {
    if (!std::isfinite(options.initial[i])) {
      return Status::Error("initial K[" + std::to_string(i) + "] is not finite (" +
                           FormatParameterValue(options.initial[i]) + ")");
    }
    if (!(options.initial_step[i] > 0.0) || !std::isfinite(options.initial_step[i])) {
      return Status::Error("initial step dK[" + std::to_string(i) + "] must be positive (it is " +
                           FormatParameterValue(options.initial_step[i]) + ")");
    }
  }
  if (!(options.stop_threshold >= 0.0)) {
    return Status::Error("the stop threshold must be >= 0 (it is " +
                         FormatParameterValue(options.stop_threshold) + ")");
  }
  if (options.max_iterations < 0) {
    return Status::Error("the iteration limit must be >= 0 (it is " +
                         std::to_string(options.max_iterations) + ")");
  }
  if (!(options.increase > 1.0) || !(options.decrease > 0.0 && options.decrease < 1.0)) {
    return Status::Error("step factors must grow (> 1) and shrink (in (0, 1)); they are " +
                         FormatParameterValue(options.increase) + " and " +
                         FormatParameterValue(options.decrease));
  }
  return Status::Ok();
}

CoordinateDescent::CoordinateDescent(Options options)
    : options_(std::move(options)),
      parameters_(options_.initial),
      best_parameters_(options_.initial),
      step_(options_.initial_step) {
  const std::size_t n = parameters_.size();
  const auto sweeps = static_cast<std::size_t>(options_.max_iterations);
  trace_.resize(1 + 2 * n * sweeps);
  for (Evaluation& evaluation : trace_) {
    evaluation.parameters.resize(n);
    evaluation.step.resize(n);
  }
}

CoordinateDescent::Evaluation& CoordinateDescent::Record(double error) {
  // Copies into a slot sized at construction: assignment of equal sizes does not allocate.
  Evaluation& evaluation = trace_[trace_size_++];
  evaluation.iteration = count_;
  evaluation.coordinate = phase_ == Phase::kInitial ? -1 : static_cast<int>(coordinate_);
  std::copy(parameters_.begin(), parameters_.end(), evaluation.parameters.begin());
  std::copy(step_.begin(), step_.end(), evaluation.step.begin());
  evaluation.error = error;
  evaluation.accepted = false;
  return evaluation;
}

void CoordinateDescent::Randomize(Options& options, const std::vector<double>& low,
                                  const std::vector<double>& high,
                                  const std::vector<double>& max_step, std::uint64_t seed) {
  SeededRandom random(seed);
  options.initial.resize(low.size());
  options.initial_step.resize(low.size());
  for (std::size_t i = 0; i < low.size(); ++i) {
    options.initial[i] = low[i] + (high[i] - low[i]) * random.Uniform();
    options.initial_step[i] = max_step[i] * (1.0 - random.Uniform());  // (0, max_step]
  }
}

void CoordinateDescent::Tell(double error) {
  if (done()) return;
  if (std::isnan(error)) error = Infeasible();
  Evaluation& evaluation = Record(error);
  const std::size_t i = coordinate_;
  switch (phase_) {
    case Phase::kInitial:
      // best_error <- M(K), whatever it is.
      best_error_ = error;
      evaluation.accepted = true;
      evaluation.best_error = best_error_;
      StartSweepOrStop();
      return;
    case Phase::kPlus:
      if (error <= best_error_) {
        Accept(error);
        evaluation.accepted = true;
        NextCoordinate();
      } else {
        parameters_[i] -= 2.0 * step_[i];
        phase_ = Phase::kMinus;
      }
      break;
    case Phase::kMinus:
      if (error <= best_error_) {
        Accept(error);
        evaluation.accepted = true;
      } else {
        // Back to where it was: K[i] itself, not K[i] - dK[i] + dK[i], which rounding can leave a
        // bit off, so that K* is a K that was measured, to the last bit.
        parameters_[i] = best_parameters_[i];
        step_[i] *= options_.decrease;
      }
      NextCoordinate();
      break;
    case Phase::kDone:
      return;
  }
  evaluation.best_error = best_error_;
}

void CoordinateDescent::Accept(double error) {
  step_[coordinate_] *= options_.increase;
  best_error_ = error;
  std::copy(parameters_.begin(), parameters_.end(), best_parameters_.begin());
}

void CoordinateDescent::NextCoordinate() {
  ++coordinate_;
  if (coordinate_ < parameters_.size()) {
    parameters_[coordinate_] += step_[coordinate_];
    phase_ = Phase::kPlus;
    return;
  }
  ++count_;
  StartSweepOrStop();
}

void CoordinateDescent::StartSweepOrStop() {
  double step_norm = 0.0;
  for (double step : step_) step_norm += std::abs(step);
  if (!(step_norm >= options_.stop_threshold)) {
    stop_reason_ = "step below threshold";
  } else if (count_ >= options_.max_iterations) {
    stop_reason_ = "iteration limit";
  }
  if (*stop_reason_ != '\0') {
    phase_ = Phase::kDone;
    std::copy(parameters_.begin(), parameters_.end(), best_parameters_.begin());
    return;
  }
  coordinate_ = 0;
  parameters_[0] += step_[0];
  phase_ = Phase::kPlus;
}

}  // namespace plexus::std_blocks
