#include "coupling/relative_error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace softimpact::coupling {

double relative_difference(double a, double b) {
  // NaN fails every comparison, so a statement that reads it does not hold.
  const double scale = std::max(std::abs(a), std::abs(b));
  return scale > 0 ? std::abs(a - b) / scale : std::numeric_limits<double>::quiet_NaN();
}

double relative_l2(const std::vector<double>& f, const std::vector<double>& ref, std::size_t upto) {
  double num = 0, den = 0;
  const std::size_t n = upto ? upto : std::max(f.size(), ref.size());
  for (std::size_t k = 0; k < n; ++k) {
    const double a = k < f.size() ? f[k] : 0.0, b = k < ref.size() ? ref[k] : 0.0;
    num += (a - b) * (a - b);
    den += b * b;
  }
  return std::sqrt(num / den);
}

} // namespace softimpact::coupling
