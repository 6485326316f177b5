#include "dem/stability.h"

#include "dem/contact_law.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace softimpact::dem {

StabilityEstimate estimate_critical_time_step(const ParticleSet& p, const JointSet& joints,
                                              bool has_wall) {
  StabilityEstimate s;
  if (p.size() == 0)
    return s;
  std::vector<int> joint_count(p.size(), 0);
  for (std::size_t b = 0; b < joints.size(); ++b) {
    ++joint_count[joints.i[b]];
    ++joint_count[joints.j[b]];
  }
  const double kmax = *std::max_element(p.stiffness.begin(), p.stiffness.end());
  const double mmin = *std::min_element(p.mass.begin(), p.mass.end());
  constexpr int max_touching = 12; // kissing number of equal spheres
  double worst = 0;
  std::size_t worst_i = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    // Row sum of |M^-1/2 K M^-1/2| for particle i with its stiffest, lightest partners:
    // diagonal k/m_i plus off-diagonal k/sqrt(m_i m_j) per spring.
    const double k_pair = series_stiffness(p.stiffness[i], kmax);
    const int springs = max_touching + joint_count[i];
    double row = springs * k_pair * (1.0 / p.mass[i] + 1.0 / std::sqrt(p.mass[i] * mmin));
    if (has_wall)
      row += p.stiffness[i] / p.mass[i];
    if (row > worst) {
      worst = row;
      worst_i = i;
    }
  }
  s.omega_max = std::sqrt(worst);
  s.critical_dt = 2.0 / s.omega_max;
  const double omega_pair = std::sqrt(series_stiffness(kmax, kmax) / equivalent_mass(mmin, mmin));
  s.omega_wall = has_wall ? std::sqrt(kmax / mmin) : 0.0;
  s.single_contact_dt = 2.0 / std::max(omega_pair, s.omega_wall);
  std::ostringstream o;
  o << "particle " << worst_i << " (mass " << p.mass[worst_i] << ", stiffness "
    << p.stiffness[worst_i] << ", " << joint_count[worst_i]
    << " joints) with 12 touching neighbours" << (has_wall ? " and the target" : "");
  s.limiting = o.str();
  return s;
}

long find_non_finite(const ParticleSet& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) || !std::isfinite(p.z[i]) ||
        !std::isfinite(p.vx[i]) || !std::isfinite(p.vy[i]) || !std::isfinite(p.vz[i]))
      return static_cast<long>(i);
  return -1;
}

std::size_t fastest_particle(const ParticleSet& p) {
  std::size_t best = 0;
  double v2 = -1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double w = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    if (w > v2 || !std::isfinite(w)) {
      v2 = std::isfinite(w) ? w : INFINITY;
      best = i;
      if (!std::isfinite(w))
        break;
    }
  }
  return best;
}

} // namespace softimpact::dem
