#pragma once
// The spread of a measure over an ensemble of bags: the mean, the sample standard deviation and
// the standard error of the mean, and how the reports print them. One bag is chaotic, so every
// comparison across bags goes through this.
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace softimpact::coupling {

// Mean and sample standard deviation (n - 1; 0 for a single value).
struct Spread {
  double mean = 0, sd = 0;
  std::size_t n = 0;
  double standard_error() const { return n > 0 ? sd / std::sqrt(static_cast<double>(n)) : 0.0; }
};
Spread spread_of(const std::vector<double>& values);

// "mean ± sd" to four significant digits.
std::string mean_sd(const Spread& s);
// "mean ± standard error" with `digits` decimals.
std::string mean_se(const Spread& s, int digits);

} // namespace softimpact::coupling
