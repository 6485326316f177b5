// `softimpact coupled`: the coupled composite-plate experiment (studies/coupled_experiment.h):
// the scene on the rigid plane and every rung, side by side, and its summary, report and
// charts; over several bags with --seeds.
#include "apps/commands.h"
#include "coupling/job_ranks.h"
#include "coupling/result_folder.h"
#include "coupling/scene_file.h"
#include "dem/io.h"
#include "studies/coupled_experiment.h"

#include <algorithm>
#include <filesystem>
#include <thread>

namespace softimpact::app {

namespace {

// The call's options, read (and refused) before anything is written.
CoupledExperiment experiment_of(const Options& o) {
  CoupledExperiment x;
  x.out = o.get("--out");
  check_output_directory(x.out, "--out");
  // Under mpirun the ranks on one machine share its cores.
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  x.jobs = static_cast<int>(o.get_whole(
      "--jobs", std::max(1u, cores / static_cast<unsigned>(coupling::job_ranks_here())), 1, 64));
  x.scene_path = o.has("--scene") ? o.get("--scene") : default_coupled_scene();
  x.scene = read_scene(x.scene_path);
  if (o.has("--cache-dir"))
    x.scene.cache_directory = o.get("--cache-dir");
  x.seeds_given = o.has("--seeds");
  x.save_every = o.get("--checkpoint-every");
  return x;
}

} // namespace

int coupled_command(const Args& arguments) {
  // --resume OUT: the arguments it was started with (coupling/checkpoints.h).
  const CommandLine line = command_line(
      "coupled", arguments, {"--jobs", "--checkpoint-every", "--max-hours"}, {"--no-limits"});
  const Options o(
      line.args,
      {"--out", "--scene", "--jobs", "--cache-dir", "--seeds", "--max-hours", "--checkpoint-every"},
      {"--no-limits"}, 0);
  if (!o.has("--out"))
    throw UsageError("--out DIR is required (softimpact coupled --out DIR [--scene FILE])");
  CoupledExperiment x = experiment_of(o);
  // Each run saves its own states (run --checkpoint-every); the folder keeps them and the
  // command (its scene's own bytes too, when given: the stage gets the same copy on a resume).
  const std::string given = o.get("--scene");
  const CheckpointPolicy policy = checkpoint_policy(o);
  const Checkpoints saves(
      policy, "coupled", x.out, line, given, "scene.prm",
      given.empty() || line.resumed || !policy.on() ? "" : coupling::scene_text(given).text,
      coupling::named_files(x.scene));
  check_coupled_scene(x.scene, x.seeds_given);
  x.seeds = distinct_seeds(o, static_cast<int>(x.scene.grains.seed));
  coupling::on_every_job_rank_or_throw(coupling::caught([&] {
                                         check_fits_here(o, coupled_demand(x.scene, x.seeds),
                                                         x.jobs * coupling::job_size(), x.out);
                                       }),
                                       "coupled");
  run_coupled_experiment(x, saves, line.resumed);
  return 0;
}

} // namespace softimpact::app
