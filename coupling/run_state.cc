// Checkpoints of an impact run (impact_run.h): its loop, windows, stop rule, ledger, load map
// and target, with the DEM system's own state (dem/system_state.cc), as bits.
#include "coupling/elastic_target.h"
#include "coupling/impact_run.h"
#include "coupling/modal_plate.h"
#include "coupling/spring_mass.h"

#include <stdexcept>

namespace softimpact::coupling {

void WindowAverage::save_state(dem::StateWriter& w) const {
  w.section("windows");
  w.put(impulse_);
  w.put(carried_);
}

void WindowAverage::restore_state(dem::StateReader& r) {
  r.section("windows");
  r.get(impulse_);
  r.get(carried_);
}

void DissipationIntegral::save_state(dem::StateWriter& w) const {
  w.put(power_);
  w.put(value_);
}

void DissipationIntegral::restore_state(dem::StateReader& r) {
  r.get(power_);
  r.get(value_);
}

void StopRule::save_state(dem::StateWriter& w) const {
  w.put(quiet_);
  w.put(peak_window_);
}

void StopRule::restore_state(dem::StateReader& r) {
  r.get(quiet_);
  r.get(peak_window_);
}

void LoadMap::save_state(dem::StateWriter& w) const {
  w.section("load map");
  w.put<std::uint64_t>(ring_impulse_.size());
  for (std::size_t k = 0; k < ring_impulse_.size(); ++k) {
    w.put(ring_impulse_[k]);
    w.put(grid_impulse_[k]);
  }
  w.put(carried_);
}

void LoadMap::restore_state(dem::StateReader& r) {
  r.section("load map");
  const auto windows = r.get<std::uint64_t>();
  std::vector<std::vector<double>> rings, grid;
  for (std::uint64_t k = 0; k < windows; ++k) {
    rings.emplace_back();
    grid.emplace_back();
    r.get(rings.back());
    r.get(grid.back());
    if (rings.back().size() != static_cast<std::size_t>(p_.rings) ||
        grid.back().size() != static_cast<std::size_t>(p_.cells_per_side) * p_.cells_per_side)
      throw dem::StateError("the state's load map has another size than the scene's");
  }
  r.get(carried_);
  ring_impulse_ = std::move(rings);
  grid_impulse_ = std::move(grid);
}

void save_result(dem::StateWriter& w, const ImpactResult& r) {
  w.section("impact result");
  for (double v :
       {r.total_mass, r.incident_energy, r.peak_force, r.peak_time, r.t_max, r.first_contact,
        r.last_contact, r.contact_time, r.impulse, r.target_impulse, r.momentum_change,
        r.rebound_velocity, r.wall_seconds, r.particle_steps_per_second, r.ledger_max_error})
    w.put(v);
  w.put(r.window_time);
  w.put(r.window_force);
  w.put(r.ledger);
  w.put(r.step_force);
  w.put<std::int64_t>(r.steps);
  const dem::StabilityEstimate& s = r.stability;
  for (double v : {s.omega_max, s.critical_dt, s.single_contact_dt, s.omega_wall})
    w.put(v);
  w.put(s.limiting);
  w.put(static_cast<int>(r.stop));
  w.put<std::uint64_t>(r.neighbor_rebuilds);
  w.put<std::uint64_t>(r.memory_bytes);
}

ImpactResult restore_result(dem::StateReader& in) {
  in.section("impact result");
  ImpactResult r;
  for (double* v :
       {&r.total_mass, &r.incident_energy, &r.peak_force, &r.peak_time, &r.t_max, &r.first_contact,
        &r.last_contact, &r.contact_time, &r.impulse, &r.target_impulse, &r.momentum_change,
        &r.rebound_velocity, &r.wall_seconds, &r.particle_steps_per_second, &r.ledger_max_error})
    in.get(*v);
  in.get(r.window_time);
  in.get(r.window_force);
  in.get(r.ledger);
  in.get(r.step_force);
  r.steps = in.get<std::int64_t>();
  dem::StabilityEstimate& s = r.stability;
  for (double* v : {&s.omega_max, &s.critical_dt, &s.single_contact_dt, &s.omega_wall})
    in.get(*v);
  in.get(s.limiting);
  const int stop = in.get<int>();
  if (stop < 0 || stop > static_cast<int>(StopReason::max_steps))
    throw dem::StateError("the state's stop reason is not one");
  r.stop = static_cast<StopReason>(stop);
  r.neighbor_rebuilds = in.get<std::uint64_t>();
  r.memory_bytes = in.get<std::uint64_t>();
  if (r.window_time.size() != r.window_force.size())
    throw dem::StateError("the state's windows have times and forces of different counts");
  return r;
}

namespace {

// A vector restored over one of the same length (the body's or mesh's size, fixed by the scene).
void restore_sized(dem::StateReader& r, std::vector<double>& v, const char* what) {
  std::vector<double> saved;
  r.get(saved);
  if (saved.size() != v.size())
    throw dem::StateError(std::string("the state's ") + what + " has " +
                          std::to_string(saved.size()) + " values, this run's " +
                          std::to_string(v.size()));
  v = std::move(saved);
}

} // namespace

void SpringMass::save_state(dem::StateWriter& w) const {
  w.section("spring mass");
  w.put(k_);
  w.put(mass_);
  w.put(u_);
  w.put(v_);
  w.put(work_);
}

void SpringMass::restore_state(dem::StateReader& r) {
  r.section("spring mass");
  if (r.get<double>() != k_ || r.get<double>() != mass_)
    throw dem::StateError("the state is of another spring mass (stiffness or mass)");
  r.get(u_);
  r.get(v_);
  r.get(work_);
}

void ModalPlate::save_state(dem::StateWriter& w) const {
  w.section("modal plate");
  w.put(omega_);
  for (const std::vector<double>* v : {&q_, &q_dot_, &w_, &w_dot_, &quasi_static_, &load_})
    w.put(*v);
  for (double x : {work_, dissipated_, beta_, most_rho_})
    w.put(x);
  number_.save_state(w);
}

void ModalPlate::restore_state(dem::StateReader& r) {
  r.section("modal plate");
  std::vector<double> omega;
  r.get(omega);
  if (omega != omega_)
    throw dem::StateError("the state is of a modal plate with other modes");
  restore_sized(r, q_, "modal displacement");
  restore_sized(r, q_dot_, "modal velocity");
  restore_sized(r, w_, "face displacement");
  restore_sized(r, w_dot_, "face velocity");
  restore_sized(r, quasi_static_, "quasi-static deflection");
  restore_sized(r, load_, "face load");
  for (double* x : {&work_, &dissipated_, &beta_, &most_rho_})
    r.get(*x);
  number_.restore_state(r);
}

void ElasticTarget::save_state(dem::StateWriter& w) const {
  w.section("elastic target");
  w.put<std::int64_t>(rate_);
  w.put<std::int64_t>(sub_steps_);
  w.put<std::int64_t>(body_steps_);
  w.put<std::uint8_t>(initial_forces_);
  for (const std::vector<double>* v : {&u_, &v_, &a_, &force_prev_, &impulse_, &snapshot_impulse_})
    w.put(*v);
  w.put(impulse_taken_);
  w.put<std::int64_t>(passed_edge_);
  body_.save_state(w);
}

void ElasticTarget::restore_state(dem::StateReader& r) {
  r.section("elastic target");
  if (r.get<std::int64_t>() != rate_)
    throw dem::StateError("the state is of a run with another coupling rate");
  sub_steps_ = r.get<std::int64_t>();
  body_steps_ = r.get<std::int64_t>();
  initial_forces_ = r.get<std::uint8_t>() != 0;
  restore_sized(r, u_, "face displacement");
  restore_sized(r, v_, "face velocity");
  restore_sized(r, a_, "predictor");
  restore_sized(r, force_prev_, "face force");
  restore_sized(r, impulse_, "face impulse");
  r.get(snapshot_impulse_); // empty until the first body step
  r.get(impulse_taken_);
  passed_edge_ = r.get<std::int64_t>();
  body_.restore_state(r);
}

namespace {

// The parameters a state is bound to: a state of another run is refused, not continued.
void save_parameters(dem::StateWriter& w, const ImpactParameters& p, std::size_t grains) {
  w.section("impact parameters");
  for (double v : {p.speed, p.gap, p.dt, p.window, p.stop_after_release, p.stop_force_fraction})
    w.put(v);
  w.put<std::int64_t>(p.max_steps);
  w.put<std::uint64_t>(grains);
}

void check_parameters(dem::StateReader& r, const ImpactParameters& p, std::size_t grains) {
  r.section("impact parameters");
  const char* names[] = {"Run/Impact speed",
                         "Run/Gap",
                         "Run/Time step",
                         "Run/Force window",
                         "Run/Stop time after release",
                         "Run/Stop force fraction"};
  int k = 0;
  for (double v : {p.speed, p.gap, p.dt, p.window, p.stop_after_release, p.stop_force_fraction}) {
    const double saved = r.get<double>();
    if (saved != v)
      throw dem::StateError(std::string("the state is of a run with ") + names[k] + " = " +
                            std::to_string(saved) + ", this one's is " + std::to_string(v));
    ++k;
  }
  const auto steps = r.get<std::int64_t>();
  if (steps != p.max_steps)
    throw dem::StateError("the state is of a run with Run/Max steps = " + std::to_string(steps) +
                          ", this one's is " + std::to_string(p.max_steps));
  const auto saved = r.get<std::uint64_t>();
  if (saved != grains)
    throw dem::StateError("the state is of a bag of " + std::to_string(saved) +
                          " grains, this run's has " + std::to_string(grains));
}

} // namespace

void ImpactRun::save_state(dem::StateWriter& w) const {
  if (!target_.can_checkpoint())
    throw std::invalid_argument("the target '" + target_.name() +
                                "' cannot save its state for a checkpoint");
  const Loop& l = loop_;
  save_parameters(w, p_, sys_.particles.size());
  w.section("impact loop");
  w.put<std::int64_t>(l.n);
  for (double v : {l.e0, l.vz_before, l.expected, wall_seconds()})
    w.put(v);
  save_result(w, l.r);
  l.windows->save_state(w);
  l.dissipated.save_state(w);
  l.stop->save_state(w);
  sys_.save_state(w);
  w.section("target");
  target_.save_state(w);
  w.put<std::uint8_t>(load_map_ != nullptr);
  if (load_map_)
    load_map_->save_state(w);
}

void ImpactRun::restore_state(dem::StateReader& r) {
  if (!target_.can_checkpoint())
    throw std::invalid_argument("the target '" + target_.name() + "' cannot restore a checkpoint");
  Loop& l = loop_;
  check_parameters(r, p_, sys_.particles.size());
  r.section("impact loop");
  l.n = r.get<std::int64_t>();
  if (l.n < 0 || l.n > p_.max_steps) // a save after the last step is whole too
    throw dem::StateError("the state's step " + std::to_string(l.n) + " is outside the run (0 to " +
                          std::to_string(p_.max_steps) + ")");
  for (double* v : {&l.e0, &l.vz_before, &l.expected, &l.wall_before})
    r.get(*v);
  l.r = restore_result(r);
  if (l.r.ledger.empty() || l.r.step_force.size() != static_cast<std::size_t>(l.n) + 1)
    throw dem::StateError("the state's ledger or force history does not fit its step");
  l.windows.emplace(p_.window, p_.dt);
  l.windows->restore_state(r);
  l.dissipated.restore_state(r);
  l.stop.emplace(p_, l.windows->per_window(), l.windows->window());
  l.stop->restore_state(r);
  const std::size_t grains = sys_.particles.size();
  sys_.restore_state(r);
  if (sys_.particles.size() != grains)
    throw dem::StateError("the state's grains are not its bag's");
  r.section("target");
  target_.restore_state(r);
  const bool had_map = r.get<std::uint8_t>() != 0;
  if (had_map != (load_map_ != nullptr))
    throw dem::StateError("the state was saved with a load map this run has not, or without one");
  if (load_map_)
    load_map_->restore_state(r);
  l.started = true;
}

} // namespace softimpact::coupling
