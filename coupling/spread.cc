#include "coupling/spread.h"

#include <iomanip>
#include <sstream>

namespace softimpact::coupling {

Spread spread_of(const std::vector<double>& values) {
  Spread s;
  s.n = values.size();
  if (s.n == 0)
    return s;
  for (double v : values)
    s.mean += v;
  s.mean /= static_cast<double>(s.n);
  if (s.n > 1) {
    double sum2 = 0;
    for (double v : values)
      sum2 += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(sum2 / static_cast<double>(s.n - 1));
  }
  return s;
}

std::string mean_sd(const Spread& s) {
  std::ostringstream o;
  o << std::setprecision(4) << s.mean << " ± " << s.sd;
  return o.str();
}

std::string mean_se(const Spread& s, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << s.mean << " ± " << s.standard_error();
  return o.str();
}

} // namespace softimpact::coupling
