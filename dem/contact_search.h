#pragma once
// Contact search: a half neighbour list (each pair once, i < j) built from a cell list with a
// Verlet skin. The list stays valid until some particle has moved (or grown) by half the skin,
// so it is rebuilt every few tens of steps instead of every step.
#include "dem/particles.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace softimpact::dem {

class NeighborList {
public:
  explicit NeighborList(double skin = 0.3) : skin_(skin) {}

  double skin() const { return skin_; }
  void set_skin(double s) { skin_ = s; }

  // Rebuilds the list when needed (or always with force); returns true when it rebuilt.
  bool update(const ParticleSet& p, bool force = false);
  bool needs_rebuild(const ParticleSet& p) const;
  // The same decision when the caller already knows the largest displacement since the last
  // build (the integrator measures it while it moves the grains).
  bool update_after_move(const ParticleSet& p, double max_displacement);
  // Positions at the last build (empty before the first).
  const std::vector<double>& built_x() const { return x0_; }
  const std::vector<double>& built_y() const { return y0_; }
  const std::vector<double>& built_z() const { return z0_; }

  // Radii that grow between rebuilds (compaction) shrink the remaining skin: report the
  // largest growth since the last build.
  void add_radius_growth(double dr) { growth_ += dr; }

  // CSR layout: the neighbours of i are neighbors()[offsets()[i] .. offsets()[i+1]).
  const std::vector<std::uint32_t>& offsets() const { return offsets_; }
  const std::vector<std::uint32_t>& neighbors() const { return neighbors_; }
  std::size_t pair_count() const { return neighbors_.size(); }
  std::size_t rebuild_count() const { return rebuilds_; }

  // Bytes held, for the memory report.
  std::size_t memory_bytes() const;

private:
  void build(const ParticleSet& p);
  bool skin_used_up(const ParticleSet& p, double max_displacement) const;

  double skin_;
  double growth_ = 0;
  std::size_t rebuilds_ = 0;
  std::vector<std::uint32_t> offsets_, neighbors_;
  std::vector<double> x0_, y0_, z0_;
  // Cell list scratch, kept between builds to avoid reallocations.
  std::vector<std::uint32_t> cell_start_, cell_of_, sorted_;
};

} // namespace softimpact::dem
