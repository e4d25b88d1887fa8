// File: std/rls_identification/recursive_least_squares.h
//
// Recursive least squares for two parameters, y = phi^T theta, with exponential forgetting and
// a bound on the covariance's trace (README.md derives each line; Åström and Wittenmark,
// "Adaptive Control", 2nd ed., 1995, sec. 2.2 and 11.2):
//
//   e   = y - phi^T theta                         prediction error
//   K   = P phi / (lambda + phi^T P phi)          gain
//   theta <- theta + K e
//   P'  = P - K phi^T P
//   P   <- P' / lambda_n,  lambda_n = min(1, max(lambda, trace(P') / max_trace))
//
// Without excitation phi^T P phi is 0, P' = P and plain forgetting would grow P by 1/lambda at
// every step (covariance wind-up: the next excitation then throws theta about). lambda_n keeps
// trace(P) <= max_trace whenever trace(P') is: forgetting is suspended, not exceeded.
// Fixed size, no allocation anywhere. Not thread-safe.
//
// Example:
//   plexus::std_blocks::RecursiveLeastSquares rls({.forgetting = 0.99});
//   rls.Reset({0.5, 0.1}, 1000.0);
//   rls.Update({y_previous, u_previous}, y);
//   double a = rls.theta()[0];
#pragma once

#include <array>

namespace plexus::std_blocks {

class RecursiveLeastSquares {
 public:
  using Vector = std::array<double, 2>;
  using Matrix = std::array<std::array<double, 2>, 2>;

  struct Options {
    double forgetting = 1.0;   // lambda, 0 < lambda <= 1
    double max_trace = 1.0e6;  // bound on trace(P), > 0
  };

  explicit RecursiveLeastSquares(const Options& options) : options_(options) {}

  // theta = theta0, P = initial_covariance * I.
  void Reset(const Vector& theta0, double initial_covariance);
  // One observation y of phi^T theta.
  void Update(const Vector& phi, double y);

  const Vector& theta() const { return theta_; }
  const Matrix& covariance() const { return covariance_; }
  double trace() const { return covariance_[0][0] + covariance_[1][1]; }

 private:
  Options options_;
  Vector theta_{};
  Matrix covariance_{};
};

}  // namespace plexus::std_blocks
