#include "coupling/physical_scales.h"

#include <cmath>

namespace softimpact::coupling {

double PhysicalScales::time() const {
  return std::sqrt(mass / stiffness);
}
double PhysicalScales::force() const {
  return stiffness * length;
}
double PhysicalScales::energy() const {
  return stiffness * length * length;
}
double PhysicalScales::velocity() const {
  return length / time();
}

PhysicalScales glass_bead_scales() {
  const double r = 1e-3, rho = 2500, tc = 1e-6;
  const double m = rho * 4.0 / 3.0 * M_PI * r * r * r;
  return {r, m, m / (tc * tc)};
}

} // namespace softimpact::coupling
