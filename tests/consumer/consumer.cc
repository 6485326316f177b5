// A project of its own that finds the installed SoftImpact, implements a coupling::Target
// (a floor at z = 0 made from the DEM core's wall law) and runs one grain's impact on it. The
// rebound and the contact time are checked against the closed forms of a linear
// spring-dashpot contact (docs/oracles.md): rebound e v0, e = exp(-alpha pi / sqrt(1 - alpha^2)),
// contact time pi / w_d.
#include "coupling/impact_run.h"
#include "coupling/target.h"
#include "dem/contact_law.h"
#include "dem/system.h"

#include <cmath>
#include <cstdio>

using namespace softimpact;

namespace {

class Floor final : public coupling::Target {
public:
  std::string name() const override { return "the consumer's floor"; }
  void add_contact_forces(dem::ParticleSet& p, dem::StepContext v, const dem::ContactModel& model,
                          coupling::TargetStep& out) override {
    contacts_.clear();
    out.tally = dem::add_wall_forces(p, v, dem::PlaneWall{0, 0, 1, 0}, model, &contacts_);
    out.contacts.clear();
    out.normal_force = 0;
    for (const dem::WallContact& c : contacts_) {
      out.normal_force += c.force;
      out.contacts.push_back({c.particle, p.x[c.particle], p.y[c.particle], 0, 0, 0, -c.force});
    }
  }

private:
  std::vector<dem::WallContact> contacts_;
};

} // namespace

int main() {
  const double alpha = 0.1, v0 = 0.02;
  dem::DemSystem grain;
  grain.particles.add(0, 0, 0, 1.0, 1.0, 1.0); // r_moy, M_moy, K_moy
  grain.model.alpha = alpha;
  Floor floor;
  coupling::ImpactParameters p;
  p.speed = v0;
  p.dt = 0.01;
  p.gap = 0.1;
  p.window = 1.0;
  p.stop_after_release = 5.0;
  coupling::ImpactRun run(grain, floor, p, 1.0);
  const coupling::ImpactResult r = run.run();
  const double rebound = dem::restitution(alpha) * v0,
               duration = dem::contact_duration(1, 1, alpha);
  std::printf("rebound %.6g (closed form %.6g), contact %.4g (closed form %.4g)\n",
              r.rebound_velocity, rebound, r.contact_time, duration);
  // Tolerances: 1e-3 of v0 for the rebound (the event corrections make it second order in dt),
  // two steps for the contact time (its first and last steps are whole steps).
  const bool ok = std::abs(r.rebound_velocity - rebound) < 1e-3 * v0 &&
                  std::abs(r.contact_time - duration) < 2 * p.dt;
  std::printf("%s\n", ok ? "consumer: the installed SoftImpact runs an impact on its own target"
                         : "consumer: FAILED");
  return ok ? 0 : 1;
}
