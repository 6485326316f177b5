#include "studies/coupled_outputs.h"

#include "dem/io.h"
#include "studies/plots.h"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace softimpact::studies {

namespace fs = std::filesystem;
using namespace coupling;

namespace {

void write_summary(const std::string& path, const std::vector<RungResult>& rows) {
  dem::write_atomically(path, [&](std::ostream& o) {
    o << "target,peak_force_N,t_max_ms,pulse_ms,impulse_Ns,max_deflection_mm,ledger_error,"
         "steps,dofs,wall_seconds,peak_force,impulse\n"
      << std::setprecision(8);
    for (const RungResult& r : rows)
      o << r.rung << ',' << r.peak_n << ',' << r.t_max_ms << ',' << r.pulse_ms << ','
        << r.impulse_ns << ',' << r.deflection_mm << ',' << r.ledger << ',' << r.steps << ','
        << r.dofs << ',' << r.wall << ',' << r.peak << ',' << r.impulse << '\n';
  });
}

std::string percent_of(double a, double b) {
  std::ostringstream o;
  o << std::showpos << std::fixed << std::setprecision(2) << 100 * (a / b - 1) << " %";
  return o.str();
}

// The full plate's onset.csv (coupling/damage_watch.h) as the report's damage section: each
// mode's onset, when, under which force, where, or how far from onset it stayed.
std::string damage_section(const std::string& onset_csv) {
  std::ifstream in(onset_csv);
  std::string line;
  if (!std::getline(in, line))
    return "";
  std::ostringstream o;
  o << std::setprecision(4)
    << "\n## What the impact does to the plate (the full plate's onset.csv)\n\n"
    << "| mode | onset | at [ms] | force [N] | where from the impact point [mm] | ply | smallest "
       "load factor |\n|---|---|---|---|---|---|---|\n";
  while (std::getline(in, line)) {
    const std::vector<std::string> c = csv_cells(line);
    if (c.size() != 11)
      continue;
    const bool onset = c[1] == "yes";
    const auto mm = [&](const std::string& m) { return onset ? std::stod(m) * 1e3 : 0.0; };
    o << "| " << c[0] << " | " << c[1] << " | ";
    if (onset)
      o << mm(c[3]) << " | " << std::stod(c[4]) << " | (" << mm(c[5]) << ", " << mm(c[6]) << ") | "
        << c[8];
    else
      o << "- | - | - | -";
    o << " | " << std::stod(c[10]) << " |\n";
  }
  o << "\nLoad factor: the multiple of the stresses at which the mode's criterion reaches 1 "
       "(onset at most 1); onset only, the plate stays elastic (docs/damage.md).\n";
  return o.str();
}

void write_report(const std::string& path, const std::string& criteria,
                  const std::vector<RungResult>& rows, const std::string& warnings,
                  const std::string& damage) {
  const RungResult& rigid = rows.front(); // the ladder's order, rigid plane first
  dem::write_atomically(path, [&](std::ostream& o) {
    o << "# The bag on the plate: every rung against the rigid plane\n\n"
      << warnings << "## The scene's criteria and auto's pick\n\n```\n"
      << criteria << "\n```\n\n## What the plate changes\n\n"
      << "| target | peak [N] | time of the peak [ms] | pulse [ms] | impulse [N s] | largest "
         "deflection [mm] | ledger error | wall [s] |\n|---|---|---|---|---|---|---|---|\n"
      << std::setprecision(4);
    for (const RungResult& r : rows)
      o << "| " << r.rung << " | " << r.peak_n << " (" << percent_of(r.peak_n, rigid.peak_n)
        << ") | " << r.t_max_ms << " | " << r.pulse_ms << " ("
        << percent_of(r.pulse_ms, rigid.pulse_ms) << ") | " << r.impulse_ns << " ("
        << percent_of(r.impulse_ns, rigid.impulse_ns) << ") | " << r.deflection_mm << " | "
        << r.ledger << " | " << r.wall << " |\n";
    o << "\nIn brackets: the difference from the rigid plane. The pulse spans the force windows "
         "above 2 % of the peak. One bag is chaotic: a last-bit change moves its peak by a few "
         "per cent, so a difference of that size needs bags over several seeds "
         "(softimpact coupled --seeds S1,S2,..: each difference with its spread).";
    o << "\n" << damage;
  });
}

std::string number(double x) {
  std::ostringstream o;
  o << std::setprecision(17) << x;
  return o.str();
}

// Each target's histories beside the summary, from its run folder <target>/ to <target>_*.csv:
// the force in N over ms, the deflection (t, w in r_moy and T_c, then s and m) and the ledger
// (energy.csv, in the scene's units).
void write_target_files(const std::string& out, const std::vector<RungResult>& rows,
                        const PhysicalScales& u) {
  for (const RungResult& r : rows) {
    const std::string from = out + "/" + rung_folder(r.rung), to = from;
    const std::vector<double>&t = r.t, &f = r.force;
    dem::write_atomically(to + "_force.csv", [&](std::ostream& o) {
      o << "t_ms,F_N,t,F\n" << std::setprecision(10);
      for (std::size_t k = 0; k < t.size(); ++k)
        o << t[k] * u.time() * 1e3 << ',' << f[k] * u.force() << ',' << t[k] << ',' << f[k] << '\n';
    });
    for (const auto& [name, as] :
         {std::pair<std::string, std::string>{"deflection", "deflection"}, {"energy", "ledger"}}) {
      if (!fs::exists(from + "/" + name + ".csv"))
        continue;
      std::ifstream in(from + "/" + name + ".csv");
      dem::write_atomically(to + "_" + as + ".csv", [&](std::ostream& o) { o << in.rdbuf(); });
    }
  }
}

} // namespace

std::string last_line(const std::string& log) {
  std::ifstream in(log);
  std::string line, last = "(no output)";
  while (std::getline(in, line))
    if (!line.empty())
      last = line;
  return last;
}

std::string ledger_warnings(const std::vector<SeedRun>& seeds, double bound) {
  std::ostringstream o;
  o << std::setprecision(3);
  for (const SeedRun& r : seeds)
    for (const RungResult& x : r.rows)
      if (x.ledger > bound)
        o << "- " << x.rung << (seeds.size() > 1 ? " (seed " + std::to_string(r.seed) + ")" : "")
          << ": the energy ledger is off by " << x.ledger << " of the incident energy\n";
  if (o.str().empty())
    return "";
  std::ostringstream w;
  w << "## Warning: energy ledgers past " << bound << " of the incident energy\n\n"
    << o.str()
    << "\nThese runs made or lost that much energy that their model does not: their forces are "
       "not to be trusted to that order (Run/Ledger warning; docs/reliability.md says what makes "
       "a ledger drift and how to tell which).\n\n";
  return w.str();
}

void write_criteria(const std::string& path, const std::vector<SeedRun>& seeds) {
  dem::write_atomically(path, [&](std::ostream& o) {
    o << "seed,impactor_kg,free_plate_kg,mass_ratio,contact_ms,first_period_ms,"
         "periods_in_contact,bag_stiffness_N_per_m,plate_stiffness_N_per_m,stiffness_ratio,"
         "auto_pick\n"
      << std::setprecision(6);
    for (const SeedRun& r : seeds) {
      const coupling::LadderCriteria& k = r.criteria;
      o << r.seed << ',' << k.impactor_mass << ',' << k.plate_mass << ',' << k.mass_ratio() << ','
        << k.contact_time * 1e3 << ',' << k.first_period * 1e3 << ',' << k.periods_in_contact()
        << ',' << k.bag_stiffness << ',' << k.plate_stiffness << ',' << k.stiffness_ratio() << ','
        << r.pick << '\n';
    }
  });
}

void write_seed_outputs(const std::string& dir, const SeedRun& r, const Scene& s) {
  write_summary(dir + "/summary.csv", r.rows);
  write_report(dir + "/report.md", r.criteria_text, r.rows,
               ledger_warnings({r}, s.impact.ledger_warning),
               damage_section(dir + "/" + rung_folder("plate") + "/onset.csv"));
  write_criteria(dir + "/criteria.csv", {r});
  write_target_files(dir, r.rows, s.units);
  std::ostringstream title;
  title << "R = " << s.carve.radius * s.units.length * 1e3 << " mm bag (seed " << r.seed << ") at "
        << s.impact.speed * s.units.velocity() << " m/s on every target";
  std::vector<std::string> plot = {dir + "/coupling_rungs.png", number(s.units.force()),
                                   number(s.units.time()), title.str()};
  std::vector<std::string> ledger = {dir + "/ledger.png", number(s.units.time())};
  std::vector<std::string> pressure = {dir + "/pressure.png", number(s.units.length),
                                       number(s.units.force()), number(s.units.time())};
  for (const RungResult& x : r.rows)
    for (std::vector<std::string>* args : {&plot, &ledger, &pressure})
      args->insert(args->end(), {dir + "/" + rung_folder(x.rung), x.rung});
  run_plot("plot_coupling.py", plot);
  run_plot("plot_ledger.py", ledger);
  run_plot("plot_plate_pressure.py", pressure);
}

} // namespace softimpact::studies
