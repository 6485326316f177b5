#include "coupling/impact_run.h"

#include <chrono>
#include <cmath>
#include <sstream>

namespace softimpact::coupling {

const char* to_string(StopReason r) {
  switch (r) {
  case StopReason::released:
    return "released";
  case StopReason::unloaded:
    return "unloaded";
  case StopReason::max_steps:
    break;
  }
  return "max_steps";
}

ImpactRun::ImpactRun(dem::DemSystem& system, Target& target, const ImpactParameters& p,
                     double bag_radius)
    : sys_(system), target_(target), p_(p), bag_radius_(bag_radius) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok)
      throw std::invalid_argument(what);
  };
  need(p.dt > 0 && std::isfinite(p.dt), "time step must be > 0");
  need(p.speed >= 0, "impact speed must be >= 0");
  need(p.stop_after_release > 0, "stop time after release must be > 0");
  need(p.stop_force_fraction >= 0 && p.stop_force_fraction < 1,
       "stop force fraction must be in [0, 1)");
  need(p.max_steps > 0, "max steps must be > 0");
  need(p.check_every > 0, "check interval must be > 0");
  need(sys_.particles.size() > 0, "the impactor has no particle");
  steps_per_window(p.window, p.dt); // throws with a clear message
  stability_ =
      dem::estimate_critical_time_step(sys_.particles, sys_.joints, target.has_contact_stiffness());
  if (p.dt > stability_.critical_dt && !p.allow_unstable_dt) {
    std::ostringstream o;
    o << "time step " << p.dt << " exceeds the estimated critical step " << stability_.critical_dt
      << " (2 / omega_max, omega_max bounded for " << stability_.limiting
      << "); use a step <= " << stability_.critical_dt
      << " or allow it explicitly (Allow unstable time step = true) to study the failure";
    throw std::invalid_argument(o.str());
  }
}

void ImpactRun::place_and_launch() {
  dem::ParticleSet& q = sys_.particles;
  const double h0 = bag_radius_ + p_.gap;
  for (std::size_t i = 0; i < q.size(); ++i) {
    q.z[i] += h0;
    q.vx[i] = 0;
    q.vy[i] = 0;
    q.vz[i] = -p_.speed;
  }
}

LedgerSample ImpactRun::sample(double t, double dissipated) const {
  return {t,
          dem::kinetic_energy(sys_.particles),
          sys_.last_contacts().elastic_energy,
          sys_.last_joints().elastic_energy,
          target_step_.tally.elastic_energy,
          dissipated};
}

void ImpactRun::blow_up(long step, double t, const std::string& what) const {
  std::ostringstream o;
  o << "the run diverged at step " << step << " (t = " << t << "): " << what << ". Time step "
    << p_.dt << ", estimated critical step " << stability_.critical_dt
    << (p_.dt > stability_.critical_dt ? " (exceeded: reduce the time step)" : "");
  throw BlowUpError(o.str());
}

ImpactResult ImpactRun::run() {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  ImpactResult r;
  r.stability = stability_;
  dem::ParticleSet& q = sys_.particles;
  place_and_launch();
  r.total_mass = dem::total_mass(q);
  r.incident_energy = 0.5 * r.total_mass * p_.speed * p_.speed;
  const double vz_before = dem::momentum(q).z / r.total_mass;

  WindowAverage windows(p_.window, p_.dt);
  const double dt = p_.dt;
  sys_.initialise_forces();
  target_.add_contact_forces(q, sys_.dashpot_velocities(), sys_.model, target_step_);
  double power = sys_.last_contacts().dissipated_power + target_step_.tally.dissipated_power;
  double dissipated = 0;
  const LedgerSample first = sample(0, 0);
  const double e0 = first.total();
  r.ledger.push_back(first);
  r.step_force.push_back(target_step_.normal_force);

  // Rough length of the run for the progress display: the approach, a contact of a few bag
  // radii of travel, and the wait after release.
  const double approach = p_.speed > 0 ? (p_.gap - 0.5) / p_.speed : 0;
  const double contact_guess = p_.speed > 0 ? 2.0 * bag_radius_ / p_.speed : 0;
  double expected =
      std::min<double>(p_.max_steps, (approach + contact_guess + p_.stop_after_release) / dt);

  // The unloaded rule looks at whole windows: this many quiet ones in a row span Delta T_arret.
  const long quiet_needed =
      std::max(1L, static_cast<long>(std::ceil(p_.stop_after_release / windows.window() - 1e-9)));
  long quiet_windows = 0;
  double peak_window = 0;
  long n = 0;
  for (n = 1; n <= p_.max_steps; ++n) {
    try {
      sys_.begin_step(dt);
    } catch (const std::runtime_error& e) { // the contact search met a non-finite position
      blow_up(n, n * dt, e.what());
    }
    sys_.compute_internal_forces();
    target_.add_contact_forces(q, sys_.dashpot_velocities(), sys_.model, target_step_);
    sys_.end_step(dt);
    target_.advance(dt);

    const double t = n * dt;
    // Impulse of target contacts that opened or closed inside the step (forces.h): part of
    // what the target received, spread as a force over the step.
    double event_impulse = 0;
    for (const dem::ImpulseCorrection& c : sys_.events().impulses)
      if (c.j == dem::wall_index) {
        event_impulse += c.jz;
        if (load_map_)
          load_map_->add_impulse(n, q.x[c.i], q.y[c.i], c.jz);
      }
    const double f = target_step_.normal_force + event_impulse / dt;
    const double next_power =
        sys_.last_contacts().dissipated_power + target_step_.tally.dissipated_power;
    dissipated += 0.5 * dt * (power + next_power) + sys_.events().dissipated_energy;
    power = next_power;
    windows.add(n, f);
    r.step_force.push_back(f);
    r.impulse += dt * f;
    if (load_map_)
      load_map_->add(n, target_step_.contacts);
    if (observer_)
      observer_(n, target_step_);
    if (!target_step_.contacts.empty()) {
      if (r.first_contact < 0)
        r.first_contact = t;
      r.last_contact = t;
    }

    if (n % p_.check_every == 0) {
      const long bad = dem::find_non_finite(q);
      if (bad >= 0)
        blow_up(n, t, "particle " + std::to_string(bad) + " has a non-finite position or velocity");
      const LedgerSample s = sample(t, dissipated);
      r.ledger.push_back(s);
      const double err = std::abs(s.total() - e0) / e0;
      r.ledger_max_error = std::max(r.ledger_max_error, err);
      if (s.total() > e0 * (1.0 + p_.energy_growth_limit)) {
        const std::size_t i = dem::fastest_particle(q);
        std::ostringstream o;
        o << "total energy grew to " << s.total() / e0 << " times its initial value; fastest "
          << "particle " << i << " at speed "
          << std::sqrt(q.vx[i] * q.vx[i] + q.vy[i] * q.vy[i] + q.vz[i] * q.vz[i]);
        blow_up(n, t, o.str());
      }
      if (progress_)
        progress_({n, t, f, r.first_contact >= 0 && t - r.last_contact < p_.stop_after_release,
                   expected});
    }
    bool unloaded = false;
    if (p_.stop_force_fraction > 0 && n % windows.per_window() == 0 && r.first_contact >= 0) {
      const double F = windows.force(windows.size() - 1);
      peak_window = std::max(peak_window, F);
      // A pulling target load (the law as written lets the dashpot pull) is load too.
      quiet_windows = std::abs(F) <= p_.stop_force_fraction * peak_window ? quiet_windows + 1 : 0;
      unloaded = peak_window > 0 && quiet_windows >= quiet_needed;
    }
    const bool released = r.first_contact >= 0 && t - r.last_contact >= p_.stop_after_release;
    if (r.first_contact >= 0 && target_step_.contacts.empty() && t - r.last_contact < dt * 1.5)
      expected = std::min<double>(p_.max_steps, n + p_.stop_after_release / dt);
    if (released || unloaded) {
      r.stop = released ? StopReason::released : StopReason::unloaded;
      break;
    }
  }
  r.steps = std::min(n, p_.max_steps);

  for (std::size_t k = 0; k < windows.size(); ++k) {
    r.window_time.push_back(windows.time(k));
    r.window_force.push_back(windows.force(k));
    if (windows.force(k) > r.peak_force) {
      r.peak_force = windows.force(k);
      r.peak_time = windows.time(k);
    }
  }
  if (r.first_contact >= 0) {
    r.contact_time = r.last_contact - r.first_contact;
    r.t_max = r.peak_time - r.first_contact;
  }
  const double vz_after = dem::momentum(q).z / r.total_mass;
  r.momentum_change = r.total_mass * (vz_after - vz_before);
  r.rebound_velocity = vz_after;
  const LedgerSample last = sample(r.steps * dt, dissipated);
  r.ledger.push_back(last);
  r.ledger_max_error = std::max(r.ledger_max_error, std::abs(last.total() - e0) / e0);
  r.wall_seconds = std::chrono::duration<double>(clock::now() - start).count();
  r.particle_steps_per_second =
      r.wall_seconds > 0 ? q.size() * double(r.steps) / r.wall_seconds : 0;
  r.neighbor_rebuilds = sys_.neighbors.rebuild_count();
  r.memory_bytes = sys_.memory_bytes();
  return r;
}

} // namespace softimpact::coupling
