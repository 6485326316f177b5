#include "dem/system.h"

#include <algorithm>
#include <cmath>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace softimpact::dem {

// Below this many grains a step is too short to pay for waking a second thread.
constexpr long parallel_threshold = 4000;

void DemSystem::set_threads(int n) {
#ifdef _OPENMP
  threads_ = std::max(1, n);
#else
  (void)n;
  threads_ = 1;
#endif
}

ForceTally DemSystem::initialise_forces() {
  vpx_ = particles.vx;
  vpy_ = particles.vy;
  vpz_ = particles.vz;
  dt_ = 0; // no step has been taken: nothing opened or closed inside one
  events_.clear();
  neighbors.update(particles, true);
  return compute_internal_forces();
}

void DemSystem::begin_step(double dt) {
  ParticleSet& p = particles;
  const std::size_t n = p.size();
  vpx_.resize(n);
  vpy_.resize(n);
  vpz_.resize(n);
  const double h = 0.5 * dt;
  double v2max = 0, d2max = 0;
  dt_ = dt;
  events_.clear();
  const long nn = static_cast<long>(n);
  // The largest displacement since the last neighbour build is measured here, in the same
  // pass as the drift, instead of in a pass of its own.
  const bool built = neighbors.built_x().size() == n;
  const double* x0 = neighbors.built_x().data();
  const double* y0 = neighbors.built_y().data();
  const double* z0 = neighbors.built_z().data();
  // clang-format off
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(max : v2max, d2max) if (nn >= parallel_threshold)
  // clang-format on
  for (long i = 0; i < nn; ++i) {
    const double a = h * p.inv_mass[i];
    const double ax = a * p.fx[i], ay = a * p.fy[i], az = a * p.fz[i];
    p.vx[i] += ax;
    p.vy[i] += ay;
    p.vz[i] += az;
    p.x[i] += dt * p.vx[i];
    p.y[i] += dt * p.vy[i];
    p.z[i] += dt * p.vz[i];
    vpx_[i] = p.vx[i] + ax;
    vpy_[i] = p.vy[i] + ay;
    vpz_[i] = p.vz[i] + az;
    v2max = std::max(v2max, vpx_[i] * vpx_[i] + vpy_[i] * vpy_[i] + vpz_[i] * vpz_[i]);
    if (built) {
      const double ex = p.x[i] - x0[i], ey = p.y[i] - y0[i], ez = p.z[i] - z0[i];
      d2max = std::max(d2max, ex * ex + ey * ey + ez * ez);
    }
  }
  max_speed_ = std::sqrt(v2max);
  if (built)
    neighbors.update_after_move(p, std::sqrt(d2max));
  else
    neighbors.update(p, true);
}

ForceTally DemSystem::compute_internal_forces() {
  ParticleSet& p = particles;
  const std::size_t n = p.size();
  bx_.resize(n);
  by_.resize(n);
  bz_.resize(n);
  // Blocks split the half list's pairs in two about equal halves.
  const auto& off = neighbors.offsets();
  const std::size_t split =
      n == 0 ? 0
             : static_cast<std::size_t>(std::lower_bound(off.begin(), off.end(), off[n] / 2) -
                                        off.begin());
  const std::size_t lo[force_blocks] = {0, std::min(split, n)};
  const std::size_t hi[force_blocks] = {std::min(split, n), n};
  double* fx[force_blocks] = {p.fx.data(), bx_.data()};
  double* fy[force_blocks] = {p.fy.data(), by_.data()};
  double* fz[force_blocks] = {p.fz.data(), bz_.data()};
  ForceTally tally[force_blocks];
  const VelocityView v = dashpot_velocities();
  // clang-format off
#pragma omp parallel for num_threads(std::min(threads_, int(force_blocks))) schedule(static, 1) if (n >= parallel_threshold)
  // clang-format on
  for (int b = 0; b < force_blocks; ++b) {
    // The pairs (i, j > i) of block b touch grains from lo[b] on only; block 0 writes the
    // force arrays themselves, so it clears them whole.
    const std::size_t from = b == 0 ? 0 : lo[b];
    std::fill(fx[b] + from, fx[b] + n, 0.0);
    std::fill(fy[b] + from, fy[b] + n, 0.0);
    std::fill(fz[b] + from, fz[b] + n, 0.0);
    VelocityView vb = v;
    block_events_[b].clear();
    vb.events = v.events ? &block_events_[b] : nullptr;
    tally[b] = add_pair_forces(p, vb, neighbors, model, lo[b], hi[b], fx[b], fy[b], fz[b]);
  }
  const long nn = static_cast<long>(n), first = static_cast<long>(lo[1]);
#pragma omp parallel for num_threads(threads_) schedule(static) if (nn >= parallel_threshold)
  for (long i = first; i < nn; ++i) {
    p.fx[i] += bx_[i];
    p.fy[i] += by_[i];
    p.fz[i] += bz_[i];
  }
  last_contacts_ = tally[0];
  last_contacts_ += tally[1];
  events_.clear();
  for (const EventCorrections& e : block_events_) {
    events_.impulses.insert(events_.impulses.end(), e.impulses.begin(), e.impulses.end());
    events_.dissipated_energy += e.dissipated_energy;
  }
  last_joints_ = add_joint_forces(particles, joints);
  ForceTally t = last_contacts_;
  t += last_joints_;
  return t;
}

void DemSystem::end_step(double dt) {
  ParticleSet& p = particles;
  const double h = 0.5 * dt;
  const long nn = static_cast<long>(p.size());
#pragma omp parallel for num_threads(threads_) schedule(static) if (nn >= parallel_threshold)
  for (long i = 0; i < nn; ++i) {
    const double a = h * p.inv_mass[i];
    p.vx[i] += a * p.fx[i];
    p.vy[i] += a * p.fy[i];
    p.vz[i] += a * p.fz[i];
  }
  for (const ImpulseCorrection& c : events_.impulses) {
    p.vx[c.i] += c.jx * p.inv_mass[c.i];
    p.vy[c.i] += c.jy * p.inv_mass[c.i];
    p.vz[c.i] += c.jz * p.inv_mass[c.i];
    if (c.j != wall_index) {
      p.vx[c.j] -= c.jx * p.inv_mass[c.j];
      p.vy[c.j] -= c.jy * p.inv_mass[c.j];
      p.vz[c.j] -= c.jz * p.inv_mass[c.j];
    }
  }
}

std::size_t DemSystem::memory_bytes() const {
  const ParticleSet& p = particles;
  std::size_t b = sizeof(double) * 13 * p.x.capacity() + p.envelope.capacity();
  b += sizeof(double) * (vpx_.capacity() + vpy_.capacity() + vpz_.capacity() + bx_.capacity() +
                         by_.capacity() + bz_.capacity());
  b += (2 * sizeof(std::uint32_t) + 2 * sizeof(double)) * joints.i.capacity();
  return b + neighbors.memory_bytes();
}

} // namespace softimpact::dem
