#include "coupling/impact_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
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
  // The ledger samples the target where its own integrator has a state: at its steps.
  const long period = std::max(1L, target.exchange_period());
  check_every_ = (p.check_every + period - 1) / period * period;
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
  need(p.ledger_warning > 0 && p.ledger_warning <= p.ledger_limit,
       "the ledger's warning must be > 0 and at most its limit");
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
  check_exchange_rate();
  target_.prepare(p.dt);
}

void ImpactRun::check_exchange_rate() const {
  const long period = target_.exchange_period();
  if (period <= 1 || p_.allow_unstable_dt)
    return;
  // The exchange predicts the surface over the target's step Delta: measured stable while
  // Delta times the fastest grain-on-target contact frequency stays below about 1 (it
  // diverged at 1.1 on the two-degree-of-freedom case, docs/coupling.md); half that is allowed.
  const double omega = stability_.omega_wall;
  const double step = period * p_.dt;
  if (step * omega <= exchange_limit)
    return;
  std::ostringstream o;
  o << "Target/Coupling rate = " << period << " steps the target every " << period
    << " DEM steps (Delta = " << step
    << " T_c), but the exchange is stable only while Delta times the fastest grain-on-target "
       "contact frequency ("
    << omega << " / T_c) stays below " << exchange_limit << ": allowed Target/Coupling rate <= "
    << std::max(1L, static_cast<long>(exchange_limit / (omega * p_.dt)))
    << " (or Run/Allow unstable time step = true, to study the failure)";
  throw std::invalid_argument(o.str());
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
  const TargetEnergy e = target_.energy();
  LedgerSample s{t,
                 dem::kinetic_energy(sys_.particles),
                 sys_.last_contacts().elastic_energy,
                 sys_.last_joints().elastic_energy,
                 target_step_.tally.elastic_energy,
                 dissipated + e.dissipated};
  s.target_kinetic = e.kinetic;
  s.target_strain = e.strain;
  s.target_work = e.work_received;
  return s;
}

void ImpactRun::blow_up(long step, double t, const std::string& what) const {
  std::ostringstream o;
  o << "the run diverged at step " << step << " (t = " << t << "): " << what << ". Time step "
    << p_.dt << ", estimated critical step " << stability_.critical_dt
    << (p_.dt > stability_.critical_dt ? " (exceeded: reduce the time step)" : "");
  throw BlowUpError(o.str());
}

StopRule::StopRule(const ImpactParameters& p, long per_window, double window)
    : stop_after_(p.stop_after_release), fraction_(p.stop_force_fraction), per_window_(per_window),
      // Whole windows: this many quiet ones in a row span Delta T_arret.
      quiet_needed_(
          std::max(1L, static_cast<long>(std::ceil(p.stop_after_release / window - 1e-9)))) {}

bool StopRule::done(long n, double t, const WindowAverage& windows, double first_contact,
                    double last_contact, StopReason& why) {
  bool unloaded = false;
  if (fraction_ > 0 && n % per_window_ == 0 && first_contact >= 0) {
    const double F = windows.force(windows.size() - 1);
    peak_window_ = std::max(peak_window_, F);
    // A pulling target load (the law as written lets the dashpot pull) is load too.
    quiet_ = std::abs(F) <= fraction_ * peak_window_ ? quiet_ + 1 : 0;
    unloaded = peak_window_ > 0 && quiet_ >= quiet_needed_;
  }
  const bool released = first_contact >= 0 && t - last_contact >= stop_after_;
  if (released || unloaded)
    why = released ? StopReason::released : StopReason::unloaded;
  return released || unloaded;
}

ImpactRun::StepLoad ImpactRun::step(long n) {
  const double dt = p_.dt;
  dem::ParticleSet& q = sys_.particles;
  try {
    sys_.step(dt, [&](dem::ForceTally&) {
      target_.move_surface(n * dt);
      target_.add_contact_forces(q, sys_.step_context(), sys_.model, target_step_);
    });
  } catch (const BlowUpError&) {
    throw;
  } catch (const dem::Diverged& e) { // the contact search met a non-finite position
    blow_up(n, n * dt, e.what());
  }
  target_.take_impulses(sys_.events().impulses, q, dt);
  // A step past the stable range (allowed to study it) can put a contact at a non-finite
  // place within one step, before the periodic check: nothing non-finite reaches the map.
  for (const ContactRecord& c : target_step_.contacts)
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.fz))
      blow_up(n, n * dt, "a contact with the target is at a non-finite place or force");
  // Impulse of target contacts that opened or closed inside the step (forces.h): part of
  // what the target received, spread as a force over the step.
  double event_impulse = 0;
  for (const dem::ImpulseCorrection& c : sys_.events().impulses)
    if (c.j == dem::boundary_index) {
      if (!std::isfinite(c.jz) || !std::isfinite(q.x[c.i]) || !std::isfinite(q.y[c.i]))
        blow_up(n, n * dt, "a grain's impulse on the target is non-finite");
      event_impulse += c.jz;
      if (load_map_)
        load_map_->add_impulse(n, q.x[c.i], q.y[c.i], c.jz);
    }
  return {target_step_.normal_force, event_impulse};
}

double ledger_error(const ImpactResult& r, const LedgerSample& s) {
  // One reference for every command: the incident energy (docs/reliability.md).
  const double e0 = r.ledger.front().total();
  const double reference = r.incident_energy > 0 ? r.incident_energy : e0;
  return std::abs(s.total() - e0) / reference;
}

std::string ledger_drift(const ImpactResult& r, double bound) {
  if (!(r.ledger_max_error > bound))
    return "";
  const auto past = std::find_if(r.ledger.begin(), r.ledger.end(),
                                 [&](const LedgerSample& s) { return ledger_error(r, s) > bound; });
  std::ostringstream o;
  o << "the energy ledger drifted by " << std::setprecision(3) << r.ledger_max_error
    << " of the incident energy, past " << bound
    << " (Run/Ledger warning) from t = " << (past == r.ledger.end() ? r.ledger.back().t : past->t)
    << " T_c: the run made or lost that much energy that its model does not, and its forces are "
       "not to be trusted to that order (a time step long for the contacts' stiffness or damping, "
       "whose error falls by 4 when Run/Time step halves, or grains stiff against a face that "
       "answers without inertia within a step; docs/reliability.md)";
  return o.str();
}

void ImpactRun::record(ImpactResult& r, const LedgerSample& s) {
  r.ledger.push_back(s);
  r.ledger_max_error = std::max(r.ledger_max_error, ledger_error(r, s));
}

void ImpactRun::check(long n, double t, double e0, ImpactResult& r) const {
  const dem::ParticleSet& q = sys_.particles;
  const long bad = dem::find_non_finite(q);
  if (bad >= 0)
    blow_up(n, t, "particle " + std::to_string(bad) + " has a non-finite position or velocity");
  const LedgerSample s = r.ledger.back();
  if (!std::isfinite(s.total()))
    blow_up(n, t, "the energy ledger is not finite (the target's state diverged)");
  // Measured against the larger of the incident and initial energies: a bag nearly at rest
  // carries more energy in its grains than it brings, and its integrators err on that.
  const double off = std::abs(s.total() - e0) / std::max(r.incident_energy, std::abs(e0));
  if (off > p_.ledger_limit) {
    const std::size_t i = dem::fastest_particle(q);
    std::ostringstream o;
    o << "the energy ledger is off by " << off
      << " of the run's energy (the larger of the incident and the initial total), past "
         "Run/Ledger limit = "
      << p_.ledger_limit << " (" << ledger_error(r, s)
      << " of the incident energy); fastest particle " << i << " at speed "
      << std::sqrt(q.vx[i] * q.vx[i] + q.vy[i] * q.vy[i] + q.vz[i] * q.vz[i]);
    blow_up(n, t, o.str());
  }
}

void ImpactRun::finish(ImpactResult& r, const WindowAverage& windows, double vz_before,
                       double dissipated) const {
  const dem::ParticleSet& q = sys_.particles;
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
  r.target_impulse = target_.impulse_taken();
  record(r, sample(r.steps * p_.dt, dissipated));
  r.neighbor_rebuilds = sys_.neighbors.rebuild_count();
  r.memory_bytes = sys_.memory_bytes();
}

double ImpactRun::wall_seconds() const {
  using clock = std::chrono::steady_clock;
  const double now = std::chrono::duration<double>(clock::now().time_since_epoch()).count();
  return loop_.wall_before + (now - started_at_);
}

// Places and launches the bag, and takes the forces and the ledger's first sample at t = 0.
void ImpactRun::start() {
  Loop& l = loop_;
  ImpactResult& r = l.r;
  r.stability = stability_;
  dem::ParticleSet& q = sys_.particles;
  place_and_launch();
  r.total_mass = dem::total_mass(q);
  r.incident_energy = 0.5 * r.total_mass * p_.speed * p_.speed;
  l.vz_before = dem::momentum(q).z / r.total_mass;
  l.windows.emplace(p_.window, p_.dt);
  sys_.initialise_forces();
  target_.add_contact_forces(q, sys_.step_context(), sys_.model, target_step_);
  l.dissipated = DissipationIntegral(sys_.last_contacts().dissipated_power +
                                     target_step_.tally.dissipated_power);
  const LedgerSample first = sample(0, 0);
  l.e0 = first.total();
  r.ledger.push_back(first);
  r.step_force.push_back(target_step_.normal_force);
  l.windows->add(0, target_step_.normal_force);
  if (load_map_)
    load_map_->add(0, target_step_.contacts);
  l.expected = expected_steps(p_, bag_radius_);
  l.stop.emplace(p_, l.windows->per_window(), l.windows->window());
  l.started = true;
}

ImpactResult ImpactRun::run() {
  using clock = std::chrono::steady_clock;
  started_at_ = std::chrono::duration<double>(clock::now().time_since_epoch()).count();
  if (!loop_.started)
    start();
  Loop& l = loop_;
  ImpactResult& r = l.r;
  WindowAverage& windows = *l.windows;
  const double dt = p_.dt;
  for (long n = l.n + 1; n <= p_.max_steps; ++n) {
    const StepLoad load = step(n);
    const double f = load.force + load.event_impulse / dt; // the events spread over the step
    const double t = n * dt;
    l.dissipated.add(dt,
                     sys_.last_contacts().dissipated_power + target_step_.tally.dissipated_power,
                     sys_.events().dissipated_energy);
    windows.add(n, load.force, load.event_impulse);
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
    if (n % check_every_ == 0) {
      const bool warned = r.ledger_max_error > p_.ledger_warning;
      record(r, sample(t, l.dissipated.value()));
      check(n, t, l.e0, r);
      if (!warned && warning_ && r.ledger_max_error > p_.ledger_warning)
        warning_(ledger_drift(r, p_.ledger_warning));
      if (progress_)
        progress_({n, t, f, l.expected});
    }
    if (r.first_contact >= 0 && target_step_.contacts.empty() && t - r.last_contact < dt * 1.5)
      l.expected = std::min<double>(p_.max_steps, n + p_.stop_after_release / dt);
    l.n = n;
    if (l.stop->done(n, t, windows, r.first_contact, r.last_contact, r.stop))
      break;
    if (between_steps_)
      between_steps_(n);
  }
  r.steps = l.n;
  finish(r, windows, l.vz_before, l.dissipated.value());
  r.wall_seconds = wall_seconds();
  r.particle_steps_per_second =
      r.wall_seconds > 0 ? sys_.particles.size() * double(r.steps) / r.wall_seconds : 0;
  return r;
}

double expected_steps(const ImpactParameters& p, double bag_radius) {
  if (p.speed <= 0)
    return static_cast<double>(p.max_steps); // the bag never arrives: the cap ends the run
  const double approach = (p.gap - 0.5) / p.speed;
  const double contact_guess = 2.0 * bag_radius / p.speed;
  return std::min<double>(p.max_steps,
                          std::ceil((approach + contact_guess + p.stop_after_release) / p.dt));
}

} // namespace softimpact::coupling
