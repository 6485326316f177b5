#pragma once
// What the DEM impactor sees of the thing it hits. Per step the run moves the target's surface
// to the step's time, asks once for all particle-target contact forces (one virtual call per
// step, none per contact), and then hands back what the impactor received, so that the target
// takes the opposite impulse. All in the DEM's non-dimensional units.
//
//   prepare(dt);                              once, before the first forces
//   add_contact_forces(...);                  forces at t = 0
//   per step n (t = n dt):
//     DemSystem::begin_step(dt);              grains to x(t)
//     move_surface(t);                        the surface to where it is at t
//     add_contact_forces(...);                forces at x(t) against the surface at t
//     DemSystem::end_step(dt);                closing half kick, event impulses
//     take_impulses(events, particles, dt);   the target's share of the step
#include "dem/forces.h"
#include "dem/particles.h"
#include "dem/state_stream.h"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace softimpact::coupling {

// One particle-target contact of the current step.
struct ContactRecord {
  std::uint32_t particle;
  double x, y, z;    // contact point on the target surface
  double fx, fy, fz; // force the particle applies to the target
};

struct TargetStep {
  double normal_force = 0; // total force pushing the target along -z (positive in impact)
  dem::ForceTally tally;   // elastic energy and dissipation of the particle-target contacts
  std::vector<ContactRecord> contacts;
};

// The target's own energy (DEM units): zero for a rigid target.
struct TargetEnergy {
  double kinetic = 0, strain = 0;
  double work_received = 0; // work of the loads it was given, summed over its steps
  double dissipated = 0;    // of that work, what its own model lost
};

class Target {
public:
  virtual ~Target() = default;
  virtual std::string name() const = 0;
  // The DEM step is dt; throws if the target cannot follow it (its own step would be unstable).
  virtual void prepare(double /*dt*/) {}
  // The surface moves to where it is at time t (the end of the step under way).
  virtual void move_surface(double /*t*/) {}
  // Adds the contact forces to the particles' force arrays and fills `out` (cleared first).
  // v: the velocities the dashpots use (relative to the surface's).
  virtual void add_contact_forces(dem::ParticleSet& p, dem::StepContext v,
                                  const dem::ContactModel& model, TargetStep& out) = 0;
  // After the step's closing kick: the impactor has received half of the previous forces,
  // half of this step's, and the event impulses of the contacts that opened or closed in the
  // step (those with j == dem::boundary_index); the target takes the opposite.
  virtual void take_impulses(const std::vector<dem::ImpulseCorrection>& /*events*/,
                             const dem::ParticleSet& /*p*/, double /*dt*/) {}
  virtual TargetEnergy energy() const { return {}; }
  // Impulse the target has taken so far, along -z (positive in impact); NaN where the target
  // keeps no account (a rigid target absorbs anything).
  virtual double impulse_taken() const { return std::numeric_limits<double>::quiet_NaN(); }
  // DEM steps per step of the target's own integrator (its energy is sampled at its steps).
  virtual long exchange_period() const { return 1; }
  // Stiffest contact the target offers (for the time-step estimate): true if it has one.
  virtual bool has_contact_stiffness() const { return true; }
  // Checkpoints: whether the target can save its state between steps, and the state (a target
  // that keeps none, like the rigid plane, saves nothing).
  virtual bool can_checkpoint() const { return false; }
  virtual void save_state(dem::StateWriter& /*w*/) const {}
  virtual void restore_state(dem::StateReader& /*r*/) {}
};

} // namespace softimpact::coupling
