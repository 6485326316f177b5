#pragma once
// Contact search: a half neighbour list (each pair once, i < j) built from a cell list with a
// Verlet skin. The list stays valid until some particle has moved (or grown) by half the skin,
// so it is rebuilt every few tens of steps instead of every step.
#include "dem/particles.h"
#include "dem/state_stream.h"
#include "dem/thread_team.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace softimpact::dem {

// The skin of the impact runs, in r_moy: measured fastest among 0.3 to 0.6 on test 3
// (docs/performance.md); the LAMMPS side of the benchmark uses the same.
constexpr double default_skin = 0.5;

class NeighborList {
public:
  explicit NeighborList(double skin = default_skin) : skin_(skin) {}
  // A copy is a list of its own: it gets a generation of its own, so that a list kept on
  // the terms of the original (a wall's) is not taken for the copy's.
  NeighborList(const NeighborList& o);
  NeighborList& operator=(const NeighborList& o);
  NeighborList(NeighborList&&) = default;
  NeighborList& operator=(NeighborList&&) = default;

  double skin() const { return skin_; }
  // Threads for the build (the list is the same for any number), used from min_grains on.
  void set_threads(int n, std::size_t min_grains = 4000) {
    threads_ = n < 1 ? 1 : n;
    parallel_from_ = min_grains;
  }
  // A team to build with instead of OpenMP (its owner's, which runs the steps: two teams would
  // compete for the cores); null for OpenMP. A copy of the list has none.
  void set_team(ThreadTeam* team) { team_.team = team; }
  void set_skin(double s) { skin_ = s; }
  // The build tests 16 candidates at a time where the processor has AVX-512, one at a time
  // otherwise; false forces the scalar test (the list is the same: tests compare them).
  void set_vector_scan(bool on) { vector_scan_ = on; }
  bool vector_scan() const { return vector_scan_; }
  static bool vector_scan_available();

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
  double radius_growth() const { return growth_; }

  // CSR layout: the neighbours of i are neighbors()[offsets()[i] .. offsets()[i+1]).
  const std::vector<std::uint32_t>& offsets() const { return offsets_; }
  const std::vector<std::uint32_t>& neighbors() const { return neighbors_; }
  std::size_t pair_count() const { return neighbors_.size(); }
  std::size_t rebuild_count() const { return rebuilds_; }
  // Identifies the last build among all lists of the process (0 before the first), so that
  // lists kept elsewhere on the same terms (walls, targets) know when to refresh.
  std::size_t generation() const { return generation_; }

  // A grain's position from the grid's corner and its widened radius, in single precision.
  struct Packed {
    float x, y, z, r;
  };

  // Bytes held, for the memory report.
  std::size_t memory_bytes() const;

  // The list as the next step reads it (pairs in their order, positions at the last build,
  // growth and builds so far), for checkpoints; a restored list gets a generation of its own.
  void save_state(StateWriter& w) const;
  void restore_state(StateReader& r);

private:
  static std::size_t next_generation_number();
  void build(const ParticleSet& p);
  void fit_capacity();
  bool skin_used_up(const ParticleSet& p, double max_displacement) const;

  double skin_;
  double growth_ = 0;
  std::size_t rebuilds_ = 0, generation_ = 0;
  std::vector<std::uint32_t> offsets_, neighbors_;
  std::vector<double> x0_, y0_, z0_;
  // Cell list scratch, kept between builds to avoid reallocations.
  std::vector<std::uint32_t> cell_start_, cell_of_, sorted_;

  struct Grid {
    long dims[3];
    double lo[3];
    float skin, margin;
    Packed packed(const ParticleSet& p, std::size_t i) const {
      return {static_cast<float>(p.x[i] - lo[0]), static_cast<float>(p.y[i] - lo[1]),
              static_cast<float>(p.z[i] - lo[2]), static_cast<float>(p.radius[i]) + 0.5f * margin};
    }
  };
  // The build's steps: the grains sorted into the cells of a grid (their packed copies in cell
  // order), then the rows of pairs listed (in chunks over threads when there are many).
  Grid sort_into_cells(const ParticleSet& p, const double lo[3], const double hi[3], double rmax,
                       double cell);
  void list_pairs(const ParticleSet& p, const Grid& grid, std::size_t expected_pairs);
  std::size_t build_rows(const ParticleSet& p, const Grid& g, std::size_t begin, std::size_t end,
                         std::vector<std::uint32_t>& out);
  std::vector<float> px_, py_, pz_, pr_; // positions and radii in cell order, for the scan
  std::vector<std::vector<std::uint32_t>> chunk_rows_; // per-thread rows (threads > 1)
  int threads_ = 1;
  TeamHandle<ThreadTeam*> team_; // lent by the owner

  std::size_t parallel_from_ = 4000;
  bool vector_scan_ = true;
};

} // namespace softimpact::dem
