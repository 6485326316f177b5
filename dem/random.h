#pragma once
// A seeded generator whose stream is fixed by the standard (mt19937_64) and samplers written
// here: std::normal_distribution differs between standard libraries, ours does not, so a seed
// gives the same bag everywhere.
#include <cmath>
#include <cstdint>
#include <random>

namespace softimpact::dem {

class Random {
public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  // Standard normal by Box-Muller (both variates used in turn).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1;
    do
      u1 = uniform();
    while (u1 <= 0.0);
    const double u2 = uniform();
    const double rho = std::sqrt(-2.0 * std::log(u1));
    spare_ = rho * std::sin(2.0 * M_PI * u2);
    has_spare_ = true;
    return rho * std::cos(2.0 * M_PI * u2);
  }

private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0;
};

} // namespace softimpact::dem
