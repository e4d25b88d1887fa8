#include "std/fractional_pi/loop_analysis.h"

#include <cmath>
#include <numbers>

namespace plexus::std_blocks {
namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

double LogMagnitude(const FractionalPiGains& gains, const Plant& plant, double w) {
  const std::complex<double> s(0.0, w);
  return std::log(std::abs(FractionalPiResponse(gains, s) * plant.Response(s)));
}

}  // namespace

std::complex<double> FractionalPiResponse(const FractionalPiGains& gains, std::complex<double> s) {
  return gains.kp + gains.ki * std::pow(s, -gains.lambda);
}

Plant Plant::FirstOrder(double gain, double time_constant) {
  return Plant(gain, 1.0 / time_constant, false);
}

Plant Plant::Motor(double pole, double encoder_gain) { return Plant(encoder_gain, pole, true); }

std::complex<double> Plant::Response(std::complex<double> s) const {
  const std::complex<double> lag = gain_ * pole_ / (s + pole_);
  return integrator_ ? lag / s : lag;
}

double Plant::Phase(double w) const {
  return -std::atan(w / pole_) - (integrator_ ? std::numbers::pi / 2.0 : 0.0);
}

double OpenLoopPhaseDeg(const FractionalPiGains& gains, const Plant& plant, double w) {
  // arg C(jw) lies in (-lambda pi/2, 0], inside (-pi, pi): its principal argument is continuous.
  const double controller = std::arg(FractionalPiResponse(gains, {0.0, w}));
  return (controller + plant.Phase(w)) * kDegreesPerRadian;
}

std::optional<LoopMargins> AnalyseLoop(const FractionalPiGains& gains, const Plant& plant) {
  // The first downward crossing of |L| = 1 on a log grid of 20 points per decade, then
  // bisection in log w to double precision.
  double low = 1e-6;
  bool found = false;
  for (double w = low; w < 1e6; w *= std::pow(10.0, 0.05)) {
    const double next = w * std::pow(10.0, 0.05);
    if (LogMagnitude(gains, plant, w) >= 0.0 && LogMagnitude(gains, plant, next) < 0.0) {
      low = w;
      found = true;
      break;
    }
  }
  if (!found) return std::nullopt;
  double high = low * std::pow(10.0, 0.05);
  for (int i = 0; i < 200 && high - low > 1e-15 * high; ++i) {
    const double middle = std::sqrt(low * high);
    (LogMagnitude(gains, plant, middle) >= 0.0 ? low : high) = middle;
  }
  LoopMargins margins;
  margins.crossover = std::sqrt(low * high);
  const double wc = margins.crossover;
  margins.phase_margin_deg = 180.0 + OpenLoopPhaseDeg(gains, plant, wc);
  // Central differences, relative step 1e-4: truncation error ~1e-8 of the slope, rounding
  // ~1e-12 / 1e-4.
  const double step = 1e-4 * wc;
  const double difference =
      OpenLoopPhaseDeg(gains, plant, wc + step) - OpenLoopPhaseDeg(gains, plant, wc - step);
  margins.phase_slope_per_rad_s = difference / (2.0 * step);
  margins.phase_slope_deg_per_decade = margins.phase_slope_per_rad_s * wc * std::log(10.0);
  return margins;
}

double InverseLaplace(const std::function<std::complex<double>(std::complex<double>)>& transform,
                      double t, int terms) {
  // f(t) ~ r/M [ F(r) e^{rt} / 2 + sum_{k=1}^{M-1} Re( e^{t s_k} F(s_k) (1 + i sigma_k) ) ],
  // s_k = r theta_k (cot theta_k + i), theta_k = k pi / M, r = 2M / (5t),
  // sigma_k = theta_k + (theta_k cot theta_k - 1) cot theta_k (Abate and Valkó 2004, eq. 2.7).
  const double m = terms;
  const double r = 2.0 * m / (5.0 * t);
  double sum = 0.5 * std::real(transform({r, 0.0})) * std::exp(r * t);
  for (int k = 1; k < terms; ++k) {
    const double theta = k * std::numbers::pi / m;
    const double cot = std::cos(theta) / std::sin(theta);
    const std::complex<double> s(r * theta * cot, r * theta);
    const double sigma = theta + (theta * cot - 1.0) * cot;
    sum += std::real(std::exp(t * s) * transform(s) * std::complex<double>(1.0, sigma));
  }
  return r / m * sum;
}

double ClosedLoopStepResponse(const FractionalPiGains& gains, const Plant& plant, double t,
                              int terms) {
  return InverseLaplace(
      [&](std::complex<double> s) {
        const std::complex<double> open = FractionalPiResponse(gains, s) * plant.Response(s);
        return open / (1.0 + open) / s;
      },
      t, terms);
}

}  // namespace plexus::std_blocks
