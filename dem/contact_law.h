#pragma once
// The paper's interaction laws (French, 2009, eqs. 3 to 9) as small inline functions, shared
// by the particle-particle loop, the joints and every wall or target.
#include <algorithm>
#include <cmath>

namespace softimpact::dem {

// Eq. 4: two particle springs in series.
inline double series_stiffness(double ki, double kj) {
  return ki * kj / (ki + kj);
}

// Eq. 7: reduced mass of a pair.
inline double equivalent_mass(double mi, double mj) {
  return mi * mj / (mi + mj);
}

// Eqs. 4, 6, 7 for one grain pair with a single division: stiffness k and dashpot c.
inline void pair_stiffness_and_damping(double ki, double kj, double mi, double mj, double alpha,
                                       double& k, double& c) {
  const double sk = ki + kj, sm = mi + mj;
  const double inv = 1.0 / (sk * sm);
  k = ki * kj * sm * inv;
  c = 2.0 * alpha * std::sqrt(k * (mi * mj * sk * inv));
}

// Eq. 6: the dashpot coefficient that gives damping ratio alpha to a contact (k, m).
inline double damping_coefficient(double alpha, double k, double m) {
  return 2.0 * alpha * std::sqrt(k * m);
}

// Overlap of two spheres at centre distance d (positive when they interpenetrate).
inline double overlap(double ri, double rj, double d) {
  return ri + rj - d;
}

// Eq. 3 + 6: normal contact force, positive when repulsive. delta_dot is the rate at which
// the overlap grows. min_force is -infinity for the paper's law as written (the dashpot may
// pull at the end of a damped contact) or 0 for a contact that can only push.
inline double contact_force(double k, double c, double delta, double delta_dot, double min_force) {
  return std::max(k * delta + c * delta_dot, min_force);
}

// Closed forms for one linear spring-dashpot contact, with contact while the overlap is
// positive (docs/oracles.md); used for checks and stability estimates.
inline double damped_frequency(double k, double m, double alpha) {
  return std::sqrt(k / m) * std::sqrt(1.0 - alpha * alpha);
}
inline double contact_duration(double k, double m, double alpha) {
  return M_PI / damped_frequency(k, m, alpha);
}
inline double restitution(double alpha) {
  return std::exp(-alpha * M_PI / std::sqrt(1.0 - alpha * alpha));
}

} // namespace softimpact::dem
