#include "studies/converged_value.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace softimpact::studies {

namespace {

// The ratio of successive changes that an order p gives on three cell sizes.
double change_ratio(double h1, double h2, double h3, double p) {
  return (std::pow(h1, p) - std::pow(h2, p)) / (std::pow(h2, p) - std::pow(h3, p));
}

std::string number(double v) {
  std::ostringstream o;
  o.precision(3);
  o << v;
  return o.str();
}

ConvergedValue finest(const std::vector<MeshValue>& m, const std::string& why) {
  const MeshValue& a = m[m.size() - 2];
  const MeshValue& b = m.back();
  ConvergedValue c;
  c.value = b.mean;
  c.error = std::max(std::fabs(b.mean - a.mean), 2 * a.change_se);
  c.how = "finest mesh (" + why + "); error: the last change or two of its standard errors";
  return c;
}

} // namespace

double observed_order(double h1, double h2, double h3, double ratio, double lo, double hi) {
  // The ratio grows with p for falling h: bisection on it.
  if (!(ratio >= change_ratio(h1, h2, h3, lo) && ratio <= change_ratio(h1, h2, h3, hi)))
    return std::nan("");
  for (int k = 0; k < 200 && hi - lo > 1e-12; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (change_ratio(h1, h2, h3, mid) < ratio)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

ConvergedValue converged_value(const std::vector<MeshValue>& m) {
  if (m.size() < 2)
    throw std::invalid_argument("a converged value needs two meshes at least, got " +
                                std::to_string(m.size()));
  for (std::size_t i = 1; i < m.size(); ++i)
    if (!(m[i].h < m[i - 1].h && m[i].h > 0))
      throw std::invalid_argument("the meshes' cell sizes must fall, coarsest first: " +
                                  number(m[i - 1].h) + " then " + number(m[i].h));
  if (m.size() < 3)
    return finest(m, "two meshes: no order to observe");
  const std::size_t n = m.size();
  const MeshValue &c1 = m[n - 3], &c2 = m[n - 2], &c3 = m[n - 1];
  const double d1 = c1.mean - c2.mean, d2 = c2.mean - c3.mean;
  if (!(std::fabs(d1) > 2 * c1.change_se && std::fabs(d2) > 2 * c2.change_se))
    return finest(m, "a change within two standard errors: the order does not show");
  if (d1 * d2 <= 0)
    return finest(m, "the changes differ in sign: not in the asymptotic range");
  const double p = observed_order(c1.h, c2.h, c3.h, d1 / d2, 0.5, 6);
  if (std::isnan(p))
    return finest(m, "the changes' ratio gives no order in [0.5, 6]");
  const double h3p = std::pow(c3.h, p);
  ConvergedValue c;
  c.order = p;
  c.value = c3.mean - d2 * h3p / (std::pow(c2.h, p) - h3p);
  c.error = std::fabs(c.value - c3.mean) + c2.change_se;
  c.how = "Richardson, order " + number(p) +
          "; error: its step plus the last change's standard "
          "error";
  return c;
}

} // namespace softimpact::studies
