#include "coupling/elastic_target.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace softimpact::coupling {

ElasticTarget::ElasticTarget(ElasticBody& body, const PhysicalScales& scales, long rate)
    : body_(body), scales_(scales), rate_(rate),
      mesh_(body.interface().rescaled(0.0, 0.0, 1.0 / scales.length)) {
  if (!scales.active())
    throw std::invalid_argument("a deformable target needs the physical units of the scene "
                                "(Units: Length, Mass, Stiffness > 0)");
  if (rate < 1)
    throw std::invalid_argument("the coupling rate must be >= 1 DEM step per target step");
  const std::size_t n = mesh_.size();
  force_prev_.assign(n, 0.0);
  force_.assign(n, 0.0);
  impulse_.assign(n, 0.0);
  a_.assign(n, 0.0);
}

void ElasticTarget::prepare(double dt) {
  dt_ = dt;
  const double step = rate_ * dt * scales_.time(), limit = body_.stable_step();
  if (step > limit) {
    std::ostringstream o;
    o << "the target's step (coupling rate " << rate_ << " x " << dt << " T_c = " << step
      << " s) exceeds the stable step of " << body_.name() << " (" << limit << " s): use ";
    const long most = static_cast<long>(limit / (dt * scales_.time()));
    if (most >= 1)
      o << "a coupling rate <= " << most;
    else
      o << "a time step <= " << limit / scales_.time()
        << " T_c (a scene's run cuts it for a plate on auto: coupling::stepped_for)";
    o << " or an unconditionally stable method";
    throw std::invalid_argument(o.str());
  }
  pull_surface();
  std::fill(a_.begin(), a_.end(), 0.0);
  move_surface(0.0);
  initial_forces_ = true;
}

void ElasticTarget::pull_surface() {
  std::vector<double> w, w_dot;
  body_.surface(w, w_dot);
  const double to_length = 1.0 / scales_.length, to_speed = 1.0 / scales_.velocity();
  u_.resize(w.size());
  v_.resize(w.size());
  for (std::size_t k = 0; k < w.size(); ++k) {
    u_[k] = w[k] * to_length;
    v_[k] = w_dot[k] * to_speed;
  }
}

void ElasticTarget::move_surface(double t) {
  const double tau = t - body_steps_ * rate_ * dt_;
  const std::size_t n = u_.size();
  height_.resize(n);
  velocity_.resize(n);
  double top = -INFINITY, bottom = INFINITY, speed = 0;
  for (std::size_t k = 0; k < n; ++k) {
    height_[k] = u_[k] + tau * (v_[k] + 0.5 * tau * a_[k]);
    velocity_[k] = v_[k] + tau * a_[k];
    top = std::max(top, height_[k]);
    bottom = std::min(bottom, height_[k]);
    speed = std::max(speed, std::abs(velocity_[k]));
  }
  // A biquadratic interpolant stays within 1.5625 times the nodal range (its Lebesgue
  // constant), so no grain above this can touch the face.
  height_top_ = top + 0.5625 * (top - bottom);
  speed_max_ = 1.5625 * speed;
}

void ElasticTarget::collect_samples(const dem::ParticleSet& p, double reach) {
  samples_.clear();
  const double cut = height_top_ + reach;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.z[i] - p.radius[i] >= cut)
      continue;
    // A grain whose centre is beyond the face's edge (one thrown out of the bag) passes the
    // plate by: it never touches the face.
    if (!mesh_.contains(p.x[i], p.y[i])) {
      ++passed_edge_;
      continue;
    }
    const InterfaceMesh::Stencil s = mesh_.stencil(p.x[i], p.y[i]);
    double h = 0, w = 0;
    for (int k = 0; k < s.size; ++k) {
      h += s.weight[k] * height_[s.node[k]];
      w += s.weight[k] * velocity_[s.node[k]];
    }
    samples_.push_back({static_cast<std::uint32_t>(i), h, w});
  }
}

void ElasticTarget::add_contact_forces(dem::ParticleSet& p, dem::StepContext v,
                                       const dem::ContactModel& model, TargetStep& out) {
  collect_samples(p, (v.max_speed + speed_max_) * v.dt);
  scratch_.clear();
  out.tally = dem::add_surface_forces(p, v, samples_, speed_max_, model, &scratch_);
  out.contacts.clear();
  out.normal_force = 0;
  std::fill(force_.begin(), force_.end(), 0.0);
  std::size_t s = 0;
  for (const dem::WallContact& c : scratch_) {
    while (samples_[s].grain != c.particle)
      ++s; // contacts come in the samples' order
    const std::uint32_t i = c.particle;
    out.normal_force += c.force;
    out.contacts.push_back({i, p.x[i], p.y[i], samples_[s].height, 0.0, 0.0, -c.force});
    mesh_.spread(p.x[i], p.y[i], -c.force, force_);
  }
  if (initial_forces_) {
    force_prev_ = force_;
    initial_forces_ = false;
  }
}

void ElasticTarget::take_impulses(const std::vector<dem::ImpulseCorrection>& events,
                                  const dem::ParticleSet& p, double dt) {
  double taken = 0;
  for (std::size_t k = 0; k < impulse_.size(); ++k) {
    const double j = 0.5 * dt * (force_prev_[k] + force_[k]);
    impulse_[k] += j;
    taken += j;
  }
  for (const dem::ImpulseCorrection& c : events)
    if (c.j == dem::boundary_index) {
      mesh_.spread(p.x[c.i], p.y[c.i], -c.jz, impulse_);
      taken -= c.jz;
    }
  impulse_taken_ -= taken;
  force_prev_ = force_;
  if (++sub_steps_ < rate_)
    return;
  // The body's step: the impulse as a force held over it, in N.
  const double step = rate_ * dt;
  load_.resize(impulse_.size());
  const double to_newton = scales_.force() / step;
  snapshot_impulse_.resize(impulse_.size(), 0.0);
  for (std::size_t k = 0; k < load_.size(); ++k) {
    load_[k] = impulse_[k] * to_newton;
    snapshot_impulse_[k] += impulse_[k];
  }
  if (body_.answers_within_a_step())
    pass_face_contacts(p);
  body_.advance(step * scales_.time(), load_);
  v_old_ = v_;
  pull_surface();
  for (std::size_t k = 0; k < a_.size(); ++k)
    a_[k] = (v_[k] - v_old_[k]) / step;
  std::fill(impulse_.begin(), impulse_.end(), 0.0);
  sub_steps_ = 0;
  ++body_steps_;
}

void ElasticTarget::pass_face_contacts(const dem::ParticleSet& p) {
  face_contacts_.clear();
  for (const dem::WallContact& c : scratch_) {
    const std::uint32_t i = c.particle;
    face_contacts_.push_back(
        {p.x[i] * scales_.length, p.y[i] * scales_.length, p.stiffness[i] * scales_.stiffness});
  }
  body_.take_face_contacts(face_contacts_);
}

TargetEnergy ElasticTarget::energy() const {
  const double e = 1.0 / scales_.energy();
  return {body_.kinetic_energy() * e, body_.strain_energy() * e, body_.work_received() * e,
          body_.dissipated_energy() * e};
}

std::string ElasticTarget::write_snapshot(const std::string& dir, unsigned int counter,
                                          double span) {
  // The face in metres, its nodal impulses in N s: the window's pressure in Pa.
  const std::vector<double> area = body_.interface().nodal_areas();
  std::vector<double> pressure(area.size(), 0.0);
  snapshot_impulse_.resize(area.size(), 0.0);
  const double to_newton = scales_.force() / span;
  for (std::size_t k = 0; k < area.size(); ++k)
    if (area[k] > 0)
      pressure[k] = snapshot_impulse_[k] * to_newton / area[k];
  std::fill(snapshot_impulse_.begin(), snapshot_impulse_.end(), 0.0);
  return body_.write_vtu(dir, counter, pressure);
}

double ElasticTarget::centre_deflection() const {
  return -mesh_.interpolate(u_, 0.0, 0.0);
}

} // namespace softimpact::coupling
