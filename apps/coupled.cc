// `softimpact coupled`: the coupled composite-plate experiment's first step. One scene (the
// default coupled scene, or --scene FILE) on the rigid plane and on each rung of the model
// ladder, side by side as child processes (each rung a `softimpact run`: the plate's PETSc is
// not shared between threads), then one summary in physical units, the rungs' charts and a
// report with auto's criteria. Under mpirun the runs are spread over the ranks, each rank's runs
// those of a serial call, and rank 0 writes the results.
#include "apps/checkpoint.h"
#include "apps/child_process.h"
#include "apps/commands.h"
#include "apps/loading_phase.h"
#include "apps/parameters.h"
#include "apps/pulse.h"
#include "apps/resources.h"
#include "apps/result_folder.h"
#include "apps/scene_file.h"
#include "apps/statements.h"
#include "apps/study.h"
#include "coupling/job_ranks.h"
#include "coupling/model_ladder.h"
#include "dem/io.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <unistd.h>

namespace softimpact::app {

namespace {

namespace fs = std::filesystem;

// The ladder's rungs, the costliest first, so that the others share the second core with it.
std::vector<std::string> costliest_first() {
  const std::vector<std::string>& r = coupling::ladder_rungs();
  return {r.rbegin(), r.rend()};
}

std::string folder(const std::string& rung) {
  std::string f = rung;
  std::replace(f.begin(), f.end(), ' ', '_');
  return f;
}

// The first data row of a CSV file as column -> text.
std::map<std::string, std::string> first_row(const std::string& path) {
  std::ifstream in(path);
  std::string header, row;
  if (!std::getline(in, header) || !std::getline(in, row))
    throw std::runtime_error("cannot read " + path);
  std::map<std::string, std::string> out;
  std::istringstream h(header), r(row);
  for (std::string key, value; std::getline(h, key, ',') && std::getline(r, value, ',');)
    out[key] = value;
  return out;
}

// The column named `name` of every data row; a missing file, column or number, or no row at
// all, is an error naming the file.
std::vector<double> column(const std::string& path, const std::string& name) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line))
    throw std::runtime_error("coupled: cannot read " + path);
  std::istringstream h(line);
  std::size_t c = 0;
  for (std::string key; std::getline(h, key, ','); ++c)
    if (key == name)
      break;
  std::vector<double> out;
  for (long row = 2; std::getline(in, line); ++row) {
    std::istringstream r(line);
    std::string cell;
    for (std::size_t k = 0; k <= c; ++k)
      if (!std::getline(r, cell, ','))
        throw std::runtime_error("coupled: " + path + " line " + std::to_string(row) +
                                 " has no column '" + name + "'");
    try {
      out.push_back(std::stod(cell));
    } catch (const std::exception&) {
      throw std::runtime_error("coupled: " + path + " line " + std::to_string(row) + ": '" + cell +
                               "' is not a number");
    }
  }
  if (out.empty())
    throw std::runtime_error("coupled: " + path + " has no rows");
  return out;
}

struct RungResult {
  std::string rung;
  double peak_n = 0, t_max_ms = 0, pulse_ms = 0, impulse_ns = 0, deflection_mm = 0, ledger = 0;
  double peak = 0, impulse = 0; // non-dimensional, as the paper gives them
  long steps = 0;
  unsigned long dofs = 0; // the target's unknowns (target.csv; none on the rigid plane)
  double wall = 0;
  std::vector<double> t, force;   // the force windows: their ends and means (non-dimensional)
  std::vector<double> deflection; // the centre deflection's mean over each force window [m]
};

RungResult read_rung(const std::string& dir, const std::string& rung, const PhysicalScales& u) {
  RungResult r;
  r.rung = rung;
  const auto row = first_row(dir + "/summary.csv");
  auto s = [&](const std::string& key) {
    const auto it = row.find(key);
    try {
      if (it != row.end())
        return std::stod(it->second);
    } catch (const std::exception&) {
    }
    throw std::runtime_error("coupled: " + dir + "/summary.csv has no number '" + key + "'");
  };
  r.peak = s("peak_force");
  r.impulse = s("impulse");
  r.peak_n = r.peak * u.force();
  r.t_max_ms = s("t_max") * u.time() * 1e3;
  r.impulse_ns = r.impulse * u.force() * u.time();
  r.steps = static_cast<long>(s("steps"));
  r.wall = s("wall_seconds");
  // The pulse: the span of the windows above 2 % of the peak (window ends in force.csv).
  r.t = column(dir + "/force.csv", "t");
  r.force = column(dir + "/force.csv", "F");
  const double window = r.t.size() > 1 ? r.t[1] - r.t[0] : r.t.empty() ? 0.0 : r.t[0];
  r.pulse_ms = pulse_of(r.t, r.force, r.peak, window).span() * u.time() * 1e3;
  if (fs::exists(dir + "/target.csv"))
    r.dofs = static_cast<unsigned long>(column(dir + "/target.csv", "degrees_of_freedom").front());
  if (fs::exists(dir + "/deflection.csv")) {
    const std::vector<double> w = column(dir + "/deflection.csv", "w_m");
    for (double x : w)
      r.deflection_mm = std::max(r.deflection_mm, x * 1e3);
    r.deflection = window_means(column(dir + "/deflection.csv", "t"), w, r.t, window);
  }
  const auto total = column(dir + "/energy.csv", "total");
  const double incident = s("E_incident");
  for (double e : total)
    r.ledger = std::max(r.ledger, std::abs(e - total.front()) / incident);
  return r;
}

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

void write_report(const std::string& path, const std::string& criteria,
                  const std::vector<RungResult>& rows) {
  const RungResult& rigid = rows.front(); // the ladder's order, rigid plane first
  dem::write_atomically(path, [&](std::ostream& o) {
    o << "# The bag on the plate: every rung against the rigid plane\n\n"
      << "## The scene's criteria and auto's pick\n\n```\n"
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
    o << "\n";
  });
}

// The last non-empty line of a child's log: its error message.
std::string last_line(const std::string& log) {
  std::ifstream in(log);
  std::string line, last = "(no output)";
  while (std::getline(in, line))
    if (!line.empty())
      last = line;
  return last;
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
    const std::string from = out + "/" + folder(r.rung), to = from;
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

// One bag of the scene: its seed, auto's criteria and pick for it, and its targets' results.
struct SeedRun {
  int seed = 0;
  coupling::LadderCriteria criteria;
  std::string criteria_text, pick;
  std::vector<RungResult> rows; // the ladder's order, rigid plane first
};

// auto's criteria need the bag's mass: the seed's bag, from its cube (which the runs then
// find in the cache).
SeedRun prepare_seed(Scene s, int seed) {
  s.grains.seed = static_cast<std::uint64_t>(seed);
  dem::CompactedCube cube;
  if (s.particles_file.empty())
    cube = obtain_cube(s, s.carve.radius, true);
  const dem::Impactor bag = obtain_impactor(s, s.particles_file.empty() ? &cube : nullptr);
  const coupling::BagScale scale{dem::total_mass(bag.particles), s.carve.radius, s.impact.speed};
  SeedRun r;
  r.seed = seed;
  r.criteria = coupling::ladder_criteria(s.target, s.units, scale);
  const coupling::LadderChoice choice = coupling::choose_rung(r.criteria, s.target.tolerance);
  r.pick = choice.rung;
  r.criteria_text = coupling::describe(r.criteria, choice);
  return r;
}

// auto's criteria for every seed. Each rank first obtains its share of the bags' cubes (every
// ranks-th), `jobs` at a time, so that a cache to fill is filled in parallel; then every rank
// reads them all (the plate's figures behind the criteria are collective).
std::vector<SeedRun> prepare_seeds(const Scene& s, const std::vector<int>& list, int jobs) {
  const auto rank = static_cast<std::size_t>(coupling::job_rank());
  const auto ranks = static_cast<std::size_t>(coupling::job_size());
  auto fill_my_cubes = [&] {
    std::vector<Scene> mine;
    for (std::size_t k = rank; k < list.size(); k += ranks) {
      mine.push_back(s);
      mine.back().grains.seed = static_cast<std::uint64_t>(list[k]);
    }
    fill_cube_cache(mine, s.carve.radius, jobs);
  };
  coupling::on_every_job_rank_or_throw(coupling::caught(fill_my_cubes), "coupled");
  std::vector<SeedRun> out;
  for (int seed : list)
    out.push_back(prepare_seed(s, seed));
  return out;
}

// A child run with checkpoints: it writes into the checkpoint folder (its own checkpoints
// beside), so that it outlives a stop or a kill of the command, and is copied into the stage
// once whole. Resumed, a finished run is taken as it is and a stopped one resumes.
struct SavedChild {
  std::string dir; // its output folder, in the command's checkpoint folder
  bool finished;   // whole, with no checkpoint of its own left
  bool resumes;    // stopped after a save: `run --resume dir`
};

SavedChild saved_child(const Checkpoints& saves, const std::string& name) {
  const std::string dir = saves.path("runs/" + name);
  const std::string own = checkpoint_folder(dir);
  const bool resumes = fs::exists(own + "/command");
  return {dir, !resumes && fs::exists(dir + "/" + result_marker), resumes};
}

// Every (seed, rung) as a child `softimpact run` into dirs[seed]/<rung>, side by side, the
// costliest rungs first; under mpirun, this rank's share of them (every ranks-th, from its
// rank). A failed child is an error with its last line (a refused scene: exit 2, bad input).
void run_children(const std::vector<std::string>& base, const std::vector<SeedRun>& seeds,
                  const std::vector<std::string>& dirs, bool pass_seed, int jobs,
                  const Checkpoints& saves, const std::string& save_every) {
  const std::vector<std::string> rungs = costliest_first();
  const auto rank = static_cast<std::size_t>(coupling::job_rank());
  const auto ranks = static_cast<std::size_t>(coupling::job_size());
  std::vector<std::size_t> mine;
  for (std::size_t task = rank; task < rungs.size() * seeds.size(); task += ranks)
    mine.push_back(task);
  std::vector<int> status(mine.size(), -1);
  auto dir_of = [&](std::size_t task) {
    return dirs[task % seeds.size()] + "/" + folder(rungs[task / seeds.size()]);
  };
  auto name_of = [&](std::size_t task) {
    return "seed" + std::to_string(seeds[task % seeds.size()].seed) + "_" +
           folder(rungs[task / seeds.size()]);
  };
  std::vector<std::string> logs(mine.size());
  ProgressLine line(ranks > 1 ? "coupled (rank 0's share)" : "coupled");
  std::mutex progress;
  std::size_t done = 0;
  const std::vector<std::exception_ptr> errors =
      run_side_by_side(jobs, mine.size(), [&](std::size_t k) {
        const std::size_t task = mine[k];
        const SavedChild saved =
            saves.on() ? saved_child(saves, name_of(task)) : SavedChild{dir_of(task), false, false};
        std::vector<std::string> argv = base;
        argv.insert(argv.end(), {"--target", rungs[task / seeds.size()], "--out", saved.dir});
        if (pass_seed)
          argv.insert(argv.end(), {"--seed", std::to_string(seeds[task % seeds.size()].seed)});
        if (saves.on())
          argv.insert(argv.end(), {"--checkpoint-every", save_every});
        if (saved.resumes)
          argv = {base[0], "run", "--resume", saved.dir};
        logs[k] = saved.dir + ".log";
        status[k] = saved.finished ? 0 : run_program(argv, "", false, logs[k]);
        if (status[k] == 0 && saves.on()) { // kept there until the command has its result
          fs::copy(saved.dir, dir_of(task),
                   fs::copy_options::recursive | fs::copy_options::create_hard_links);
          std::error_code none; // a run finished by hand may have no log
          fs::copy_file(logs[k], dir_of(task) + ".log", none);
        }
        const std::lock_guard<std::mutex> lock(progress);
        ++done;
        if (rank == 0)
          line.update(double(done) / mine.size(),
                      std::to_string(done) + " of " + std::to_string(mine.size()) + " runs");
      });
  line.finish();
  // The children were stopped too: they removed their stages, and saved their states.
  saves.stop_runs_if_asked();
  for (const std::exception_ptr& e : errors)
    if (e)
      std::rethrow_exception(e);
  for (std::size_t k = 0; k < mine.size(); ++k)
    if (status[k] != 0) {
      const std::string m = "coupled: the " + rungs[mine[k] / seeds.size()] + " run (" +
                            dir_of(mine[k]) + ") failed (" + how_it_ended(status[k]) +
                            "): " + last_line(logs[k]);
      if (status[k] == 2)
        throw UsageError(m);
      if (status[k] == 3)
        throw dem::Diverged(m);
      throw std::runtime_error(m + (saves.on() ? "; the runs' states are saved: continue with `" +
                                                     saves.resume_hint() + "`"
                                               : ""));
    }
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

// One bag's outputs in `dir`: summary, report, each target's histories, the charts.
void write_seed_outputs(const std::string& dir, const SeedRun& r, const Scene& s) {
  write_summary(dir + "/summary.csv", r.rows);
  write_report(dir + "/report.md", r.criteria_text, r.rows);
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
      args->insert(args->end(), {dir + "/" + folder(x.rung), x.rung});
  run_plot("plot_coupling.py", plot);
  run_plot("plot_ledger.py", ledger);
  run_plot("plot_plate_pressure.py", pressure);
}

// The measures a reader compares across targets, by name, from one target's result.
const std::vector<std::pair<std::string, double RungResult::*>>& measures() {
  static const std::vector<std::pair<std::string, double RungResult::*>> m = {
      {"peak force", &RungResult::peak_n},
      {"time of the peak", &RungResult::t_max_ms},
      {"pulse", &RungResult::pulse_ms},
      {"impulse", &RungResult::impulse_ns},
      {"largest deflection", &RungResult::deflection_mm}};
  return m;
}

// Over the seeds: a / b - 1 of one measure of two targets (rows k and ref), in per cent.
Spread relative_spread(const std::vector<SeedRun>& seeds, std::size_t k, std::size_t ref,
                       double RungResult::*x) {
  std::vector<double> d;
  for (const SeedRun& r : seeds)
    d.push_back(100 * (r.rows[k].*x / (r.rows[ref].*x) - 1));
  return spread_of(d);
}

std::string mean_se(const Spread& s, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << s.mean << " ± " << s.standard_error();
  return o.str();
}

// A table of every target's difference from the reference row `ref`, per measure, over the
// seeds (mean ± standard error, in per cent); measures the reference lacks are left out.
void difference_table(std::ostream& o, const std::vector<SeedRun>& seeds, std::size_t ref) {
  const std::vector<RungResult>& rows = seeds.front().rows;
  std::vector<std::pair<std::string, double RungResult::*>> m;
  for (const auto& x : measures())
    if (rows[ref].*x.second != 0)
      m.push_back(x);
  o << "| target |";
  for (const auto& x : m)
    o << ' ' << x.first << " [%] |";
  o << "\n|---|";
  for (std::size_t k = 0; k < m.size(); ++k)
    o << "---|";
  o << '\n';
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (k == ref)
      continue;
    o << "| " << rows[k].rung << " |";
    for (const auto& x : m) {
      if (rows[k].*x.second == 0) { // the rigid plane's deflection
        o << " (none) |";
        continue;
      }
      o << ' ' << std::showpos << mean_se(relative_spread(seeds, k, ref, x.second), 2)
        << std::noshowpos << " |";
    }
    o << '\n';
  }
}

// Each rung's windows against the full plate's up to its ensemble-mean peak (apps/loading_phase.h):
// the force, and the centre deflection averaged over the same windows.
void loading_phase_table(std::ostream& o, const std::vector<SeedRun>& seeds, std::size_t plate) {
  auto worst = [&](std::size_t k, std::vector<double> RungResult::*x) {
    std::vector<std::vector<double>> a, b;
    for (const SeedRun& r : seeds) {
      a.push_back(r.rows[k].*x);
      b.push_back(r.rows[plate].*x);
    }
    const LoadingPhase d = loading_phase_difference(a, b);
    std::ostringstream w;
    w << std::showpos << std::fixed << std::setprecision(2) << 100 * d.mean << std::noshowpos
      << " ± " << 100 * d.standard_error << " (window " << d.worst_window + 1 << " of "
      << d.peak_window + 1 << ")";
    return w.str();
  };
  o << "| target | force [% of the mean peak window] | centre deflection [% of its mean peak "
       "window] |\n|---|---|---|\n";
  for (std::size_t k = 0; k < plate; ++k)
    o << "| " << seeds.front().rows[k].rung << " | " << worst(k, &RungResult::force) << " | "
      << (seeds.front().rows[k].deflection.empty() ? "(none)" : worst(k, &RungResult::deflection))
      << " |\n";
}

// ensemble.csv (a row per seed and target), criteria.csv (a row per seed) and report.md: each
// target's measures over the seeds, and their differences from the rigid plane and from the
// full plate with their standard errors.
void write_ensemble(const std::string& dir, const std::vector<SeedRun>& seeds, double tolerance) {
  dem::write_atomically(dir + "/ensemble.csv", [&](std::ostream& o) {
    o << "seed,target,peak_force_N,t_max_ms,pulse_ms,impulse_Ns,max_deflection_mm,ledger_error,"
         "steps,wall_seconds\n"
      << std::setprecision(8);
    for (const SeedRun& r : seeds)
      for (const RungResult& x : r.rows)
        o << r.seed << ',' << x.rung << ',' << x.peak_n << ',' << x.t_max_ms << ',' << x.pulse_ms
          << ',' << x.impulse_ns << ',' << x.deflection_mm << ',' << x.ledger << ',' << x.steps
          << ',' << x.wall << '\n';
  });
  write_criteria(dir + "/criteria.csv", seeds);
  const std::vector<RungResult>& rows = seeds.front().rows;
  const std::size_t plate = rows.size() - 1; // the ladder's last rung: the reference
  dem::write_atomically(dir + "/report.md", [&](std::ostream& o) {
    o << "# The bag on the plate over " << seeds.size() << " bags\n\nSeeds";
    for (const SeedRun& r : seeds)
      o << ' ' << r.seed;
    o << "; each bag's own outputs in seed<N>/. Mean ± standard error over the seeds.\n\n"
      << "## The scene's criteria and auto's pick (seed " << seeds.front().seed
      << "; every seed's in criteria.csv)\n\n```\n"
      << seeds.front().criteria_text << "\n```\n\n## Every target\n\n| target |";
    for (const auto& x : measures())
      o << ' ' << x.first << " |";
    o << " ledger error (largest) |\n|---|";
    for (std::size_t k = 0; k <= measures().size(); ++k)
      o << "---|";
    o << '\n';
    for (std::size_t k = 0; k < rows.size(); ++k) {
      o << "| " << rows[k].rung << " |";
      for (const auto& x : measures()) {
        std::vector<double> v;
        for (const SeedRun& r : seeds)
          v.push_back(r.rows[k].*x.second);
        o << ' ' << mean_se(spread_of(v), 4) << " |";
      }
      double worst = 0;
      for (const SeedRun& r : seeds)
        worst = std::max(worst, r.rows[k].ledger);
      o << ' ' << std::setprecision(3) << worst << " |\n";
    }
    o << "\nUnits: N, ms, ms, N s, mm. The pulse spans the force windows above 2 % of the peak.\n"
      << "\n## What the plate changes: each target against the rigid plane\n\n";
    difference_table(o, seeds, 0);
    o << "\n## Each rung against the full plate (the reference)\n\n";
    difference_table(o, seeds, plate);
    o << "\n## The loading phase: each rung against the full plate, window by window\n\n"
      << "Window by window up to the full plate's mean peak window, the rung's window less the "
         "full plate's, averaged over the bags (a single bag's loading phase is moved by its "
         "chaos once its peak comes late): the window where the mean, one standard error "
         "added, is largest.\n\n";
    loading_phase_table(o, seeds, plate);
    // auto's pick against what these bags measured: the pick holds where its mean peak
    // difference from the full plate, one standard error added, is within the tolerance.
    const std::size_t k = static_cast<std::size_t>(
        std::find_if(rows.begin(), rows.end(),
                     [&](const RungResult& x) { return x.rung == seeds.front().pick; }) -
        rows.begin());
    if (k == plate) {
      o << "\nauto picked the full plate (the reference) for a tolerance of " << 100 * tolerance
        << " %.\n";
    } else if (k < rows.size()) {
      const Spread d = relative_spread(seeds, k, plate, &RungResult::peak_n);
      const double bound = std::abs(d.mean) + d.standard_error();
      o << "\nauto picked " << rows[k].rung << " for a tolerance of " << 100 * tolerance
        << " %: these bags put its peak at " << mean_se(d, 2) << " % of the full plate's ("
        << (bound <= 100 * tolerance ? "within" : "outside") << " the tolerance, one "
        << "standard error added).\n";
    }
  });
  std::vector<std::string> plot = {dir + "/ensemble.png", dir + "/ensemble.csv"};
  run_plot("plot_coupled_ensemble.py", plot);
}

void report_to_terminal(const std::vector<SeedRun>& seeds, bool ensemble, const std::string& out,
                        double seconds, int ranks) {
  for (const SeedRun& r : seeds)
    for (const RungResult& x : r.rows)
      std::cout << "  " << (ensemble ? "seed " + std::to_string(r.seed) + " " : "") << std::setw(12)
                << x.rung << ": peak " << x.peak_n << " N at " << x.t_max_ms << " ms, pulse "
                << x.pulse_ms << " ms, largest deflection " << x.deflection_mm << " mm, ledger "
                << x.ledger << ", " << x.wall << " s\n";
  std::cout
      << "coupled: " << seeds.size() * seeds.front().rows.size() << " runs"
      << (ranks > 1 ? " on " + std::to_string(ranks) + " ranks" : "") << " in " << seconds
      << " s; wrote " << out
      << (ensemble
              ? "/report.md, ensemble.csv, criteria.csv, ensemble.png and seed<N>/ "
                "(each bag's summary.csv, report.md, charts and run folders)\n"
              : "/summary.csv, report.md, criteria.csv, coupling_rungs.png, "
                "ledger.png, pressure.png, <target>_force.csv, _deflection.csv, _ledger.csv and "
                "one run folder per target\n");
}

// Every (seed, rung) run and every cube to compact: what the command asks of the machine.
std::vector<RunDemand> demand(const Scene& s, const std::vector<int>& seeds) {
  std::vector<RunDemand> d;
  for (int seed : seeds) {
    Scene one = s;
    one.grains.seed = static_cast<std::uint64_t>(seed);
    for (RunDemand& c : cube_demand(one, one.carve.radius))
      d.push_back(std::move(c));
    for (const std::string& r : coupling::ladder_rungs()) {
      one.target.type = r;
      d.push_back(run_demand(one, true));
    }
  }
  return d;
}

// Rank 0 makes the result folder's stage (apps/result_folder.h) beside `out`, with the
// scene's copy (the children read it) and a folder per seed in an ensemble; every rank gets
// its path.
std::string make_stage(std::optional<ResultFolder>& folder, const std::string& out,
                       const std::string& scene_path, const std::vector<SeedRun>& seeds,
                       bool ensemble) {
  auto make = [&] {
    if (coupling::job_rank() != 0)
      return;
    folder.emplace(out);
    const std::string& stage = folder->path();
    std::ifstream in(scene_path);
    dem::write_atomically(stage + "/scene" + fs::path(scene_path).extension().string(),
                          [&](std::ostream& f) { f << in.rdbuf(); });
    if (ensemble)
      for (const SeedRun& r : seeds)
        make_directory(stage + "/seed" + std::to_string(r.seed));
  };
  coupling::on_every_job_rank_or_throw(coupling::caught(make), "coupled");
  return coupling::from_first_job_rank(folder ? folder->path() : "");
}

std::string rung_program() {
  return executable_dir() + "/softimpact";
}

// What coupled needs of a scene beyond what read_scene checks.
void check_coupled_scene(const Scene& s, const Options& o) {
  if (!s.units.active())
    throw UsageError("the scene needs its physical units (Units: Length, Mass, "
                     "Stiffness > 0): the plate is in SI");
  coupling::check_target(s.target);
  // Each run is a child `softimpact run`, the program beside this one (an installed tree,
  // or the build's bin/): without it every run would fail at its start.
  const std::string program = rung_program();
  if (::access(program.c_str(), X_OK) != 0)
    throw UsageError("each run is a child " + program +
                     ", which is not there or not executable (allowed: coupled started from "
                     "where the softimpact program is, as installed or built)");
  if (o.has("--seeds") && !s.particles_file.empty())
    throw UsageError(
        "--seeds: the scene's bag is read from Impactor/Particles file = " + s.particles_file +
        ", which no seed changes (allowed: --seeds with a bag "
        "carved from the cube)");
}

// The children's command, but for the target and the folder: the stage's copy of the scene.
// Their resources were checked here, all of them together (--no-limits).
std::vector<std::string> child_command(const std::string& stage, const std::string& scene_path,
                                       const Scene& s) {
  std::vector<std::string> base = {rung_program(), "run",
                                   stage + "/scene" + fs::path(scene_path).extension().string(),
                                   "--no-limits"};
  if (!s.cache_directory.empty())
    base.insert(base.end(), {"--cache-dir", s.cache_directory});
  return base;
}

// A run refused (bad input) or diverged would be so again: no checkpoint is kept for it,
// unless the command resumes (its saved runs stay, for the user to see to).
template <class Run>
void keeping_saves_only_on_resume(const Checkpoints& saves, bool resumed, Run&& run) {
  try {
    run();
  } catch (const UsageError&) {
    if (!resumed)
      saves.remove();
    throw;
  } catch (const dem::Diverged&) {
    if (!resumed)
      saves.remove();
    throw;
  }
}

} // namespace

int coupled_command(const Args& arguments) {
  // --resume OUT: the arguments it was started with (apps/checkpoint.h).
  const CommandLine line = command_line(
      "coupled", arguments, {"--jobs", "--checkpoint-every", "--max-hours"}, {"--no-limits"});
  const Options o(
      line.args,
      {"--out", "--scene", "--jobs", "--cache-dir", "--seeds", "--max-hours", "--checkpoint-every"},
      {"--no-limits"}, 0);
  if (!o.has("--out"))
    throw UsageError("--out DIR is required (softimpact coupled --out DIR [--scene FILE])");
  const std::string out = o.get("--out");
  check_output_directory(out, "--out");
  // Under mpirun the ranks on one machine share its cores.
  const int ranks = coupling::job_size(), rank = coupling::job_rank();
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const int jobs = static_cast<int>(o.get_whole(
      "--jobs", std::max(1u, cores / static_cast<unsigned>(coupling::job_ranks_here())), 1, 64));
  // The scene is read (and refused) before anything is written. The default coupled scene
  // (shared/spec/coupled-scene.md) is scenes/coupled_plate.prm, copied beside the binary.
  const std::string given = o.get("--scene");
  const std::string scene_path =
      given.empty() ? executable_dir() + "/../share/softimpact/coupled_plate.prm" : given;
  Scene s = read_scene(scene_path);
  // Each run saves its own states (run --checkpoint-every); the folder keeps them and the
  // command (its scene's own bytes too, when given: the stage gets the same copy on a resume).
  const CheckpointPolicy policy = checkpoint_policy(o);
  const Checkpoints saves(
      policy, "coupled", out, line, given, "scene" + fs::path(given).extension().string(),
      given.empty() || line.resumed || !policy.on() ? "" : dem::file_bytes(given));
  if (o.has("--cache-dir"))
    s.cache_directory = o.get("--cache-dir");
  check_coupled_scene(s, o);
  const std::vector<int> seed_list = distinct_seeds(o, static_cast<int>(s.grains.seed));
  const bool ensemble = o.has("--seeds") && seed_list.size() > 1;
  coupling::on_every_job_rank_or_throw(
      coupling::caught([&] { check_fits_here(o, demand(s, seed_list), jobs * ranks, out); }),
      "coupled");
  std::vector<SeedRun> seeds = prepare_seeds(s, seed_list, jobs);
  if (rank == 0)
    std::cout << seeds.front().criteria_text << "\n";

  // Everything is made in a folder beside `out` and moved into place once whole: a run that
  // fails (a child refuses the scene, or dies) leaves no folder and the previous results.
  std::optional<ResultFolder> result;
  const std::string stage = make_stage(result, out, scene_path, seeds, ensemble);
  std::vector<std::string> dirs;
  for (const SeedRun& r : seeds)
    dirs.push_back(ensemble ? stage + "/seed" + std::to_string(r.seed) : stage);
  const std::vector<std::string> base = child_command(stage, scene_path, s);
  const double t0 = wall_clock();
  keeping_saves_only_on_resume(saves, line.resumed, [&] {
    coupling::on_every_job_rank_or_throw(coupling::caught([&] {
                                           if (saves.on()) { // the children's folders go inside
                                             saves.open();
                                             make_directory(saves.path("runs"));
                                           }
                                           run_children(base, seeds, dirs, o.has("--seeds"), jobs,
                                                        saves, o.get("--checkpoint-every"));
                                         }),
                                         "coupled");
  });
  if (rank != 0)
    return 0; // rank 0 reads every rank's runs and writes the results once
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    for (const std::string& r : coupling::ladder_rungs())
      seeds[k].rows.push_back(read_rung(dirs[k] + "/" + folder(r), r, s.units));
    write_seed_outputs(dirs[k], seeds[k], s);
  }
  if (ensemble)
    write_ensemble(stage, seeds, s.target.tolerance);
  result->commit();
  saves.remove();
  report_to_terminal(seeds, ensemble, out, wall_clock() - t0, ranks);
  return 0;
}

} // namespace softimpact::app
