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
#include "dem/contact_search.h"
#include "dem/forces.h"
#include "dem/particles.h"

namespace softimpact::dem {

class DemSystem {
public:
  ParticleSet particles;
  JointSet joints;
  ContactModel model;
  NeighborList neighbors{0.3};

  // Forces at the current state, with the current velocities; call before the first step.
  ForceTally initialise_forces();

  void begin_step(double dt);
  ForceTally compute_internal_forces();
  void end_step(double dt);

  // What dashpots (here and in walls or targets) need, with the event-correction sink.
  VelocityView dashpot_velocities() {
    return {vpx_.data(), vpy_.data(), vpz_.data(),
            dt_,         max_speed_,  correct_events ? &events_ : nullptr};
  }
  // Impulse corrections of contacts that opened or closed inside the step (forces.h); on by
  // default, off to study the plain scheme.
  bool correct_events = true;
  const EventCorrections& events() const { return events_; }

  // Tallies of the last force evaluation, contacts and joints apart.
  const ForceTally& last_contacts() const { return last_contacts_; }
  const ForceTally& last_joints() const { return last_joints_; }

  std::size_t memory_bytes() const;

  // Threads for the force and integration loops (OpenMP; 1 without it). The pair forces are
  // always computed in `force_blocks` fixed blocks of grains, each into its own force arrays,
  // summed in block order: the bits do not depend on the number of threads.
  static constexpr int force_blocks = 2;
  void set_threads(int n);
  int threads() const { return threads_; }

private:
  std::vector<double> vpx_, vpy_, vpz_;
  std::vector<double> bx_, by_, bz_; // force arrays of block 1 (block 0 writes particles.f*)
  double dt_ = 0, max_speed_ = 0;
  EventCorrections events_, block_events_[force_blocks];
  int threads_ = 1;
  ForceTally last_contacts_, last_joints_;
};

} // namespace softimpact::dem
