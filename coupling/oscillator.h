#pragma once
// One mode of a linear structure under a load held constant over the step: x'' + omega^2 x =
// omega^2 x_static. Integrated exactly (an oscillation about x_static), so a modal or
// spring-mass body's step is never limited by its frequency.
#include <cmath>

namespace softimpact::coupling {

inline void oscillator_step(double& x, double& v, double omega, double x_static, double dt) {
  const double c = std::cos(omega * dt), s = std::sin(omega * dt);
  const double x0 = x - x_static;
  x = x_static + x0 * c + v / omega * s;
  v = -x0 * omega * s + v * c;
}

} // namespace softimpact::coupling
