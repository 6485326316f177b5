#pragma once
// A deformable target: the top face of an elastic body (the plate, or a plane on a spring),
// exchanged with the DEM impactor on the body's interface mesh.
//
// The exchange, every `rate` DEM steps (one step of the body, Delta = rate dt):
// - The body receives the impulse the impactor received from it over those DEM steps, with
//   the opposite sign: the velocity-Verlet kicks' halves of each step's force (dt/2 F_{j-1} +
//   dt/2 F_j) and the event impulses, spread to the nodes with the face's shape functions. It
//   advances by Delta under that impulse divided by Delta, held constant over its step.
//   Momentum is therefore handed over exactly, step by step, at any rate.
// - Between two of its steps the DEM sees the surface predicted in time from the body's last
//   state: w(T + tau) = w + tau w' + tau^2/2 a, a = (w'(T) - w'(T - Delta)) / Delta. No force
//   lags: the load of a body step is the one the impactor felt over that same step, and the
//   predicted surface is off by O(Delta^3) in position, so the coupling is second order in
//   Delta (docs/coupling.md: measured).
#include "coupling/elastic_body.h"
#include "coupling/physical_scales.h"
#include "coupling/target.h"

namespace softimpact::coupling {

class ElasticTarget final : public Target {
public:
  // rate: DEM steps per step of the body (>= 1).
  ElasticTarget(ElasticBody& body, const PhysicalScales& scales, long rate = 1);

  std::string name() const override { return body_.name(); }
  void prepare(double dt) override;
  void move_surface(double t) override;
  void add_contact_forces(dem::ParticleSet& p, dem::StepContext v, const dem::ContactModel& model,
                          TargetStep& out) override;
  void take_impulses(const std::vector<dem::ImpulseCorrection>& events, const dem::ParticleSet& p,
                     double dt) override;
  TargetEnergy energy() const override;
  double impulse_taken() const override { return impulse_taken_; }
  long exchange_period() const override { return rate_; }
  // The exchange's state (the body's last motion and the predictor, the impulses gathered
  // since its last step) with the body's own.
  bool can_checkpoint() const override { return body_.can_checkpoint(); }
  void save_state(dem::StateWriter& w) const override;
  void restore_state(dem::StateReader& r) override;

  // Downward deflection of the face at the impact point at the body's last step, in r_moy.
  double centre_deflection() const;
  ElasticBody& body() { return body_; }
  const ElasticBody& body() const { return body_; }
  // Grain-steps at which a grain near the face's plane was beyond its edge (and so missed it).
  long grains_past_edge() const { return passed_edge_; }
  // The body's state for ParaView (ElasticBody::write_vtu) with the pressure on the face
  // averaged since the last snapshot, `span` DEM time units ago; then starts the next span.
  std::string write_snapshot(const std::string& dir, unsigned int counter, double span);

private:
  void pull_surface();
  void collect_samples(const dem::ParticleSet& p, double reach);
  // The step's contacts, to a body that answers within its step (ElasticBody).
  void pass_face_contacts(const dem::ParticleSet& p);

  ElasticBody& body_;
  PhysicalScales scales_;
  long rate_;
  InterfaceMesh mesh_; // in r_moy, from the impact point
  double dt_ = 0;
  long sub_steps_ = 0, body_steps_ = 0;
  bool initial_forces_ = true;
  // At the body's last step: displacement, velocity and the predictor's acceleration (DEM
  // units); at the DEM's current time: the predicted height and velocity.
  std::vector<double> u_, v_, a_, height_, velocity_;
  double height_top_ = 0, speed_max_ = 0;
  std::vector<double> force_prev_, force_, impulse_; // nodal, on the target, along +z
  std::vector<double> snapshot_impulse_;             // nodal, since the last snapshot
  std::vector<double> load_, v_old_;                 // scratch of the body's step
  double impulse_taken_ = 0;
  long passed_edge_ = 0;
  std::vector<dem::SurfaceSample> samples_;
  std::vector<dem::WallContact> scratch_;
  std::vector<FaceContact> face_contacts_;
};

} // namespace softimpact::coupling
