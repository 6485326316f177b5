#include "coupling/rigid_plane.h"

namespace softimpact::coupling {

void RigidPlane::add_contact_forces(dem::ParticleSet& p, dem::StepContext v,
                                    const dem::ContactModel& model, TargetStep& out) {
  scratch_.clear();
  out.tally = near_.add_forces(p, v, dem::PlaneWall{0, 0, 1, 0}, model, &scratch_);
  out.contacts.clear();
  out.normal_force = 0;
  for (const dem::WallContact& c : scratch_) {
    out.normal_force += c.force;
    out.contacts.push_back({c.particle, p.x[c.particle], p.y[c.particle], 0.0, 0.0, 0.0, -c.force});
  }
}

} // namespace softimpact::coupling
