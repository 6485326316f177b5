#include "coupling/spring_mass.h"

#include "coupling/oscillator.h"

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
  const double f = nodal_force.at(0), u_old = u_;
  oscillator_step(u_, v_, omega_, f / k_, dt);
  work_ += f * (u_ - u_old);
}

void SpringMass::surface(std::vector<double>& w, std::vector<double>& w_dot) const {
  w.assign(1, u_);
  w_dot.assign(1, v_);
}

double SpringMass::stable_step() const {
  return std::numeric_limits<double>::infinity();
}

} // namespace softimpact::coupling
