#include "std/rls_identification/recursive_least_squares.h"

#include <algorithm>

namespace plexus::std_blocks {

void RecursiveLeastSquares::Reset(const Vector& theta0, double initial_covariance) {
  theta_ = theta0;
  covariance_ = {{{initial_covariance, 0.0}, {0.0, initial_covariance}}};
}

void RecursiveLeastSquares::Update(const Vector& phi, double y) {
  const Matrix& p = covariance_;
  // P phi; P is kept symmetric, so it is also (phi^T P)^T.
  const Vector p_phi{p[0][0] * phi[0] + p[0][1] * phi[1], p[1][0] * phi[0] + p[1][1] * phi[1]};
  const double denominator = options_.forgetting + phi[0] * p_phi[0] + phi[1] * p_phi[1];
  const Vector gain{p_phi[0] / denominator, p_phi[1] / denominator};
  const double error = y - (phi[0] * theta_[0] + phi[1] * theta_[1]);
  theta_[0] += gain[0] * error;
  theta_[1] += gain[1] * error;
  Matrix updated;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) updated[i][j] = p[i][j] - gain[i] * p_phi[j];
  }
  // Symmetrise: the update's rounding would otherwise let P drift away from symmetric.
  updated[0][1] = updated[1][0] = 0.5 * (updated[0][1] + updated[1][0]);
  const double trace = updated[0][0] + updated[1][1];
  const double lambda = std::min(1.0, std::max(options_.forgetting, trace / options_.max_trace));
  for (auto& row : updated) {
    for (double& value : row) value /= lambda;
  }
  covariance_ = updated;
}

}  // namespace plexus::std_blocks
