#pragma once
// Stability of the explicit step. Velocity Verlet is stable for one undamped oscillator while
// omega dt < 2. A packing has modes stiffer than one contact: we bound the highest frequency
// with Gershgorin's theorem on the mass-scaled stiffness matrix, for the lightest particle
// carrying the most springs a sphere can have (12 touching neighbours, its joints and a wall).
#include "dem/forces.h"
#include "dem/particles.h"

#include <cstddef>
#include <stdexcept>
#include <string>

namespace softimpact::dem {

// A run whose state stopped being finite: the explicit step was past its stable range.
struct Diverged : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct StabilityEstimate {
  double omega_max = 0;         // bound on the highest angular frequency
  double critical_dt = 0;       // 2 / omega_max
  double single_contact_dt = 0; // 2 / omega of the stiffest single contact, for reference
  double omega_wall = 0;        // sqrt(K / m) of the stiffest, lightest grain on a wall (0: none)
  std::string limiting;         // what sets the bound, in words
};

StabilityEstimate estimate_critical_time_step(const ParticleSet& p, const JointSet& joints,
                                              bool has_wall);

// Looks for a non-finite position or velocity; returns the first offending index or -1.
long find_non_finite(const ParticleSet& p);
// Index of the fastest particle (the usual culprit of a blow-up).
std::size_t fastest_particle(const ParticleSet& p);

} // namespace softimpact::dem
