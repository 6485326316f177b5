#pragma once
// What the DEM impactor sees of the thing it hits. The run asks the target once per step for
// all particle-target contact forces (one virtual call per step, none per contact), and the
// target reports each contact's point and force so that the load can be mapped in space and
// time. A deformable target (the deal.II plate) receives the same contact list, turns it into
// nodal loads, and moves its surface in advance().
#include "dem/forces.h"
#include "dem/particles.h"

#include <cstdint>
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

class Target {
public:
  virtual ~Target() = default;
  virtual std::string name() const = 0;
  // Adds the contact forces to the particles' force arrays and fills `out` (cleared first).
  // v: the velocities the dashpots use.
  virtual void add_contact_forces(dem::ParticleSet& p, dem::VelocityView v,
                                  const dem::ContactModel& model, TargetStep& out) = 0;
  // Moves the target on by dt after the DEM step (no-op for a rigid target).
  virtual void advance(double /*dt*/) {}
  // Stiffest contact the target offers (for the time-step estimate): true if it has one.
  virtual bool has_contact_stiffness() const { return true; }
};

} // namespace softimpact::coupling
