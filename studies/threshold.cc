#include "studies/threshold.h"

#include "coupling/job_ranks.h"
#include "coupling/plate_rungs.h"
#include "coupling/progress_line.h"
#include "coupling/result_folder.h"
#include "coupling/scene_file.h"
#include "coupling/target_choice.h"
#include "coupling/usage_error.h"
#include "dem/io.h"
#include "studies/child_process.h"
#include "studies/coupled_outputs.h"
#include "studies/plots.h"
#include "studies/rung_results.h"
#include "studies/side_by_side.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

namespace softimpact::studies {

namespace {

using coupling::UsageError;

// One child run of a seed's bisection, as its onset.csv and damage.csv tell it.
struct Trial {
  double speed = 0;   // [m/s]
  bool onset = false; // a mode of the study's reached a load factor of at most 1
  std::string mode;   // the first to reach it (the earliest window, then the smallest factor)
  double t_onset = 0; // [s]
  double force_at_onset = 0, peak_force = 0; // window means [N]
  double smallest_factor = 0;                // over the study's modes and the run
  bool diverged = false; // the run diverged (exit 3): no outcome, and no further trial
  double ledger = NAN;   // the run's ledger error (summary.csv's), of the incident energy
};

// A number for messages and tables, and one a child reads back to the same double.
std::string shown(double v) {
  std::ostringstream o;
  o << std::setprecision(4) << v;
  return o.str();
}
std::string exact(double v) {
  std::ostringstream o;
  o << std::setprecision(17) << v;
  return o.str();
}

double number(const std::string& cell) {
  return cell.empty() ? std::nan("") : std::stod(cell);
}

// The trial's outcome from its folder: onset.csv (mode, onset, window, t_s, F_N, x_m, y_m,
// z_m, ply, index, smallest_load_factor) for the study's modes, damage.csv's peak force.
Trial read_trial(const std::string& dir, double speed, const std::vector<std::string>& modes) {
  Trial t;
  t.speed = speed;
  t.smallest_factor = INFINITY;
  std::ifstream onset(dir + "/onset.csv");
  std::string line;
  std::getline(onset, line);
  long first_window = -1;
  while (std::getline(onset, line)) {
    const auto c = csv_cells(line);
    if (c.size() != 11 || std::find(modes.begin(), modes.end(), c[0]) == modes.end())
      continue;
    t.smallest_factor = std::min(t.smallest_factor, number(c[10]));
    if (c[1] != "yes")
      continue;
    const long window = std::stol(c[2]);
    if (!t.onset || window < first_window) {
      t.onset = true;
      first_window = window;
      t.mode = c[0];
      t.t_onset = number(c[3]);
      t.force_at_onset = number(c[4]);
    }
  }
  std::ifstream damage(dir + "/damage.csv");
  std::getline(damage, line);
  while (std::getline(damage, line)) {
    const auto c = csv_cells(line);
    if (c.size() > 2)
      t.peak_force = std::max(t.peak_force, number(c[2]));
  }
  const std::string summary = dir + "/summary.csv";
  t.ledger = number_in(first_row(summary), "ledger_error", "threshold: " + summary);
  return t;
}

// What a seed's bisection found.
struct SeedThreshold {
  int seed = 0;
  std::vector<Trial> trials;
  double low = 0, high = 0; // the final bracket: no onset at low, onset at high [m/s]
  std::string statement;    // "bracketed", or why there is no threshold
  const Trial* at_onset() const {
    for (const Trial& t : trials)
      if (t.onset && t.speed == high)
        return &t;
    return nullptr;
  }
};

std::string speed_folder(double v) {
  char name[64];
  std::snprintf(name, sizeof name, "v%.4f", v);
  return name;
}

std::string program() {
  return executable_dir() + "/softimpact";
}

// One seed's bisection, its runs one after another in dir (seed<N>/v<speed>): its trials (what
// they bracket is read from them, read_seed).
std::vector<Trial> bisect(const ThresholdStudy& x, const std::vector<std::string>& modes,
                          const std::string& scene_copy, int seed, const std::string& dir) {
  std::vector<Trial> trials;
  const auto trial = [&](double v) {
    const std::string out = dir + "/" + speed_folder(v);
    std::vector<std::string> argv = {program(),  "run",
                                     scene_copy, "--no-limits",
                                     "--target", coupling::name_of(x.rung),
                                     "--seed",   std::to_string(seed),
                                     "--speed",  exact(v),
                                     "--out",    out};
    if (!x.scene.cache_directory.empty())
      argv.insert(argv.end(), {"--cache-dir", x.scene.cache_directory});
    const int status = run_program(argv, "", false, out + ".log");
    if (status == 3) { // diverged: the seed's bisection ends there, the others go on
      Trial t;
      t.speed = v;
      t.diverged = true;
      trials.push_back(t);
      return false;
    }
    if (status != 0) {
      const std::string m = "threshold: the run at " + shown(v) + " m/s of seed " +
                            std::to_string(seed) + " (" + out + ") failed (" +
                            how_it_ended(status) + "): " + last_line(out + ".log");
      if (status == 2)
        throw UsageError(m);
      throw std::runtime_error(m);
    }
    trials.push_back(read_trial(out, v, modes));
    return trials.back().onset;
  };
  const auto diverged = [&] { return !trials.empty() && trials.back().diverged; };
  double lo = x.low, hi = x.high;
  if (!trial(hi) || diverged() || trial(lo))
    return trials; // no onset up to HI, a divergence, or onset already at LO
  while (hi - lo > x.resolution && !diverged()) {
    const double mid = 0.5 * (lo + hi);
    if (trial(mid))
      hi = mid;
    else if (!diverged())
      lo = mid;
  }
  return trials;
}

void write_trials(const std::string& path, int seed, const std::vector<Trial>& trials) {
  dem::write_atomically(path, [&](std::ostream& o) {
    o << "seed,speed_m_s,onset,mode,t_onset_s,F_onset_N,peak_F_N,smallest_load_factor,"
         "ledger_error\n"
      << std::setprecision(10);
    for (const Trial& t : trials) {
      const char* outcome = t.diverged ? "diverged" : t.onset ? "yes" : "no";
      o << seed << ',' << t.speed << ',' << outcome << ',' << t.mode << ','
        << (t.onset ? exact(t.t_onset) : "") << ',' << (t.onset ? exact(t.force_at_onset) : "")
        << ',' << (t.diverged ? "" : exact(t.peak_force)) << ','
        << (t.diverged ? "" : exact(t.smallest_factor)) << ','
        << (t.diverged ? "" : exact(t.ledger)) << '\n';
    }
  });
}

// A seed's trials back from its trials.csv (rank 0 reads every rank's).
SeedThreshold read_seed(const std::string& path, int seed, const ThresholdStudy& x) {
  SeedThreshold r;
  r.seed = seed;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const auto c = csv_cells(line);
    if (c.size() != 9)
      throw std::runtime_error("threshold: " + path + " does not read: '" + line + "'");
    Trial t;
    t.speed = number(c[1]);
    t.onset = c[2] == "yes";
    t.diverged = c[2] == "diverged";
    t.mode = c[3];
    t.t_onset = number(c[4]);
    t.force_at_onset = number(c[5]);
    t.peak_force = number(c[6]);
    t.smallest_factor = number(c[7]);
    t.ledger = number(c[8]);
    r.trials.push_back(t);
  }
  for (const Trial& t : r.trials)
    if (t.diverged) {
      r.statement = "the run at " + shown(t.speed) + " m/s diverged (seed" + std::to_string(seed) +
                    "/" + speed_folder(t.speed) +
                    ".log): no threshold; lower --speeds' HI or the scene's time step";
      r.low = r.high = NAN;
      return r;
    }
  // The bracket again: the fastest trial without onset and the slowest with it.
  double lo = -INFINITY, hi = INFINITY;
  for (const Trial& t : r.trials) {
    if (t.onset)
      hi = std::min(hi, t.speed);
    else
      lo = std::max(lo, t.speed);
  }
  if (!std::isfinite(hi)) {
    r.statement = "no onset up to " + shown(x.high) + " m/s (--speeds' HI)";
    r.low = lo;
    r.high = NAN;
  } else if (!std::isfinite(lo)) {
    r.statement = "onset already at " + shown(x.low) + " m/s (--speeds' LO)";
    r.low = NAN;
    r.high = hi;
  } else {
    r.statement = lo < hi ? "bracketed"
                          : "not monotone: onset at " + shown(hi) + " m/s but none at " + shown(lo);
    r.low = lo;
    r.high = hi;
  }
  return r;
}

struct Spread {
  std::size_t n = 0;
  double mean = NAN, sd = NAN, se = NAN;
};

Spread spread_of(const std::vector<double>& v) {
  Spread s;
  s.n = v.size();
  if (v.empty())
    return s;
  double sum = 0;
  for (double x : v)
    sum += x;
  s.mean = sum / v.size();
  if (v.size() < 2)
    return s;
  double ss = 0;
  for (double x : v)
    ss += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(ss / (v.size() - 1));
  s.se = s.sd / std::sqrt(double(v.size()));
  return s;
}

// The trials whose energy ledger is past `bound` of the incident energy, named (empty if none):
// their onsets are not to be trusted to that order.
std::string ledger_warning(const std::vector<SeedThreshold>& seeds, double bound) {
  std::ostringstream o;
  for (const SeedThreshold& s : seeds)
    for (const Trial& t : s.trials)
      if (t.ledger > bound)
        o << (o.str().empty() ? "" : ", ") << "seed " << s.seed << " at " << shown(t.speed)
          << " m/s (" << shown(t.ledger) << ")";
  if (o.str().empty())
    return "";
  return "\n**Warning:** the energy ledgers of these trials are past " + shown(bound) +
         " of the incident energy (Run/Ledger warning): " + o.str() +
         "; their onsets are not to be trusted to that order (docs/reliability.md).\n";
}

void write_outputs(const std::string& stage, const ThresholdStudy& x,
                   const std::vector<SeedThreshold>& seeds, double seconds) {
  std::vector<double> thresholds, forces;
  dem::write_atomically(stage + "/threshold.csv", [&](std::ostream& o) {
    o << "seed,threshold_m_s,low_m_s,high_m_s,statement,mode,F_onset_N,peak_F_N,trials\n"
      << std::setprecision(10);
    for (const SeedThreshold& s : seeds) {
      const Trial* t = s.at_onset();
      const bool found = s.statement == "bracketed";
      if (found) {
        thresholds.push_back(0.5 * (s.low + s.high));
        forces.push_back(t->force_at_onset);
      }
      o << s.seed << ',' << (found ? exact(0.5 * (s.low + s.high)) : "") << ','
        << (std::isnan(s.low) ? "" : exact(s.low)) << ','
        << (std::isnan(s.high) ? "" : exact(s.high)) << ',' << s.statement << ','
        << (t ? t->mode : "") << ',' << (t ? exact(t->force_at_onset) : "") << ','
        << (t ? exact(t->peak_force) : "") << ',' << s.trials.size() << '\n';
    }
  });
  const Spread v = spread_of(thresholds), f = spread_of(forces);
  std::ostringstream r;
  r << std::setprecision(4) << "# Threshold speed of damage onset\n\n"
    << "Scene: `" << x.scene_path << "`, on the "
    << (x.rung == coupling::TargetType::plate ? "full plate" : "modal rung")
    << "; modes: " << x.mode << "; speeds bracketed between " << x.low << " and " << x.high
    << " m/s by bisection to " << x.resolution << " m/s; " << seeds.size() << " bag(s), " << seconds
    << " s.\n\n"
    << "| seed | threshold (m/s) | bracket (m/s) | first mode | force at onset (N) | statement |\n"
    << "|---|---|---|---|---|---|\n";
  for (const SeedThreshold& s : seeds) {
    const Trial* t = s.at_onset();
    r << "| " << s.seed << " | "
      << (s.statement == "bracketed" ? shown(0.5 * (s.low + s.high)) : "-") << " | " << s.low
      << " to " << s.high << " | " << (t ? t->mode : "-") << " | "
      << (t ? shown(t->force_at_onset) : "-") << " | " << s.statement << " |\n";
  }
  r << "\n";
  if (v.n)
    r << "Threshold over the " << v.n << " bracketed bag(s): " << v.mean << " m/s"
      << (v.n > 1 ? ", standard deviation " + shown(v.sd) + ", standard error " + shown(v.se) : "")
      << "; force at onset " << f.mean << " N"
      << (f.n > 1 ? " (standard deviation " + shown(f.sd) + ")" : "") << ".\n";
  else
    r << "No bag's onset was bracketed: no threshold (see each statement).\n";
  r << ledger_warning(seeds, x.scene.impact.ledger_warning);
  r << "\nThe threshold is the middle of the final bracket (no onset at its low end, onset at "
       "its high end), within half the resolution of the bisection's last two trials; the "
       "bisection takes onset to grow with the speed. Onset only: the plate stays linear "
       "elastic (docs/damage.md).\n";
  dem::write_text_atomically(stage + "/report.md", r.str());
  run_plot("plot_threshold.py", {stage + "/threshold.csv", stage + "/threshold.png", x.mode});
  std::cout << r.str().substr(r.str().find("| seed"));
}

} // namespace

std::vector<std::string> threshold_modes(const std::string& mode, const coupling::Scene& s) {
  std::vector<std::string> plate;
  try {
    plate = coupling::plate_damage_modes(*coupling::read_plate_file(s.target));
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  // any: every mode of the plate but the two other criteria of a laminate's plies (Tsai-Wu
  // and maximum stress judge what Hashin's modes judge); matrix, fibre: Hashin's pairs.
  const auto in_group = [&](const std::string& m) {
    if (mode == "any")
      return m != "tsai_wu" && m != "max_stress";
    if (mode == "matrix" || mode == "fibre")
      return m.rfind(mode + "_", 0) == 0;
    return m == mode;
  };
  std::vector<std::string> chosen;
  for (const std::string& m : plate)
    if (in_group(m))
      chosen.push_back(m);
  if (!chosen.empty())
    return chosen;
  const bool laminate = std::find(plate.begin(), plate.end(), "matrix_tension") != plate.end();
  std::string allowed = laminate ? "any, matrix, fibre" : "any";
  for (const std::string& m : plate)
    allowed += ", " + m;
  throw UsageError("--mode " + mode + ": not a mode of " +
                   (laminate ? std::string("this laminate") : std::string("an isotropic plate")) +
                   " (allowed: " + allowed + ")");
}

coupling::TargetType threshold_rung(const coupling::Scene& s, const std::string& name) {
  using coupling::TargetType;
  const std::string entry = name.empty() ? "Target/Type" : "--target";
  const TargetType t = name.empty() ? s.target.type : coupling::target_type(name, entry);
  if (t == TargetType::plate || t == TargetType::automatic)
    return TargetType::plate;
  if (t == TargetType::modal_plate)
    return t;
  throw UsageError("threshold: " + entry + (name.empty() ? " = " : " '") + coupling::name_of(t) +
                   (name.empty() ? "" : "'") +
                   " has no ply stresses (allowed: plate, modal plate, or auto, which the "
                   "threshold takes as the full plate)");
}

void check_threshold_study(const ThresholdStudy& x) {
  const coupling::Scene& s = x.scene;
  if (!s.units.active())
    throw UsageError("threshold: the scene needs its physical units (Units: Length, Mass, "
                     "Stiffness > 0): the plate and the speeds are in SI");
  if (x.rung != coupling::TargetType::plate && x.rung != coupling::TargetType::modal_plate)
    throw UsageError("threshold: its rung is " + coupling::name_of(x.rung) +
                     ", which has no ply stresses (allowed: plate, modal plate)");
  coupling::check_target(s.target);
  if (!(x.low > 0 && x.high > x.low))
    throw UsageError("--speeds " + shown(x.low) + "," + shown(x.high) +
                     ": needs 0 < LO < HI [m/s]");
  if (!(x.resolution > 0 && x.resolution < x.high - x.low))
    throw UsageError("--resolution " + shown(x.resolution) +
                     ": needs 0 < resolution < HI - LO = " + shown(x.high - x.low) + " m/s");
  if (!s.particles_file.empty() && x.seeds.size() > 1)
    throw UsageError("--seeds: the scene's bag is read from Impactor/Particles file = " +
                     s.particles_file + ", which no seed changes");
  threshold_modes(x.mode, s);
}

int threshold_trials(const ThresholdStudy& x) {
  return 2 + static_cast<int>(std::ceil(std::log2((x.high - x.low) / x.resolution)));
}

void run_threshold_study(const ThresholdStudy& x) {
  const std::vector<std::string> modes = threshold_modes(x.mode, x.scene);
  std::optional<coupling::ResultFolder> folder;
  const auto make = [&] {
    if (coupling::job_rank() != 0)
      return;
    folder.emplace(x.out);
    const std::string& stage = folder->path();
    // The trials' scene: the given one as read (includes in place, paths absolute), without
    // the ParaView series (a frame per window of every trial is not what a threshold needs).
    dem::write_text_atomically(stage + "/scene.prm",
                               coupling::scene_text(x.scene_path).text +
                                   "\nsubsection Run\n  set Snapshots = false\n"
                                   "  set Damage = true\nend\n");
    for (int seed : x.seeds)
      coupling::make_directory(stage + "/seed" + std::to_string(seed));
  };
  coupling::on_every_job_rank_or_throw(coupling::caught(make), "threshold");
  const std::string stage = coupling::from_first_job_rank(folder ? folder->path() : "");
  const double t0 = coupling::wall_clock();
  run_share_on_ranks(x.jobs, x.seeds.size(), "threshold", "seeds", [&](std::size_t task) {
    const int seed = x.seeds[task];
    const std::string dir = stage + "/seed" + std::to_string(seed);
    write_trials(dir + "/trials.csv", seed, bisect(x, modes, stage + "/scene.prm", seed, dir));
  });
  if (coupling::job_rank() != 0)
    return;
  std::vector<SeedThreshold> seeds;
  for (int seed : x.seeds)
    seeds.push_back(read_seed(stage + "/seed" + std::to_string(seed) + "/trials.csv", seed, x));
  write_outputs(stage, x, seeds, coupling::wall_clock() - t0);
  folder->commit();
  std::cout << "threshold: wrote " << x.out
            << "/threshold.csv, report.md, threshold.png and seed<N>/ (trials.csv, each "
               "trial's run folder and log)\n";
}

} // namespace softimpact::studies
