#include "studies/coupled_experiment.h"

#include "coupling/bags.h"
#include "coupling/job_ranks.h"
#include "coupling/model_ladder.h"
#include "coupling/progress_line.h"
#include "coupling/result_folder.h"
#include "coupling/scene_file.h"
#include "dem/io.h"
#include "studies/child_process.h"
#include "studies/coupled_ensemble.h"
#include "studies/coupled_outputs.h"
#include "studies/plots.h"
#include "studies/side_by_side.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <optional>
#include <unistd.h>

namespace softimpact::studies {

namespace fs = std::filesystem;
using namespace coupling;

namespace {

// auto's criteria need the bag's mass: the seed's bag, from its cube (which the runs then
// find in the cache).
SeedRun prepare_seed(const Scene& base, int seed) {
  const Scene s = with_bag_seed(base, seed);
  const dem::Impactor bag = scene_bag(s);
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
  auto fill_my_cubes = [&] {
    std::vector<Scene> mine;
    for (std::size_t k : coupling::this_ranks_share(list.size()))
      mine.push_back(with_bag_seed(s, list[k]));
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
  const std::vector<std::size_t> mine = coupling::this_ranks_share(rungs.size() * seeds.size());
  std::vector<int> status(mine.size(), -1);
  auto dir_of = [&](std::size_t task) {
    return dirs[task % seeds.size()] + "/" + rung_folder(rungs[task / seeds.size()]);
  };
  auto name_of = [&](std::size_t task) {
    return "seed" + std::to_string(seeds[task % seeds.size()].seed) + "_" +
           rung_folder(rungs[task / seeds.size()]);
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

void report_to_terminal(const std::vector<SeedRun>& seeds, bool ensemble, const std::string& out,
                        double seconds, int ranks, double ledger_bound) {
  for (const SeedRun& r : seeds)
    for (const RungResult& x : r.rows)
      std::cout << "  " << (ensemble ? "seed " + std::to_string(r.seed) + " " : "") << std::setw(12)
                << x.rung << ": peak " << x.peak_n << " N at " << x.t_max_ms << " ms, pulse "
                << x.pulse_ms << " ms, largest deflection " << x.deflection_mm << " mm, ledger "
                << x.ledger
                << (x.ledger > ledger_bound ? " (warning: past Run/Ledger warning)" : "") << ", "
                << x.wall << " s\n";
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

// Rank 0 makes the result folder's stage (coupling/result_folder.h) beside `out`, with the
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
    // As .prm text, includes in place and paths absolute: the copy reads as the scene did.
    dem::write_text_atomically(stage + "/scene.prm", coupling::scene_text(scene_path).text);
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

// The children's command, but for the target and the folder: the stage's copy of the scene.
// Their resources were checked here, all of them together (--no-limits).
std::vector<std::string> child_command(const std::string& stage, const Scene& s) {
  std::vector<std::string> base = {rung_program(), "run", stage + "/scene.prm", "--no-limits"};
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

// The runs into the stage's folders, from every rank.
void run_all(const CoupledExperiment& x, const std::vector<SeedRun>& seeds,
             const std::vector<std::string>& dirs, const std::string& stage,
             const Checkpoints& saves, bool resumed) {
  const std::vector<std::string> base = child_command(stage, x.scene);
  keeping_saves_only_on_resume(saves, resumed, [&] {
    coupling::on_every_job_rank_or_throw(coupling::caught([&] {
                                           if (saves.on()) { // the children's folders go inside
                                             saves.open();
                                             make_directory(saves.path("runs"));
                                           }
                                           run_children(base, seeds, dirs, x.seeds_given, x.jobs,
                                                        saves, x.save_every);
                                         }),
                                         "coupled");
  });
}

} // namespace

std::string default_coupled_scene() {
  return shared_file("coupled_plate.prm");
}

void check_coupled_scene(const Scene& s, bool seeds_given) {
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
  if (seeds_given && !s.particles_file.empty())
    throw UsageError(
        "--seeds: the scene's bag is read from Impactor/Particles file = " + s.particles_file +
        ", which no seed changes (allowed: --seeds with a bag "
        "carved from the cube)");
}

// Every (seed, rung) run and every cube to compact: what the command asks of the machine.
std::vector<RunDemand> coupled_demand(const Scene& s, const std::vector<int>& seeds) {
  std::vector<RunDemand> d;
  for (int seed : seeds) {
    Scene one = with_bag_seed(s, seed);
    for (RunDemand& c : cube_demand(one, one.carve.radius))
      d.push_back(std::move(c));
    for (const std::string& r : coupling::ladder_rungs()) {
      one.target.type = coupling::target_type(r, "the ladder");
      d.push_back(run_demand(one, true));
    }
  }
  return d;
}

void run_coupled_experiment(const CoupledExperiment& x, const Checkpoints& saves, bool resumed) {
  const int ranks = coupling::job_size(), rank = coupling::job_rank();
  const Scene& s = x.scene;
  const bool ensemble = x.seeds_given && x.seeds.size() > 1;
  std::vector<SeedRun> seeds = prepare_seeds(s, x.seeds, x.jobs);
  if (rank == 0)
    std::cout << seeds.front().criteria_text << "\n";
  // Everything is made in a folder beside `out` and moved into place once whole: a run that
  // fails (a child refuses the scene, or dies) leaves no folder and the previous results.
  std::optional<ResultFolder> result;
  const std::string stage = make_stage(result, x.out, x.scene_path, seeds, ensemble);
  std::vector<std::string> dirs;
  for (const SeedRun& r : seeds)
    dirs.push_back(ensemble ? stage + "/seed" + std::to_string(r.seed) : stage);
  const double t0 = wall_clock();
  run_all(x, seeds, dirs, stage, saves, resumed);
  if (rank != 0)
    return; // rank 0 reads every rank's runs and writes the results once
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    for (const std::string& r : coupling::ladder_rungs())
      seeds[k].rows.push_back(read_rung(dirs[k] + "/" + rung_folder(r), r, s.units));
    write_seed_outputs(dirs[k], seeds[k], s);
  }
  if (ensemble)
    write_coupled_ensemble(stage, seeds, s.target.tolerance, s.impact.ledger_warning);
  result->commit();
  saves.remove();
  report_to_terminal(seeds, ensemble, x.out, wall_clock() - t0, ranks, s.impact.ledger_warning);
}

} // namespace softimpact::studies
