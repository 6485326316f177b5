#include "coupling/spring_mass.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace softimpact::coupling {

SpringMass::SpringMass(double stiffness, double mass) : k_(stiffness), mass_(mass) {
  if (!(stiffness > 0) || !(mass > 0) || !std::isfinite(stiffness) || !std::isfinite(mass))
    throw std::invalid_argument("spring mass: the stiffness and the mass must be finite and > 0");
  omega_ = std::sqrt(k_ / mass_);
}

void SpringMass::advance(double dt, const std::vector<double>& nodal_force) {
  // Exact for a constant force f: oscillation about the static position f / k.
  const double f = nodal_force.at(0);
  const double us = f / k_, c = std::cos(omega_ * dt), s = std::sin(omega_ * dt);
  const double u = us + (u_ - us) * c + v_ / omega_ * s;
  const double v = -(u_ - us) * omega_ * s + v_ * c;
  work_ += f * (u - u_);
  u_ = u;
  v_ = v;
}

void SpringMass::surface(std::vector<double>& w, std::vector<double>& w_dot) const {
  w.assign(1, u_);
  w_dot.assign(1, v_);
}

double SpringMass::stable_step() const {
  return std::numeric_limits<double>::infinity();
}

} // namespace softimpact::coupling
