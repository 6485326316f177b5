// An external structural code plugs into SoftImpact through the public elastic-body interface
// (coupling/elastic_body.h): here the "code" is a one-degree-of-freedom oscillator of the
// user's own, a plane on a spring and a mass advanced by velocity Verlet. A grain of glass
// strikes it through the library's exchange (coupling::ElasticTarget), and the same impact on
// the built-in spring-mass rung (integrated exactly) is the reference: both must give the same
// peak force and impulse to within the Verlet step's error, O((omega dt)^2).
#include "coupling/elastic_body.h"
#include "coupling/elastic_target.h"
#include "coupling/impact_run.h"
#include "coupling/physical_scales.h"
#include "coupling/spring_mass.h"
#include "dem/system.h"

#include <cmath>
#include <cstdio>

using namespace softimpact;

namespace {

// The user's structure: SI units, one node that carries the whole face.
class VerletOscillator final : public coupling::ElasticBody {
public:
  VerletOscillator(double stiffness, double mass) : k_(stiffness), m_(mass) {}
  std::string name() const override { return "the user's oscillator"; }
  const coupling::InterfaceMesh& interface() const override { return face_; }
  void advance(double dt, const std::vector<double>& nodal_force) override {
    const double f = nodal_force.at(0), u_old = u_;
    v_ += 0.5 * dt * (f - k_ * u_) / m_;
    u_ += dt * v_;
    v_ += 0.5 * dt * (f - k_ * u_) / m_;
    work_ += f * (u_ - u_old);
  }
  void surface(std::vector<double>& w, std::vector<double>& w_dot) const override {
    w.assign(1, u_);
    w_dot.assign(1, v_);
  }
  double kinetic_energy() const override { return 0.5 * m_ * v_ * v_; }
  double strain_energy() const override { return 0.5 * k_ * u_ * u_; }
  double work_received() const override { return work_; }
  double stable_step() const override { return 2.0 / std::sqrt(k_ / m_); }
  double mass() const override { return m_; }

private:
  coupling::InterfaceMesh face_; // one node of weight 1 everywhere
  double k_, m_, u_ = 0, v_ = 0, work_ = 0;
};

// One glass bead (r = 1 mm, 2500 kg/m^3: T_c = 1 us) at 20 m/s on `body`.
coupling::ImpactResult strike(coupling::ElasticBody& body) {
  const coupling::PhysicalScales units = coupling::glass_bead_scales();
  dem::DemSystem grain;
  grain.particles.add(0, 0, 0, 1.0, 1.0, 1.0); // r_moy, M_moy, K_moy
  grain.model.alpha = 0.01;
  coupling::ElasticTarget target(body, units);
  coupling::ImpactParameters p;
  p.speed = 20.0 / units.velocity();
  p.dt = 0.01;
  p.gap = 0.1;
  p.window = 1.0;
  p.stop_after_release = 5.0;
  coupling::ImpactRun run(grain, target, p, 1.0);
  return run.run();
}

} // namespace

int main() {
  // A structure ten times as heavy as the grain and half as stiff as its contact: its peak is
  // about a tenth below the rigid plane's, v0 sqrt(K M) = 209 N, so a wrong mass, stiffness or
  // sign in the user's body shows at once.
  const coupling::PhysicalScales u = coupling::glass_bead_scales();
  const double k = 0.5 * u.stiffness, m = 10 * u.mass;
  VerletOscillator own(k, m);
  coupling::SpringMass rung(k, m);
  const coupling::ImpactResult a = strike(own), b = strike(rung);
  const double omega_dt = std::sqrt(k / m) * 0.01 * u.time();
  std::printf("peak force: the user's oscillator %.8g N, the spring-mass rung %.8g N\n",
              a.peak_force * u.force(), b.peak_force * u.force());
  std::printf("impulse: %.8g against %.8g N s; omega dt = %.3g\n", a.impulse * u.force() * u.time(),
              b.impulse * u.force() * u.time(), omega_dt);
  // Velocity Verlet's phase error over the contact is of order (omega dt)^2; 1e-4 is a
  // hundred times that, and far below what a wrong mass, stiffness or sign would give.
  const double tolerance = 1e-4;
  const bool ok = std::abs(a.peak_force / b.peak_force - 1) < tolerance &&
                  std::abs(a.impulse / b.impulse - 1) < tolerance;
  std::printf("%s\n", ok ? "own_oscillator: the user's body meets the spring-mass rung"
                         : "own_oscillator: FAILED");
  return ok ? 0 : 1;
}
