#include "dem/particles.h"

namespace softimpact::dem {

void ParticleSet::resize(std::size_t n) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &fx, &fy, &fz, &radius, &mass, &inv_mass, &stiffness})
    v->resize(n, 0.0);
  envelope.resize(n, 0);
}

void ParticleSet::reserve(std::size_t n) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &fx, &fy, &fz, &radius, &mass, &inv_mass, &stiffness})
    v->reserve(n);
  envelope.reserve(n);
}

std::size_t ParticleSet::add(double px, double py, double pz, double r, double m, double k) {
  const std::size_t i = size();
  resize(i + 1);
  x[i] = px;
  y[i] = py;
  z[i] = pz;
  radius[i] = r;
  mass[i] = m;
  inv_mass[i] = 1.0 / m;
  stiffness[i] = k;
  return i;
}

void ParticleSet::zero_forces() {
  std::fill(fx.begin(), fx.end(), 0.0);
  std::fill(fy.begin(), fy.end(), 0.0);
  std::fill(fz.begin(), fz.end(), 0.0);
}

Vec3 momentum(const ParticleSet& p) {
  Vec3 q;
  for (std::size_t i = 0; i < p.size(); ++i) {
    q.x += p.mass[i] * p.vx[i];
    q.y += p.mass[i] * p.vy[i];
    q.z += p.mass[i] * p.vz[i];
  }
  return q;
}

double total_mass(const ParticleSet& p) {
  double m = 0;
  for (double mi : p.mass)
    m += mi;
  return m;
}

double kinetic_energy(const ParticleSet& p) {
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e += p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
  return 0.5 * e;
}

} // namespace softimpact::dem
