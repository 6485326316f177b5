#include "dem/contact_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace softimpact::dem {

bool NeighborList::skin_used_up(const ParticleSet& p, double max_displacement) const {
  // Two particles that each moved by d_max and grew by growth_ have closed their gap by at
  // most 2 (d_max + growth_): the list is safe while that stays below the skin.
  return x0_.size() != p.size() || 2.0 * (max_displacement + growth_) >= skin_;
}

bool NeighborList::needs_rebuild(const ParticleSet& p) const {
  if (x0_.size() != p.size())
    return true;
  double d2max = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx = p.x[i] - x0_[i], dy = p.y[i] - y0_[i], dz = p.z[i] - z0_[i];
    d2max = std::max(d2max, dx * dx + dy * dy + dz * dz);
  }
  return skin_used_up(p, std::sqrt(d2max));
}

bool NeighborList::update_after_move(const ParticleSet& p, double max_displacement) {
  if (!skin_used_up(p, max_displacement))
    return false;
  build(p);
  return true;
}

bool NeighborList::update(const ParticleSet& p, bool force) {
  if (!force && !needs_rebuild(p))
    return false;
  build(p);
  return true;
}

void NeighborList::build(const ParticleSet& p) {
  const std::size_t n = p.size();
  if (n >= std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("NeighborList: too many particles for 32-bit indices");
  ++rebuilds_;
  growth_ = 0;
  x0_ = p.x;
  y0_ = p.y;
  z0_ = p.z;
  offsets_.assign(n + 1, 0);
  neighbors_.clear();
  if (n == 0)
    return;

  double rmax = 0;
  double lo[3] = {p.x[0], p.y[0], p.z[0]}, hi[3] = {p.x[0], p.y[0], p.z[0]};
  for (std::size_t i = 0; i < n; ++i) {
    rmax = std::max(rmax, p.radius[i]);
    const double c[3] = {p.x[i], p.y[i], p.z[i]};
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(c[a]))
        throw std::runtime_error("NeighborList: particle " + std::to_string(i) +
                                 " has a non-finite position");
      lo[a] = std::min(lo[a], c[a]);
      hi[a] = std::max(hi[a], c[a]);
    }
  }
  // A cell at least as wide as the largest cut-off means all partners sit in the 27 cells
  // around a particle. Grains that escape far from the bag would stretch the grid; widen the
  // cells instead so that the grid never holds more than a few cells per particle.
  double cell = 2.0 * rmax + skin_;
  // Keep the grid within a few cells per particle, whatever the extent (done in floating
  // point: a diverging run can put grains at 1e200).
  const double max_cells = 4.0 * static_cast<double>(n) + 64.0;
  auto cells_for = [&](double c) {
    double total = 1;
    for (int a = 0; a < 3; ++a)
      total *= std::floor((hi[a] - lo[a]) / c) + 1;
    return total;
  };
  while (cells_for(cell) > max_cells)
    cell *= 1.25;
  long dims[3];
  for (int a = 0; a < 3; ++a)
    dims[a] = static_cast<long>((hi[a] - lo[a]) / cell) + 1;
  const long ncell = dims[0] * dims[1] * dims[2];
  auto cell_index = [&](std::size_t i) {
    const double c[3] = {p.x[i], p.y[i], p.z[i]};
    long k[3];
    for (int a = 0; a < 3; ++a)
      k[a] = std::min<long>(dims[a] - 1, static_cast<long>((c[a] - lo[a]) / cell));
    return (k[2] * dims[1] + k[1]) * dims[0] + k[0];
  };

  // Counting sort of the particles by cell, stable so the build is deterministic.
  cell_of_.resize(n);
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of_[i] = static_cast<std::uint32_t>(cell_index(i));
    ++cell_start_[cell_of_[i] + 1];
  }
  for (long c = 0; c < ncell; ++c)
    cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      sorted_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  neighbors_.reserve(8 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const long c = cell_of_[i];
    const long cx = c % dims[0], cy = (c / dims[0]) % dims[1], cz = c / (dims[0] * dims[1]);
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i], ri = p.radius[i] + skin_;
    for (long dz = -1; dz <= 1; ++dz) {
      const long kz = cz + dz;
      if (kz < 0 || kz >= dims[2])
        continue;
      for (long dy = -1; dy <= 1; ++dy) {
        const long ky = cy + dy;
        if (ky < 0 || ky >= dims[1])
          continue;
        for (long dx = -1; dx <= 1; ++dx) {
          const long kx = cx + dx;
          if (kx < 0 || kx >= dims[0])
            continue;
          const long nc = (kz * dims[1] + ky) * dims[0] + kx;
          for (std::uint32_t s = cell_start_[nc]; s < cell_start_[nc + 1]; ++s) {
            const std::uint32_t j = sorted_[s];
            if (j <= i)
              continue;
            const double ddx = p.x[j] - xi, ddy = p.y[j] - yi, ddz = p.z[j] - zi;
            const double cut = ri + p.radius[j];
            if (ddx * ddx + ddy * ddy + ddz * ddz < cut * cut)
              neighbors_.push_back(j);
          }
        }
      }
    }
    // Sorted partners make the force loop walk memory forwards and keep the order of the
    // floating-point sums independent of the cell layout.
    std::sort(neighbors_.begin() + offsets_[i], neighbors_.end());
    offsets_[i + 1] = static_cast<std::uint32_t>(neighbors_.size());
  }
}

std::size_t NeighborList::memory_bytes() const {
  return sizeof(std::uint32_t) *
             (offsets_.capacity() + neighbors_.capacity() + cell_start_.capacity() +
              cell_of_.capacity() + sorted_.capacity()) +
         sizeof(double) * (x0_.capacity() + y0_.capacity() + z0_.capacity());
}

} // namespace softimpact::dem
