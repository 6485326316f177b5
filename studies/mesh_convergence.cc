#include "studies/mesh_convergence.h"

#include "coupling/job_ranks.h"
#include "coupling/loading_phase.h"
#include "coupling/model_ladder.h"
#include "coupling/progress_line.h"
#include "coupling/result_folder.h"
#include "coupling/scene_file.h"
#include "coupling/spread.h"
#include "coupling/target_choice.h"
#include "coupling/usage_error.h"
#include "dem/io.h"
#include "studies/child_process.h"
#include "studies/converged_value.h"
#include "studies/coupled_outputs.h"
#include "studies/plots.h"
#include "studies/rung_results.h"
#include "studies/side_by_side.h"
#include "studies/threshold.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <unistd.h>

namespace softimpact::studies {

namespace {

using coupling::PlateMesh;
using coupling::UsageError;
namespace fs = std::filesystem;

// One child run: the full plate on a mesh (mesh >= 0), or a rung on the scene's own plate.
struct Job {
  int mesh = -1;
  std::string rung; // the target of `softimpact run --target`
  int seed = 0;
  std::string scene, dir;
};

// What a run measured: the rung's figures and, on the full plate, each mode's smallest load
// factor over the run (onset.csv) and its largest index on the columns under the bag.
struct Measured {
  bool diverged = false;
  RungResult r;
  std::map<std::string, double> load_factor, index_under_bag;
};

// The measures the study converges, by name, with how a run gives them; `plate_only`: the
// other rungs have none (no ply stresses); `deflects`: the rigid plane has none.
struct Measure {
  std::string name, unit;
  std::function<double(const Measured&)> of;
  bool plate_only = false, deflects = false;
  bool on(const std::string& rung) const {
    return !plate_only && !(deflects && rung == "rigid plane");
  }
};

// The bag's force and the plate's deflection, then each damage mode's smallest load factor.
std::vector<Measure> measures(const std::vector<std::string>& modes) {
  std::vector<Measure> m = {
      {"peak force", "N", [](const Measured& x) { return x.r.peak_n; }},
      {"pulse", "ms", [](const Measured& x) { return x.r.pulse_ms; }},
      {"impulse", "N s", [](const Measured& x) { return x.r.impulse_ns; }},
      {"largest deflection", "mm", [](const Measured& x) { return x.r.deflection_mm; }, false,
       true},
  };
  for (const std::string& mode : modes)
    m.push_back({"index under the bag " + mode, "",
                 [mode](const Measured& x) { return x.index_under_bag.at(mode); }, true});
  for (const std::string& mode : modes)
    m.push_back({"load factor " + mode, "",
                 [mode](const Measured& x) { return x.load_factor.at(mode); }, true});
  return m;
}

std::string shown(double v, int digits = 4) {
  std::ostringstream o;
  o << std::setprecision(digits) << v;
  return o.str();
}

std::string program() {
  return executable_dir() + "/softimpact";
}

double cells(const PlateMesh& m) {
  return double(m.cells_x) * m.cells_y * m.layers;
}

// Each data row of a run's csv file, as cells, to `take`; a missing or empty file, or a row
// without `cells` cells, is an error naming the file.
void each_row(const std::string& path, std::size_t cells,
              const std::function<void(const std::vector<std::string>&)>& take) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line))
    throw std::runtime_error("convergence: " + path + " is missing or empty");
  while (std::getline(in, line)) {
    const std::vector<std::string> c = csv_cells(line);
    if (c.size() != cells || c.back().empty())
      throw std::runtime_error("convergence: " + path + " does not read: '" + line + "'");
    take(c);
  }
}

// Each mode's smallest load factor in a run's onset.csv (mode, ..., smallest_load_factor).
std::map<std::string, double> load_factors(const std::string& dir) {
  std::map<std::string, double> f;
  each_row(dir + "/onset.csv", 11,
           [&](const std::vector<std::string>& c) { f[c[0]] = std::stod(c[10]); });
  return f;
}

// In a run's folder copied from an earlier study: where from.
constexpr const char* reused_note = "reused_from.txt";
// Beside a run that diverged (exit 3), its folder's name with this: the log's last line.
constexpr const char* diverged_note = ".diverged";

// The run of the same job in an earlier study's folder `reuse`, copied into place, when the
// scene it read was this job's byte for byte, its plate the same plate (coupling::same_plate:
// an entry added since with its default changes nothing) and it finished (its summary.csv):
// whether it was.
bool take_earlier_run(const Job& j, const std::string& stage, const std::string& reuse) {
  if (reuse.empty())
    return false;
  const auto earlier = [&](const std::string& path) { return reuse + path.substr(stage.size()); };
  const std::string plate = fs::path(j.scene).parent_path().string() + "/plate.prm";
  if (!fs::exists(earlier(j.dir) + "/summary.csv") || !fs::exists(earlier(j.scene)) ||
      dem::file_bytes(earlier(j.scene)) != dem::file_bytes(j.scene))
    return false;
  if (fs::exists(plate) &&
      !(fs::exists(earlier(plate)) &&
        coupling::same_plate(dem::file_bytes(earlier(plate)), dem::file_bytes(plate))))
    return false;
  fs::copy(earlier(j.dir), j.dir, fs::copy_options::recursive);
  if (fs::exists(earlier(j.dir) + ".log"))
    fs::copy_file(earlier(j.dir) + ".log", j.dir + ".log");
  dem::write_text_atomically(j.dir + "/" + reused_note, earlier(j.dir) + "\n");
  return true;
}

// Each mode's largest index over the run on the columns within `radius` [m] of the impact
// point (damage_map.csv: mode, ply, x_m, y_m, index, the envelope of every ply and column).
std::map<std::string, double> indices_under_bag(const std::string& dir, double radius) {
  std::map<std::string, double> worst;
  each_row(dir + "/damage_map.csv", 5, [&](const std::vector<std::string>& c) {
    double& w = worst.try_emplace(c[0], 0.0).first->second;
    if (std::hypot(std::stod(c[2]), std::stod(c[3])) <= radius)
      w = std::max(w, std::stod(c[4]));
  });
  return worst;
}

void run_job(const Job& j, const coupling::Scene& s) {
  std::vector<std::string> argv = {program(),  "run",  j.scene,  "--no-limits",
                                   "--target", j.rung, "--seed", std::to_string(j.seed),
                                   "--out",    j.dir};
  if (!s.cache_directory.empty())
    argv.insert(argv.end(), {"--cache-dir", s.cache_directory});
  const int status = run_program(argv, "", false, j.dir + ".log");
  if (status == 0)
    return;
  if (status == 3) { // diverged: said in the report, the study goes on (drop_diverged)
    dem::write_text_atomically(j.dir + diverged_note, last_line(j.dir + ".log") + "\n");
    return;
  }
  const std::string m = "convergence: the run of seed " + std::to_string(j.seed) + " in " + j.dir +
                        " failed (" + how_it_ended(status) + "): " + last_line(j.dir + ".log");
  if (status == 2)
    throw UsageError(m);
  throw std::runtime_error(m);
}

} // namespace

std::string mesh_name(const PlateMesh& m) {
  return std::to_string(m.cells_x) + "x" + std::to_string(m.cells_y) + "x" +
         std::to_string(m.layers) + (m.grading != 1 ? "g" + shown(m.grading, 6) : "");
}

std::vector<PlateMesh> parse_meshes(const std::string& list, const std::string& entry) {
  std::vector<PlateMesh> meshes;
  std::istringstream items(list);
  for (std::string item; std::getline(items, item, ',');) {
    PlateMesh m;
    char x1 = 0, x2 = 0, g = 0;
    std::istringstream in(item);
    long a = 0, b = 0, c = 0;
    bool ok = static_cast<bool>(in >> a >> x1 >> b >> x2 >> c) && x1 == 'x' && x2 == 'x';
    if (ok && in.peek() == 'g')
      ok = static_cast<bool>(in >> g >> m.grading) && m.grading >= 1 && m.grading <= 100;
    if (!ok || !(in >> std::ws).eof() || a < 1 || b < 1 || c < 1 || a > 400 || b > 400 || c > 50)
      throw UsageError(entry + " " + list + ": '" + item +
                       "' is not a mesh (allowed: CXxCYxL or CXxCYxLgR, cells across x and y "
                       "from 1 to 400, element layers from 1 to 50 and an in-plane grading R "
                       "from 1 to 100, e.g. 12x8x4 or 12x8x4g2)");
    m.cells_x = static_cast<unsigned>(a);
    m.cells_y = static_cast<unsigned>(b);
    m.layers = static_cast<unsigned>(c);
    meshes.push_back(m);
  }
  if (meshes.empty())
    throw UsageError(entry + " '" + list + "': no mesh (allowed: a list such as 12x8x4,24x16x8)");
  return meshes;
}

std::vector<PlateMesh> default_meshes(const coupling::Scene& s) {
  const PlateMesh m = coupling::plate_mesh(*coupling::read_plate_file(s.target));
  const auto times = [&](double f) {
    return PlateMesh{static_cast<unsigned>(std::lround(f * m.cells_x)),
                     static_cast<unsigned>(std::lround(f * m.cells_y)),
                     static_cast<unsigned>(std::lround(f * m.layers)), m.grading};
  };
  return {m, times(1.5), times(2)};
}

namespace {

std::vector<PlateMesh> every_mesh(const ConvergenceStudy& x) {
  std::vector<PlateMesh> m = x.meshes;
  m.insert(m.end(), x.also.begin(), x.also.end());
  return m;
}

} // namespace

std::vector<std::shared_ptr<const coupling::PlateFile>> mesh_plates(const ConvergenceStudy& x) {
  const auto plate = coupling::read_plate_file(x.scene.target);
  std::vector<std::shared_ptr<const coupling::PlateFile>> plates;
  for (const PlateMesh& m : every_mesh(x)) {
    try {
      plates.push_back(coupling::with_mesh(*plate, m, "--meshes' " + mesh_name(m)));
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }
  return plates;
}

void check_convergence_study(const ConvergenceStudy& x) {
  const coupling::Scene& s = x.scene;
  if (!s.units.active())
    throw UsageError("convergence: the scene needs its physical units (Units: Length, Mass, "
                     "Stiffness > 0): the plate is in SI");
  if (s.target.type != coupling::TargetType::plate &&
      s.target.type != coupling::TargetType::automatic)
    throw UsageError("convergence: Target/Type = " + coupling::name_of(s.target.type) +
                     " has no mesh (allowed: plate, or auto, which the study takes as the full "
                     "plate)");
  coupling::check_target(s.target);
  if (x.meshes.size() < 2)
    throw UsageError("--meshes: " + std::to_string(x.meshes.size()) +
                     " mesh(es) (allowed: two at least, coarsest first)");
  for (std::size_t i = 1; i < x.meshes.size(); ++i) {
    const PlateMesh &a = x.meshes[i - 1], &b = x.meshes[i];
    if (b.cells_x < a.cells_x || b.cells_y < a.cells_y || b.layers < a.layers ||
        !(cells(b) > cells(a)))
      throw UsageError("--meshes: " + mesh_name(b) + " after " + mesh_name(a) +
                       " (allowed: each mesh at least as fine as the one before in every "
                       "direction and finer in one, coarsest first)");
    if (b.grading != a.grading)
      throw UsageError("--meshes: " + mesh_name(b) + " after " + mesh_name(a) +
                       " (allowed: one grading along the sequence; other meshes go in --also)");
  }
  const std::vector<PlateMesh> all = every_mesh(x);
  for (std::size_t i = x.meshes.size(); i < all.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (mesh_name(all[i]) == mesh_name(all[j]))
        throw UsageError("--also: " + mesh_name(all[i]) +
                         " twice (allowed: meshes not in --meshes, each once)");
  mesh_plates(x);
  if (!s.particles_file.empty() && x.seeds.size() > 1)
    throw UsageError("--seeds: the scene's bag is read from Impactor/Particles file = " +
                     s.particles_file + ", which no seed changes");
  if (::access(program().c_str(), X_OK) != 0)
    throw UsageError("each run is a child " + program() +
                     ", which is not there or not executable (allowed: convergence started from "
                     "where the softimpact program is, as installed or built)");
}

namespace {

// The stage's folders and files: each mesh's plate and scene, the rungs' scene, and the jobs
// (the finest mesh first: the costliest runs start first, the cheap ones fill in beside them).
std::vector<Job> make_jobs(const ConvergenceStudy& x, const std::string& stage, bool write) {
  const std::string text = coupling::scene_text(x.scene_path).text;
  const std::string run = "\nsubsection Run\n  set Snapshots = false\n  set Damage = true\nend\n";
  const auto plates = write ? mesh_plates(x) : decltype(mesh_plates(x)){};
  const std::vector<PlateMesh> meshes = every_mesh(x);
  std::vector<std::size_t> order(meshes.size()); // the most cells first
  for (std::size_t i = 0; i < order.size(); ++i)
    order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return cells(meshes[a]) > cells(meshes[b]);
  });
  std::vector<Job> jobs;
  for (std::size_t i : order) {
    const std::string dir = stage + "/mesh_" + mesh_name(meshes[i]);
    if (write) {
      coupling::make_directory(dir);
      dem::write_text_atomically(dir + "/plate.prm", coupling::plate_text(*plates[i]));
      dem::write_text_atomically(dir + "/scene.prm", text + run +
                                                         "subsection Target\n  set Type = plate\n"
                                                         "  set Plate file = plate.prm\nend\n");
    }
    for (int seed : x.seeds)
      jobs.push_back(
          {int(i), "plate", seed, dir + "/scene.prm", dir + "/seed" + std::to_string(seed)});
  }
  if (!x.rungs)
    return jobs;
  if (write) {
    coupling::make_directory(stage + "/rungs");
    dem::write_text_atomically(stage + "/rungs/scene.prm", text + run);
  }
  for (const std::string rung : {"modal plate", "spring mass", "rigid plane"}) {
    const std::string dir = stage + "/rungs/" + rung_folder(rung);
    if (write)
      coupling::make_directory(dir);
    for (int seed : x.seeds)
      jobs.push_back(
          {-1, rung, seed, stage + "/rungs/scene.prm", dir + "/seed" + std::to_string(seed)});
  }
  return jobs;
}

// Each job's run, or its earlier run from x.reuse.
void run_jobs(const ConvergenceStudy& x, const std::vector<Job>& jobs, const std::string& stage) {
  run_share_on_ranks(x.jobs, jobs.size(), "convergence", "runs", [&](std::size_t task) {
    if (!take_earlier_run(jobs[task], stage, x.reuse))
      run_job(jobs[task], x.scene);
  });
}

} // namespace

namespace {

// The bag's radius [m]: the columns within it are those under the bag.
double bag_radius(const coupling::Scene& s) {
  return s.carve.radius * s.units.length;
}

// The study's readings, a run per (mesh or rung, seed), in the seeds' order.
struct Readings {
  std::vector<std::vector<Measured>> meshes; // [mesh][seed]
  std::map<std::string, std::vector<Measured>> rungs;
};

Readings read_runs(const ConvergenceStudy& x, const std::vector<Job>& jobs,
                   const std::vector<std::string>& modes) {
  Readings r;
  r.meshes.assign(every_mesh(x).size(), std::vector<Measured>(x.seeds.size()));
  for (const Job& j : jobs) {
    const std::size_t k = static_cast<std::size_t>(
        std::find(x.seeds.begin(), x.seeds.end(), j.seed) - x.seeds.begin());
    Measured m;
    m.diverged = fs::exists(j.dir + diverged_note);
    if (!m.diverged)
      m.r = read_rung(j.dir, j.rung, x.scene.units);
    if (!m.diverged && j.mesh >= 0) {
      m.load_factor = load_factors(j.dir);
      m.index_under_bag = indices_under_bag(j.dir, bag_radius(x.scene));
      for (const std::string& mode : modes)
        if (!m.load_factor.count(mode) || !m.index_under_bag.count(mode))
          throw std::runtime_error("convergence: " + j.dir +
                                   "/onset.csv or damage_map.csv has "
                                   "no mode " +
                                   mode);
    }
    if (j.mesh >= 0) {
      r.meshes[j.mesh][k] = std::move(m);
    } else {
      r.rungs[j.rung].resize(x.seeds.size());
      r.rungs[j.rung][k] = std::move(m);
    }
  }
  return r;
}

// The runs that diverged taken out, so that every table pairs the same bags: a bag whose run
// on a mesh of the sequence diverged leaves the study, a mesh of --also or a rung that
// diverged on a remaining bag leaves its tables. The report's note on them (empty if none).
std::string drop_diverged(ConvergenceStudy& x, Readings& r) {
  std::ostringstream note;
  std::vector<std::size_t> kept;
  for (std::size_t k = 0; k < x.seeds.size(); ++k) {
    bool out = false;
    for (std::size_t i = 0; i < x.meshes.size(); ++i)
      if (r.meshes[i][k].diverged) {
        out = true;
        note << (note.str().empty() ? "" : "; ") << "seed " << x.seeds[k] << " on mesh "
             << mesh_name(x.meshes[i]) << " (the bag left out)";
      }
    if (!out)
      kept.push_back(k);
  }
  if (kept.empty())
    throw std::runtime_error("convergence: every bag diverged on a mesh of the sequence (" +
                             note.str() + "): no converged value");
  const auto keep = [&](std::vector<Measured>& v) {
    std::vector<Measured> w;
    for (std::size_t k : kept)
      w.push_back(std::move(v[k]));
    v = std::move(w);
  };
  std::vector<int> seeds;
  for (std::size_t k : kept)
    seeds.push_back(x.seeds[k]);
  x.seeds = seeds;
  for (auto& runs : r.meshes)
    keep(runs);
  for (auto& [rung, runs] : r.rungs)
    keep(runs);
  const auto diverged = [&](const std::vector<Measured>& v) {
    return std::count_if(v.begin(), v.end(), [](const Measured& m) { return m.diverged; });
  };
  for (std::size_t a = x.also.size(); a-- > 0;) {
    const std::size_t i = x.meshes.size() + a;
    if (const auto n = diverged(r.meshes[i])) {
      note << (note.str().empty() ? "" : "; ") << "mesh " << mesh_name(x.also[a]) << " on " << n
           << " of " << kept.size() << " bags (left out)";
      x.also.erase(x.also.begin() + static_cast<long>(a));
      r.meshes.erase(r.meshes.begin() + static_cast<long>(i));
    }
  }
  for (auto it = r.rungs.begin(); it != r.rungs.end();)
    if (const auto n = diverged(it->second)) {
      note << (note.str().empty() ? "" : "; ") << it->first << " on " << n << " of " << kept.size()
           << " bags (left out)";
      it = r.rungs.erase(it);
    } else {
      ++it;
    }
  if (note.str().empty())
    return "";
  return "\n**Diverged runs** (exit 3, Run/Ledger limit; each run's `.diverged` file and log): " +
         note.str() + ".\n";
}

// A measure over the seeds of one mesh or rung.
coupling::Spread over_seeds(const std::vector<Measured>& runs, const Measure& q) {
  std::vector<double> v;
  for (const Measured& m : runs)
    v.push_back(q.of(m));
  return coupling::spread_of(v);
}

// The standard error of the mean per-seed change from `a` to `b` (0 with one seed).
double change_se(const std::vector<Measured>& a, const std::vector<Measured>& b, const Measure& q) {
  std::vector<double> d;
  for (std::size_t s = 0; s < a.size(); ++s)
    d.push_back(q.of(a[s]) - q.of(b[s]));
  return coupling::spread_of(d).standard_error();
}

// A measure's converged value from every mesh: cell sizes relative to the coarsest mesh's, as
// the cube root of the cell count (in-plane and through-thickness refinement alike).
ConvergedValue reference(const ConvergenceStudy& x, const Readings& r, const Measure& q) {
  std::vector<MeshValue> v;
  for (std::size_t i = 0; i < x.meshes.size(); ++i) {
    MeshValue m;
    m.h = std::cbrt(cells(x.meshes[0]) / cells(x.meshes[i]));
    m.mean = over_seeds(r.meshes[i], q).mean;
    if (i + 1 < x.meshes.size())
      m.change_se = change_se(r.meshes[i], r.meshes[i + 1], q);
    v.push_back(m);
  }
  return converged_value(v);
}

// A target's relative error against the reference and that error's uncertainty: the standard
// error of its per-bag differences from the finest mesh of the sequence (the same bags: what
// is left is their chaos, not their spread) and the reference's error, in quadrature.
std::pair<double, double> against(const std::vector<Measured>& runs, const Readings& r,
                                  std::size_t finest, const Measure& q, const ConvergedValue& ref) {
  return {(over_seeds(runs, q).mean - ref.value) / ref.value,
          std::hypot(change_se(runs, r.meshes[finest], q), ref.error) / std::fabs(ref.value)};
}

double mean_wall(const std::vector<Measured>& runs) {
  double w = 0;
  for (const Measured& m : runs)
    w += m.r.wall;
  return w / runs.size();
}

std::string percent(double v) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(std::fabs(100 * v) < 10 ? 2 : 1) << 100 * v << " %";
  return o.str();
}

void write_runs(const std::string& path, const ConvergenceStudy& x, const Readings& r,
                const std::vector<std::string>& modes) {
  dem::write_atomically(path, [&](std::ostream& o) {
    o << "target,mesh,unknowns,seed,peak_N,pulse_ms,impulse_Ns,deflection_mm,ledger_error,"
         "wall_s";
    for (const std::string& m : modes)
      o << ",load_factor_" << m;
    o << '\n' << std::setprecision(10);
    const auto row = [&](const std::string& target, const std::string& mesh, const Measured& m,
                         int seed) {
      o << target << ',' << mesh << ',' << m.r.dofs << ',' << seed << ',' << m.r.peak_n << ','
        << m.r.pulse_ms << ',' << m.r.impulse_ns << ',' << m.r.deflection_mm << ',' << m.r.ledger
        << ',' << m.r.wall;
      for (const std::string& mode : modes)
        o << ',' << (m.load_factor.count(mode) ? shown(m.load_factor.at(mode), 10) : "");
      o << '\n';
    };
    const std::vector<PlateMesh> meshes = every_mesh(x);
    for (std::size_t i = 0; i < meshes.size(); ++i)
      for (std::size_t s = 0; s < x.seeds.size(); ++s)
        row("plate", mesh_name(meshes[i]), r.meshes[i][s], x.seeds[s]);
    for (const auto& [rung, runs] : r.rungs)
      for (std::size_t s = 0; s < x.seeds.size(); ++s)
        row(rung, "", runs[s], x.seeds[s]);
  });
}

} // namespace

namespace {

// meshes.csv, converged.csv and rungs.csv: each measure on each mesh and rung against its
// converged value.
void write_tables(const std::string& stage, const ConvergenceStudy& x, const Readings& r,
                  const std::vector<Measure>& qs, const std::vector<ConvergedValue>& refs) {
  dem::write_atomically(stage + "/converged.csv", [&](std::ostream& o) {
    o << "measure,unit,value,error,order,how\n" << std::setprecision(10);
    for (std::size_t k = 0; k < qs.size(); ++k)
      o << qs[k].name << ',' << qs[k].unit << ',' << refs[k].value << ',' << refs[k].error << ','
        << refs[k].order << ',' << refs[k].how << '\n';
  });
  dem::write_atomically(stage + "/meshes.csv", [&](std::ostream& o) {
    o << "measure,mesh,in_sequence,unknowns,mean,sd,standard_error,error_vs_reference,"
         "error_uncertainty,wall_s\n"
      << std::setprecision(10);
    const std::vector<PlateMesh> meshes = every_mesh(x);
    for (std::size_t k = 0; k < qs.size(); ++k)
      for (std::size_t i = 0; i < meshes.size(); ++i) {
        const coupling::Spread s = over_seeds(r.meshes[i], qs[k]);
        const auto [e, u] = against(r.meshes[i], r, x.meshes.size() - 1, qs[k], refs[k]);
        o << qs[k].name << ',' << mesh_name(meshes[i]) << ','
          << (i < x.meshes.size() ? "yes" : "no") << ',' << r.meshes[i][0].r.dofs << ',' << s.mean
          << ',' << s.sd << ',' << s.standard_error() << ',' << e << ',' << u << ','
          << mean_wall(r.meshes[i]) << '\n';
      }
  });
  dem::write_atomically(stage + "/rungs.csv", [&](std::ostream& o) {
    o << "measure,rung,mean,sd,standard_error,error_vs_reference,error_uncertainty,wall_s\n"
      << std::setprecision(10);
    for (std::size_t k = 0; k < qs.size(); ++k)
      for (const auto& [rung, runs] : r.rungs) {
        if (!qs[k].on(rung))
          continue;
        const coupling::Spread s = over_seeds(runs, qs[k]);
        const auto [e, u] = against(runs, r, x.meshes.size() - 1, qs[k], refs[k]);
        o << qs[k].name << ',' << rung << ',' << s.mean << ',' << s.sd << ',' << s.standard_error()
          << ',' << e << ',' << u << ',' << mean_wall(runs) << '\n';
      }
  });
}

// The runs whose energy ledger is past `bound` of the incident energy, named (empty if none).
std::string ledger_warning(const ConvergenceStudy& x, const Readings& r, double bound) {
  std::ostringstream o;
  const auto check = [&](const std::string& what, const std::vector<Measured>& runs) {
    for (std::size_t s = 0; s < runs.size(); ++s)
      if (runs[s].r.ledger > bound)
        o << (o.str().empty() ? "" : ", ") << what << " seed " << x.seeds[s] << " ("
          << shown(runs[s].r.ledger, 3) << ")";
  };
  const std::vector<PlateMesh> meshes = every_mesh(x);
  for (std::size_t i = 0; i < meshes.size(); ++i)
    check("mesh " + mesh_name(meshes[i]), r.meshes[i]);
  for (const auto& [rung, runs] : r.rungs)
    check(rung, runs);
  if (o.str().empty())
    return "";
  return "\n**Warning:** the energy ledgers of these runs are past " + shown(bound) +
         " of the incident energy (Run/Ledger warning): " + o.str() +
         "; their measures are not to be trusted to that order (docs/reliability.md).\n";
}

// The report's table of one measure: each mesh and rung, its mean, its error against the
// converged value, its cost.
void measure_table(std::ostream& r, const ConvergenceStudy& x, const Readings& rd, const Measure& q,
                   const ConvergedValue& ref, double rigid_wall) {
  r << "\n### " << q.name << (q.unit.empty() ? "" : " (" + q.unit + ")")
    << "\n\nConverged: " << shown(ref.value) << " +- " << shown(ref.error, 2) << " (" << ref.how
    << ").\n\n"
    << "| target | unknowns | mean +- standard error | against the converged value | run (s) "
       "| x rigid |\n|---|---|---|---|---|---|\n";
  const auto line = [&](const std::string& name, const std::vector<Measured>& runs) {
    const coupling::Spread s = over_seeds(runs, q);
    const auto [e, u] = against(runs, rd, x.meshes.size() - 1, q, ref);
    const double w = mean_wall(runs);
    r << "| " << name << " | " << runs[0].r.dofs << " | " << shown(s.mean) << " +- "
      << shown(s.standard_error(), 2) << " | " << percent(e) << " +- " << percent(u) << " | "
      << shown(w, 3) << " | " << (rigid_wall > 0 ? shown(w / rigid_wall, 3) : "-") << " |\n";
  };
  const std::vector<PlateMesh> meshes = every_mesh(x);
  for (std::size_t i = 0; i < meshes.size(); ++i)
    line("plate " + mesh_name(meshes[i]) + (i < x.meshes.size() ? "" : " (beside)"), rd.meshes[i]);
  for (const auto& [rung, runs] : rd.rungs)
    if (q.on(rung))
      line(rung, runs);
}

// Each mesh's and rung's force windows against the finest mesh's, up to its ensemble-mean
// peak (coupling/loading_phase.h: the worst window's mean difference over the bags and its
// standard error, over the mean peak): what survives the bag's chaos, window by window.
std::string loading_phases(const ConvergenceStudy& x, const Readings& rd, const std::string& csv) {
  const auto windows = [](const std::vector<Measured>& runs) {
    std::vector<std::vector<double>> f;
    for (const Measured& m : runs)
      f.push_back(m.r.force);
    return f;
  };
  const auto finest = windows(rd.meshes[x.meshes.size() - 1]);
  std::ostringstream r, c;
  r << "\n### The loading phase against the finest mesh\n\nForce windows up to the finest "
       "mesh's mean peak; the worst window's mean difference over the bags +- its standard "
       "error, as a share of the mean peak:\n\n| target | worst window | difference |\n"
       "|---|---|---|\n";
  c << "target,peak_window,worst_window,mean,standard_error,bound\n" << std::setprecision(10);
  const auto line = [&](const std::string& name, const std::vector<Measured>& runs) {
    const coupling::LoadingPhase l = coupling::loading_phase_difference(windows(runs), finest);
    r << "| " << name << " | " << l.worst_window << " of " << l.peak_window << " | "
      << percent(l.mean) << " +- " << percent(l.standard_error) << " |\n";
    c << name << ',' << l.peak_window << ',' << l.worst_window << ',' << l.mean << ','
      << l.standard_error << ',' << l.bound() << '\n';
  };
  const std::vector<PlateMesh> meshes = every_mesh(x);
  for (std::size_t i = 0; i < meshes.size(); ++i)
    if (i != x.meshes.size() - 1)
      line("plate " + mesh_name(meshes[i]), rd.meshes[i]);
  for (const auto& [rung, runs] : rd.rungs)
    line(rung, runs);
  dem::write_text_atomically(csv, c.str());
  return r.str();
}

void write_report(const std::string& stage, const ConvergenceStudy& x, const Readings& rd,
                  const std::vector<Measure>& qs, const std::vector<ConvergedValue>& refs,
                  double seconds, const std::vector<Job>& jobs, const std::string& diverged) {
  const double rigid = rd.rungs.count("rigid plane") ? mean_wall(rd.rungs.at("rigid plane")) : 0;
  const PlateMesh own = coupling::plate_mesh(*coupling::read_plate_file(x.scene.target));
  std::ostringstream r;
  r << "# Mesh convergence of the full plate\n\nScene: `" << x.scene_path << "`; " << x.seeds.size()
    << " bag(s) (seeds";
  for (int seed : x.seeds)
    r << ' ' << seed;
  r << "); meshes (cells x, cells y, element layers):";
  for (const PlateMesh& m : x.meshes)
    r << ' ' << mesh_name(m);
  if (!x.also.empty()) {
    r << "; beside them, judged against their converged values:";
    for (const PlateMesh& m : x.also)
      r << ' ' << mesh_name(m);
  }
  r << " (a g: the in-plane grading, Mesh/Grading); " << shown(seconds, 3) << " s";
  std::size_t reused = 0;
  for (const Job& j : jobs)
    reused += fs::exists(j.dir + "/" + reused_note);
  if (reused)
    r << ", " << reused << " of the " << jobs.size() << " runs copied from `" << x.reuse
      << "` (the same scene file byte for byte and the same plate; each run's " << reused_note
      << "; their run times are those of the earlier study)";
  r << ".\n\n";
  const std::vector<PlateMesh> meshes = every_mesh(x);
  for (std::size_t i = 0; i < meshes.size(); ++i)
    if (mesh_name(meshes[i]) == mesh_name(own)) {
      r << "The scene's own mesh (" << mesh_name(own) << ") against the converged values:";
      for (std::size_t k = 0; k < qs.size(); ++k) {
        const auto [e, u] = against(rd.meshes[i], rd, x.meshes.size() - 1, qs[k], refs[k]);
        r << (k ? "; " : " ") << qs[k].name << ' ' << percent(e) << " +- " << percent(u);
      }
      r << ".\n";
    }
  r << diverged << ledger_warning(x, rd, x.scene.impact.ledger_warning);
  r << "\nEach error is the mean over the bags against the converged value, with the standard "
       "error of the per-bag differences from the finest mesh (the same bags) and the "
       "converged value's error in quadrature (docs/convergence.md). "
       "Index under the bag: each mode's largest failure index over the run and the plies on "
       "the columns within the bag's radius ("
    << shown(1e3 * bag_radius(x.scene), 3)
    << " mm) of the impact point. Load factor: the smallest over the run of the index's load "
       "factor (onset at 1) on every column the damage watch takes, out to 1.5 bag radii, "
       "which on a narrow window reaches its clamped edge.\n";
  if (x.seeds.size() > 1)
    r << loading_phases(x, rd, stage + "/loading.csv");
  for (std::size_t k = 0; k < qs.size(); ++k)
    measure_table(r, x, rd, qs[k], refs[k], rigid);
  dem::write_text_atomically(stage + "/report.md", r.str());
}

} // namespace

void run_convergence_study(const ConvergenceStudy& x) {
  const std::vector<std::string> modes = threshold_modes("any", x.scene);
  std::optional<coupling::ResultFolder> folder;
  coupling::on_every_job_rank_or_throw(coupling::caught([&] {
                                         if (coupling::job_rank() != 0)
                                           return;
                                         folder.emplace(x.out);
                                         make_jobs(x, folder->path(), true);
                                       }),
                                       "convergence");
  const std::string stage = coupling::from_first_job_rank(folder ? folder->path() : "");
  const std::vector<Job> jobs = make_jobs(x, stage, false);
  const double t0 = coupling::wall_clock();
  run_jobs(x, jobs, stage);
  if (coupling::job_rank() != 0)
    return;
  Readings rd = read_runs(x, jobs, modes);
  ConvergenceStudy y = x; // without the bags and targets that diverged
  const std::string diverged = drop_diverged(y, rd);
  const std::vector<Measure> qs = measures(modes);
  std::vector<ConvergedValue> refs;
  for (const Measure& q : qs)
    refs.push_back(reference(y, rd, q));
  write_runs(stage + "/runs.csv", y, rd, modes);
  write_tables(stage, y, rd, qs, refs);
  write_report(stage, y, rd, qs, refs, coupling::wall_clock() - t0, jobs, diverged);
  run_plot("plot_convergence.py", {stage + "/meshes.csv", stage + "/converged.csv",
                                   stage + "/rungs.csv", stage + "/convergence.png"});
  folder->commit();
  std::cout << "convergence: wrote " << x.out
            << "/report.md, converged.csv, meshes.csv, rungs.csv, runs.csv, loading.csv, "
               "convergence.png and "
               "each run's folder (mesh_<mesh>/seed<N>, rungs/<rung>/seed<N>)\n";
}

} // namespace softimpact::studies
