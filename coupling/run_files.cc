#include "coupling/run_files.h"

#include "dem/io.h"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace softimpact::coupling {

void write_force_csv(const std::string& path, const coupling::ImpactResult& r) {
  dem::write_atomically(path, [&](std::ostream& o) {
    o << "t,F\n" << std::setprecision(12);
    for (std::size_t k = 0; k < r.window_time.size(); ++k)
      o << r.window_time[k] << ',' << r.window_force[k] << '\n';
  });
}

void write_energy_csv(const std::string& path, const coupling::ImpactResult& r) {
  dem::write_atomically(path, [&](std::ostream& o) {
    o << "t,kinetic,contact_elastic,joint_elastic,target_elastic,dissipated,target_kinetic,"
         "target_strain,target_work,total\n"
      << std::setprecision(12);
    for (const auto& l : r.ledger)
      o << l.t << ',' << l.kinetic << ',' << l.contact_elastic << ',' << l.joint_elastic << ','
        << l.target_elastic << ',' << l.dissipated << ',' << l.target_kinetic << ','
        << l.target_strain << ',' << l.target_work << ',' << l.total() << '\n';
  });
}

void write_deflection_csv(const std::string& path,
                          const std::vector<std::array<double, 2>>& deflection,
                          const PhysicalScales& u) {
  dem::write_atomically(path, [&](std::ostream& o) {
    o << "t,w,t_s,w_m\n" << std::setprecision(10);
    for (const auto& d : deflection)
      o << d[0] << ',' << d[1] << ',' << d[0] * u.time() << ',' << d[1] * u.length << '\n';
  });
}

void write_summary_csv(const std::string& path, const std::vector<SummaryRow>& rows) {
  dem::write_atomically(path, [&](std::ostream& o) {
    o << "test,R,v0,alpha,n_particles,n_envelope,n_joints,M_T,E_incident,peak_force,t_max,"
         "contact_time,impulse,target_impulse,momentum_change,rebound_velocity,ledger_error,steps,"
         "wall_seconds\n"
      << std::setprecision(10);
    for (const SummaryRow& w : rows) {
      const auto& r = w.result;
      o << w.test << ',' << w.radius << ',' << w.speed << ',' << w.alpha << ',' << w.particles
        << ',' << w.envelope << ',' << w.joints << ',' << r.total_mass << ',' << r.incident_energy
        << ',' << r.peak_force << ',' << r.t_max << ',' << r.contact_time << ',' << r.impulse
        << ',';
      if (std::isfinite(r.target_impulse)) // the rigid plane keeps no account: left empty
        o << r.target_impulse;
      o << ',' << r.momentum_change << ',' << r.rebound_velocity << ',' << r.ledger_max_error << ','
        << r.steps << ',' << std::setprecision(4) << r.wall_seconds << std::setprecision(10)
        << '\n';
    }
  });
}

void print_summary(const SummaryRow& w, const PhysicalScales& u) {
  const auto& r = w.result;
  std::ostringstream o;
  o << std::setprecision(6);
  o << "  bag: R = " << w.radius << ", " << w.particles << " grains (" << w.envelope
    << " in the envelope, " << w.joints << " joints), M_T = " << r.total_mass
    << ", E_incident = " << r.incident_energy << "\n";
  o << "  peak force " << r.peak_force << " at t_k = " << r.peak_time << " (t_max = " << r.t_max
    << " after first contact at " << r.first_contact << "), contact time " << r.contact_time
    << "\n";
  o << "  impulse " << r.impulse << " (momentum change " << r.momentum_change
    << "), rebound velocity " << r.rebound_velocity << ", energy ledger closes to "
    << r.ledger_max_error << " of E_incident\n";
  o << "  " << r.steps << " steps (" << to_string(r.stop) << ") in " << r.wall_seconds << " s, "
    << r.particle_steps_per_second / 1e6 << " million particle-steps/s, critical dt estimate "
    << r.stability.critical_dt << "\n";
  if (u.active())
    o << "  physical: T_c = " << u.time() << " s, peak force " << r.peak_force * u.force()
      << " N, contact time " << r.contact_time * u.time()
      << " s, v0 = " << w.speed * u.length / u.time() << " m/s\n";
  std::cout << o.str();
}

} // namespace softimpact::coupling
