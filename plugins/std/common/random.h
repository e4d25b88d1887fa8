// File: std/common/random.h
//
// Seeded randomness that gives the same numbers with every standard library: std::mt19937_64's
// sequence is fixed by the standard, but uniform_real_distribution's and normal_distribution's
// algorithms are each library's choice, so a seed would not reproduce a run elsewhere.
//
// Example:
//   SeededRandom random(context.seed);
//   double u = random.Uniform();   // [0, 1)
//   double n = random.Normal();    // mean 0, standard deviation 1
//
// Real-time safe: no allocation, no lock.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace plexus::std_blocks {

class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed = 0) : generator_(seed) {}

  // Uniform in [0, 1), from the top 53 bits.
  double Uniform() { return static_cast<double>(generator_() >> 11) * 0x1.0p-53; }

  // Standard normal, by the Box-Muller transform (the second value of each pair is kept).
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double radius = std::sqrt(-2.0 * std::log(1.0 - Uniform()));  // 1 - U: never log(0)
    const double angle = 2.0 * std::numbers::pi * Uniform();
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }

 private:
  std::mt19937_64 generator_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace plexus::std_blocks
