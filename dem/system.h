#pragma once
// The DEM impactor as a system: particles, joints, contact search and the velocity-Verlet
// step, split so that a caller can add external forces (walls, a target) in the middle:
//
//   begin_step(dt);                    // v(n+1/2), x(n+1), dashpot velocity estimate
//   auto t = compute_internal_forces(); // contacts + joints at x(n+1)
//   ... add external forces ...
//   end_step(dt);                      // v(n+1)
//
// Dashpots need the velocity at t(n+1), which velocity Verlet only knows after the forces.
// Using v(n+1/2) (as LAMMPS does) makes damped runs first order; the estimate
// v(n+1/2) + dt/2 a(n) is off by O(dt^2), which keeps the scheme second order.
//
// begin_step also takes the single-precision copy of the positions that the pair filter
// reads: positions and radii may change before begin_step (or initialise_forces), not
// between it and compute_internal_forces.
#include "dem/contact_search.h"
#include "dem/forces.h"
#include "dem/particles.h"
#include "dem/thread_team.h"

#include <array>
#include <functional>
#include <memory>

namespace softimpact::dem {

class DemSystem {
public:
  ParticleSet particles;
  JointSet joints;
  ContactModel model;
  NeighborList neighbors{default_skin};

  // Forces at the current state, with the current velocities; call before the first step.
  ForceTally initialise_forces();

  void begin_step(double dt);
  ForceTally compute_internal_forces();
  void end_step(double dt);
  // One velocity-Verlet step: the drift and first half kick, the internal forces, the forces
  // from outside (walls, a target: external(tally) adds them and their tally), the closing
  // half kick with the event impulses. The one sequence of every stepping loop.
  template <class External> ForceTally step(double dt, External&& external) {
    begin_step(dt);
    ForceTally t = compute_internal_forces();
    external(t);
    end_step(dt);
    return t;
  }

  // What dashpots (here and in walls or targets) need, with the event-correction sink.
  StepContext step_context() {
    StepContext v{vpx_.data(), vpy_.data(), vpz_.data(), dt_, max_speed_, &events_};
    v.generation = neighbors.generation();
    v.band = neighbors.skin();
    v.moved = moved_;
    return v;
  }
  // The pair filter tests 8 pairs at a time where the processor has AVX-512; false forces
  // the scalar test, which selects the same pairs (tested). The neighbour build has a switch
  // of its own (NeighborList::set_vector_scan).
  bool vector_filter = true;
  const EventCorrections& events() const { return events_; }

  // Tallies of the last force evaluation, contacts and joints apart.
  const ForceTally& last_contacts() const { return last_contacts_; }
  const ForceTally& last_joints() const { return last_joints_; }

  std::size_t memory_bytes() const;

  // Everything the next step reads (grains, joints, the neighbour list with its build
  // schedule, the filter's origin and frame), for checkpoints: a system restored from it
  // continues bit for bit, with begin_step (no initialise_forces). The model, threads and
  // switches are the caller's settings and are not part of it.
  void save_state(StateWriter& w) const;
  void restore_state(StateReader& r);

  // Threads for the force and integration loops: a team of the system's own (thread_team.h;
  // 1 in a build without OpenMP, whose nesting rules it follows). The forces are always
  // summed in the same order, set by fixed blocks of grains (their number depends on the
  // grain count only): on a grain of block c, its own block's contributions, then those of
  // blocks c - 1 down to 0. A thread runs its run of blocks from the last down, adding into
  // its own grains directly, and records the forces on later threads' grains, which those add
  // afterwards in the same order: the bits do not depend on the number of threads.
  // The joints are kept ordered by their lower grain (reordered if a caller breaks that),
  // so that each block also owns a contiguous range of them.
  std::size_t grains_per_block = 256;
  static constexpr std::size_t max_force_blocks = 64;
  int force_blocks_for(std::size_t n) const;
  // Below this many grains a step is too short to pay for waking a second thread.
  std::size_t parallel_threshold = 4000;
  void set_threads(int n);
  int threads() const { return threads_; }
  // Threads that computed the last forces (1 below the threshold, without OpenMP, or inside an
  // OpenMP parallel region).
  int threads_used() const { return threads_used_; }

private:
  struct Range {
    std::size_t begin, end;
  };
  int active_threads(std::size_t n) const;
  static double wall_time();
  // Runs work(member, members) on the system's team of `threads` (made on first use); inside
  // an OpenMP parallel region (systems run side by side) the calling thread alone, as member
  // 0 of 1, which then takes every share. Returns the members.
  int on_team(int threads, const std::function<void(int, int)>& work);
  ThreadTeam* team();
  Range thread_range(int t, int threads, std::size_t n) const;
  void share_blocks(int threads);
  void set_blocks();
  void order_joints();
  void set_frame(double sx, double sy, double sz, std::size_t n);
  std::array<double, 4> velocity_sum(std::size_t begin, std::size_t end) const;
  std::vector<std::array<double, 4>> block_velocity_; // the frame's sums and counts, per block
  // Each member's maxima of the drift, a cache line each (kept between steps).
  struct alignas(64) DriftPart {
    double v2 = 0, d2 = 0, a = 0;
  };
  std::vector<DriftPart> drift_maxima_;

  std::vector<double> vpx_, vpy_, vpz_;
  // Positions from origin_ and r_i + |v_i - frame_| dt in single precision, for the pair
  // filter.
  static float filter_margin(double amax);
  std::vector<FilterPoint> filter_;
  double origin_[3] = {0, 0, 0};
  // Velocity of the frame in which the filter's reaches count the grains' speeds.
  double frame_[3] = {0, 0, 0};
  float filter_margin_ = 0;
  // What one block of grains produces; a cache line of its own each, since blocks on
  // different threads append to them concurrently.
  struct alignas(64) BlockState {
    ForceTally contacts, joints;
    std::vector<HaloForce> halo;
    // With threads: the records of halo by block of their grain, halo_order[halo_start[b]
    // .. halo_start[b + 1]) for block b.
    std::vector<std::uint32_t> halo_start, halo_order;
    EventCorrections events;
  };
  void index_halo_by_block(BlockState& state) const;
  void index_grains_by_block();
  void add_halo_forces(int thread);
  ForceTally gather_block_tallies();
  std::vector<std::size_t> block_start_;
  // With threads: the block of each grain, and the block starts it was made for.
  std::vector<std::uint8_t> block_of_grain_;
  std::vector<std::size_t> block_of_grain_for_;
  static_assert(max_force_blocks <= 256, "block numbers are kept in bytes");
  std::vector<BlockState> blocks_;
  // Threads: the run of blocks of each (thread t: [block_of_thread_[t], [t + 1])), and the
  // measured speeds that size the runs.
  std::vector<int> block_of_thread_;
  std::vector<double> thread_speed_, thread_seconds_, thread_work_;
  int steps_measured_ = 0;
  double dt_ = 0, max_speed_ = 0;
  double moved_ = 0; // largest displacement since the last neighbour build
  EventCorrections events_;
  int threads_ = 1, threads_used_ = 1;
  TeamHandle<std::unique_ptr<ThreadTeam>> team_; // the system's own, lent to neighbors

  ForceTally last_contacts_, last_joints_;
};

} // namespace softimpact::dem
