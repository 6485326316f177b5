#pragma once
// Particle storage, structure-of-arrays: the force and integration loops stream through one
// array per component, which keeps them contiguous and vectorisable.
#include "dem/vec3.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace softimpact::dem {

struct ParticleSet {
  std::vector<double> x, y, z;    // centre position
  std::vector<double> vx, vy, vz; // velocity
  std::vector<double> fx, fy, fz; // total force of the current step
  std::vector<double> radius, mass, inv_mass, stiffness;
  std::vector<std::uint8_t> envelope; // 1 when the grain belongs to the bag's envelope

  std::size_t size() const { return x.size(); }

  void resize(std::size_t n);
  void reserve(std::size_t n);
  // Appends a particle at rest; returns its index.
  std::size_t add(double px, double py, double pz, double r, double m, double k);
  void zero_forces();
};

Vec3 momentum(const ParticleSet& p);
double total_mass(const ParticleSet& p);
double kinetic_energy(const ParticleSet& p);

} // namespace softimpact::dem
