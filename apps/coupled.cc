// `softimpact coupled`: the coupled composite-plate experiment's first step. One scene (the
// default coupled scene, or --scene FILE) on the rigid plane and on each rung of the model
// ladder, side by side as child processes (each rung a `softimpact run`: the plate's PETSc is
// not shared between threads), then one summary in physical units, the rungs' charts and a
// report with auto's criteria.
#include "apps/child_process.h"
#include "apps/commands.h"
#include "apps/parameters.h"
#include "apps/study.h"
#include "coupling/model_ladder.h"
#include "dem/io.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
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
  double wall = 0;
  std::vector<double> t, force; // the force windows: their ends and means (non-dimensional)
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
  const std::vector<double>&t = r.t, &f = r.force;
  double first = -1, last = -1;
  for (std::size_t k = 0; k < f.size(); ++k)
    if (f[k] >= pulse_fraction * r.peak) {
      if (first < 0)
        first = t[k] - (k > 0 ? t[k] - t[k - 1] : t[k]);
      last = t[k];
    }
  r.pulse_ms = (last - first) * u.time() * 1e3;
  if (fs::exists(dir + "/deflection.csv"))
    for (double w : column(dir + "/deflection.csv", "w_m"))
      r.deflection_mm = std::max(r.deflection_mm, w * 1e3);
  const auto total = column(dir + "/energy.csv", "total");
  const double incident = s("E_incident");
  for (double e : total)
    r.ledger = std::max(r.ledger, std::abs(e - total.front()) / incident);
  return r;
}

void write_summary(const std::string& path, const std::vector<RungResult>& rows) {
  dem::write_atomically(path, [&](std::ostream& o) {
    o << "target,peak_force_N,t_max_ms,pulse_ms,impulse_Ns,max_deflection_mm,ledger_error,"
         "steps,wall_seconds,peak_force,impulse\n"
      << std::setprecision(8);
    for (const RungResult& r : rows)
      o << r.rung << ',' << r.peak_n << ',' << r.t_max_ms << ',' << r.pulse_ms << ','
        << r.impulse_ns << ',' << r.deflection_mm << ',' << r.ledger << ',' << r.steps << ','
        << r.wall << ',' << r.peak << ',' << r.impulse << '\n';
  });
}

std::string percent_of(double a, double b) {
  std::ostringstream o;
  o << std::showpos << std::fixed << std::setprecision(2) << 100 * (a / b - 1) << " %";
  return o.str();
}

void write_report(const std::string& path, const std::string& criteria,
                  const std::vector<RungResult>& rows, bool default_scene) {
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
         "(scripts/ensemble-rungs.sh).";
    if (default_scene)
      o << " Over eight bags on this scene (docs/coupling.md) the peak minus the full plate's "
           "was +1.8 +- 1.3 % on the rigid plane, -7.7 +- 1.0 % on the spring mass and -1.2 +- "
           "0.7 % on the modal rung (mean +- standard error).";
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

// Replaces `out` (if any) by the complete `stage`.
void move_into_place(const std::string& stage, const std::string& out) {
  const std::string old = out + ".old-" + std::to_string(::getpid());
  std::error_code ec;
  if (fs::exists(out))
    fs::rename(out, old);
  fs::rename(stage, out);
  fs::remove_all(old, ec);
}

std::string number(double x) {
  std::ostringstream o;
  o << std::setprecision(17) << x;
  return o.str();
}

// Each target's histories beside the summary: the force in N over ms, the deflection (t, w in
// r_moy and T_c, then s and m), the ledger (energy.csv, in the scene's units) and the load
// map's picture.
void write_target_files(const std::string& out, const std::vector<RungResult>& rows,
                        const PhysicalScales& u) {
  for (const RungResult& r : rows) {
    const std::string from = out + "/" + folder(r.rung), to = out + "/" + folder(r.rung);
    const std::vector<double>&t = r.t, &f = r.force;
    dem::write_atomically(to + "_force.csv", [&](std::ostream& o) {
      o << "t_ms,F_N,t,F\n" << std::setprecision(10);
      for (std::size_t k = 0; k < t.size(); ++k)
        o << t[k] * u.time() * 1e3 << ',' << f[k] * u.force() << ',' << t[k] << ',' << f[k] << '\n';
    });
    if (fs::exists(from + "/loads.png")) // the load in rings and on the grid, per window
      fs::copy_file(from + "/loads.png", to + "_loads.png", fs::copy_options::overwrite_existing);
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

int coupled_command(const Args& args) {
  const Options o(args, {"--out", "--scene", "--jobs", "--cache-dir"}, {}, 0);
  // It starts its own runs, side by side: under mpirun every rank would start them all.
  for (const char* size : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* n = std::getenv(size); n && std::atoi(n) > 1)
      throw UsageError("coupled starts its own runs: call it without mpirun (" + std::string(size) +
                       " = " + n + ")");
  if (!o.has("--out"))
    throw UsageError("--out DIR is required (softimpact coupled --out DIR [--scene FILE])");
  const std::string out = o.get("--out");
  const int jobs = static_cast<int>(
      o.get_whole("--jobs", std::max(1u, std::thread::hardware_concurrency()), 1, 64));
  // The scene is read (and refused) before anything is written. The default coupled scene
  // (shared/spec/coupled-scene.md) is scenes/coupled_plate.prm, copied beside the binary.
  const std::string given = o.get("--scene");
  const std::string scene_path =
      given.empty() ? executable_dir() + "/../share/softimpact/coupled_plate.prm" : given;
  Scene s = read_scene(scene_path);
  if (o.has("--cache-dir"))
    s.cache_directory = o.get("--cache-dir");
  if (!s.units.active())
    throw UsageError("coupled: the scene needs its physical units (Units: Length, Mass, "
                     "Stiffness > 0): the plate is in SI");
  coupling::check_target(s.target);

  // auto's criteria need the bag's mass: the bag from the cube (cached after the first run).
  dem::CompactedCube cube;
  if (s.particles_file.empty())
    cube = obtain_cube(s, s.carve.radius, true);
  const dem::Impactor bag = obtain_impactor(s, s.particles_file.empty() ? &cube : nullptr);
  const coupling::BagScale scale{dem::total_mass(bag.particles), s.carve.radius, s.impact.speed};
  const coupling::LadderCriteria k = coupling::ladder_criteria(s.target, s.units, scale);
  const std::string criteria = coupling::describe(k, coupling::choose_rung(k, s.target.tolerance));
  std::cout << criteria << "\n";

  // Everything is made in a folder beside `out` and moved into place once whole: a run that
  // fails (a child refuses the scene, or dies) leaves no folder and the previous results.
  const std::string stage = out + ".partial-" + std::to_string(::getpid());
  make_directory(stage);
  const std::string ext = fs::path(scene_path).extension().string(); // run reads .prm or .json
  const std::string scene_copy = stage + "/scene" + ext;
  dem::write_atomically(scene_copy, [&](std::ostream& f) {
    std::ifstream in(scene_path);
    f << in.rdbuf();
  });
  std::vector<std::string> base = {executable_dir() + "/softimpact", "run", scene_copy};
  if (!s.cache_directory.empty())
    base.insert(base.end(), {"--cache-dir", s.cache_directory});
  const std::vector<std::string> rungs = costliest_first();
  std::vector<int> status(rungs.size(), -1);
  ProgressLine line("coupled");
  std::mutex progress;
  int done = 0;
  const double t0 = wall_clock();
  run_side_by_side(jobs, rungs.size(), [&](std::size_t r) {
    std::vector<std::string> argv = base;
    argv.insert(argv.end(), {"--target", rungs[r], "--out", stage + "/" + folder(rungs[r])});
    status[r] = run_program(argv, "", false, stage + "/" + folder(rungs[r]) + ".log");
    const std::lock_guard<std::mutex> lock(progress);
    ++done;
    line.update(double(done) / rungs.size(),
                std::to_string(done) + " of " + std::to_string(rungs.size()) + " targets");
  });
  line.finish();
  for (std::size_t r = 0; r < rungs.size(); ++r)
    if (status[r] != 0) {
      const std::string why = last_line(stage + "/" + folder(rungs[r]) + ".log");
      fs::remove_all(stage);
      const std::string m = "coupled: the " + rungs[r] + " run failed (exit " +
                            std::to_string(status[r]) + "): " + why;
      if (status[r] == 2)
        throw UsageError(m); // the scene was refused: bad input
      throw std::runtime_error(m);
    }
  std::vector<RungResult> rows;
  for (const std::string& r : rungs)
    rows.push_back(read_rung(stage + "/" + folder(r), r, s.units));
  std::reverse(rows.begin(), rows.end()); // the ladder's order: rigid plane first
  write_summary(stage + "/summary.csv", rows);
  write_report(stage + "/report.md", criteria, rows, given.empty());
  write_target_files(stage, rows, s.units);
  std::ostringstream title;
  title << "R = " << s.carve.radius * s.units.length * 1e3 << " mm bag at "
        << s.impact.speed * s.units.velocity() << " m/s on every target";
  std::vector<std::string> plot = {stage + "/coupling_rungs.png", number(s.units.force()),
                                   number(s.units.time()), title.str()};
  std::vector<std::string> ledger = {stage + "/ledger.png", number(s.units.time())};
  for (const RungResult& r : rows) {
    plot.insert(plot.end(), {stage + "/" + folder(r.rung), r.rung});
    ledger.insert(ledger.end(), {stage + "/" + folder(r.rung), r.rung});
  }
  run_plot("plot_coupling.py", plot);
  run_plot("plot_ledger.py", ledger);
  move_into_place(stage, out);
  for (const RungResult& r : rows)
    std::cout << "  " << std::setw(12) << r.rung << ": peak " << r.peak_n << " N at " << r.t_max_ms
              << " ms, pulse " << r.pulse_ms << " ms, largest deflection " << r.deflection_mm
              << " mm, ledger " << r.ledger << ", " << r.wall << " s\n";
  std::cout << "coupled: " << rows.size() << " targets in " << wall_clock() - t0 << " s; wrote "
            << out
            << "/summary.csv, report.md, coupling_rungs.png, ledger.png, <target>_force.csv, "
               "_deflection.csv, _ledger.csv and one run folder per target\n";
  return 0;
}

} // namespace softimpact::app
