#pragma once
// The plate reduced to its first mode: a plane that moves as one, a mass on a spring (the
// plate's static stiffness at the impact point and the mass that gives its first frequency).
// Integrated exactly for a load held constant over the step, so its step is never the limit.
#include "coupling/elastic_body.h"

namespace softimpact::coupling {

class SpringMass final : public ElasticBody {
public:
  SpringMass(double stiffness, double mass); // [N/m], [kg]
  std::string name() const override { return "spring mass"; }
  const InterfaceMesh& interface() const override { return mesh_; }
  void advance(double dt, const std::vector<double>& nodal_force) override;
  void surface(std::vector<double>& w, std::vector<double>& w_dot) const override;
  double kinetic_energy() const override { return 0.5 * mass_ * v_ * v_; }
  double strain_energy() const override { return 0.5 * k_ * u_ * u_; }
  double work_received() const override { return work_; }
  double stable_step() const override;
  double mass() const override { return mass_; }
  double stiffness() const { return k_; }
  bool can_checkpoint() const override { return true; }
  void save_state(dem::StateWriter& w) const override;
  void restore_state(dem::StateReader& r) override;

private:
  InterfaceMesh mesh_;
  double k_, mass_, omega_;
  double u_ = 0, v_ = 0, work_ = 0;
};

} // namespace softimpact::coupling
