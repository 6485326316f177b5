#pragma once
// The paper's target: a rigid plane z = 0 (eqs. 2, 5, 8).
#include "coupling/target.h"

namespace softimpact::coupling {

class RigidPlane final : public Target {
public:
  std::string name() const override { return "rigid plane z = 0"; }
  void add_contact_forces(dem::ParticleSet& p, dem::StepContext v, const dem::ContactModel& model,
                          TargetStep& out) override;
  // Its list of grains near the plane is refreshed at the restored neighbour list's first
  // step, and that list selects the same contacts in the same order: nothing to save.
  bool can_checkpoint() const override { return true; }

private:
  std::vector<dem::WallContact> scratch_;
  dem::WallContacts near_; // grains near the plane, refreshed at neighbour builds
};

} // namespace softimpact::coupling
