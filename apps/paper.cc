// `softimpact paper`: the seven rigid-target runs of Table 1, their figures and a report that
// checks the paper's seven statements (docs/model.md section 7) against our numbers
// (studies/paper_study.h; over several bags, studies/paper_ensemble.h).
#include "apps/commands.h"
#include "coupling/job_ranks.h"
#include "coupling/result_folder.h"
#include "studies/paper_ensemble.h"
#include "studies/paper_study.h"

#include <algorithm>
#include <thread>

namespace softimpact::app {

namespace {

// Tests side by side on this rank: the machine's share of the cores under mpirun, unless
// --jobs says.
int jobs_per_rank(int jobs, bool given) {
  return given ? jobs : std::max(1, jobs / coupling::job_ranks_here());
}

} // namespace

int paper_command(const Args& given) {
  // --resume OUT: the arguments it was started with (coupling/checkpoints.h).
  const CommandLine line =
      command_line("paper", given, {"--threads", "--jobs", "--checkpoint-every", "--max-hours"},
                   {"--no-limits"});
  const Options o(line.args,
                  {"--out", "--tests", "--cache-dir", "--dt", "--threads", "--jobs", "--max-steps",
                   "--target-overlap", "--stop-fraction", "--seeds", "--max-hours",
                   "--checkpoint-every"},
                  {"--repulsive-only", "--no-limits"}, 0);
  if (!o.has("--out"))
    throw UsageError("--out DIR is required (softimpact paper --out DIR)");
  const std::string dir = o.get("--out");
  check_output_directory(dir, "--out");
  const Checkpoints saves(checkpoint_policy(o), "paper", dir, line, "", "", "");
  std::vector<int> tests = o.get_int_list("--tests", {1, 2, 3, 4, 5, 6, 7}, 1, 7);
  std::sort(tests.begin(), tests.end());
  tests.erase(std::unique(tests.begin(), tests.end()), tests.end());
  Scene base = default_scene();
  if (o.has("--cache-dir"))
    base.cache_directory = o.get("--cache-dir");
  base.impact.dt = o.get_double("--dt", base.impact.dt, 1e-4, 10);
  base.threads = static_cast<int>(o.get_whole("--threads", base.threads, 1, 256));
  // Tests run side by side, one thread each by default: independent runs share nothing, so
  // each keeps its core's speed and its bits.
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int side_by_side =
      static_cast<int>(o.get_whole("--jobs", std::max(1, cores / base.threads), 1, 64));
  const int jobs = std::min<int>(side_by_side, static_cast<int>(tests.size()));
  // The paper stops "after a maximal number of iterations" too: with the paper's rule alone
  // (--stop-fraction 0), alpha = 0.9 keeps grains stuck to the target for ever
  // (docs/reproduction.md); 250000 steps is 1.5 times the longest contact that ends by itself.
  base.impact.max_steps = static_cast<long>(o.get_whole("--max-steps", 250000, 1, 1e9));
  // A run also stops once its load has died out: windows at or below 1 % of the peak for
  // Delta T_arret. Below the 2 % that bounds the pulse, so the stop cannot fall inside it.
  base.impact.stop_force_fraction = o.get_double("--stop-fraction", 0.01, 0, 0.019);
  if (o.has("--repulsive-only"))
    base.contact.min_force = 0.0;
  // How much compaction pressure the carved bag keeps (docs/reproduction.md).
  base.compaction.target_overlap =
      o.get_double("--target-overlap", base.compaction.target_overlap, 1e-6, 0.1);
  steps_per_window_or_throw(base.impact.window, base.impact.dt);
  // An ensemble of bags: each seed draws its own radii and grid jitter, so its own cube (and
  // bags). A bag is chaotic (docs/speed_accuracy.md): a verdict that one bag gives may not
  // survive another, and the spread over seeds says which ones do.
  const std::vector<int> seeds = distinct_seeds(o, static_cast<int>(base.grains.seed));
  // Under mpirun the bags are spread over the ranks, each rank's study the bits of a serial
  // one, and rank 0 writes the ensemble.
  coupling::on_every_job_rank_or_throw(coupling::caught([&] {
                                         check_fits_here(o, paper_demand(base, tests, seeds),
                                                         jobs * coupling::job_size(), dir);
                                       }),
                                       "paper");
  const int rank_jobs = jobs_per_rank(jobs, o.has("--jobs")); // collective: every rank asks
  const int rank_cubes = jobs_per_rank(side_by_side, o.has("--jobs")); // bags' cubes at a time
  try {
    if (seeds.size() == 1) {
      base = with_bag_seed(base, seeds.front());
      if (coupling::job_rank() == 0) // one bag: one rank
        run_paper_study(base, tests, rank_jobs, dir, saves, "");
    } else {
      run_paper_ensemble(base, tests, seeds, {rank_jobs, rank_cubes}, dir, saves);
    }
  } catch (const dem::Diverged&) {
    saves.remove(); // it would diverge again
    throw;
  }
  if (coupling::job_rank() == 0)
    saves.remove();
  return 0;
}

} // namespace softimpact::app
