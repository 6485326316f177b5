// `softimpact threshold`: the lowest impact speed of damage onset on the plate, per bag seed, by
// bisection (studies/threshold.h), with its mean and spread, the force at onset and a chart.
#include "studies/threshold.h"
#include "apps/commands.h"
#include "coupling/job_ranks.h"
#include "coupling/result_folder.h"
#include "studies/coupled_experiment.h"

#include <algorithm>
#include <thread>

namespace softimpact::app {

int threshold_command(const Args& arguments) {
  const Options o(arguments,
                  {"--out", "--scene", "--mode", "--speeds", "--resolution", "--seeds", "--jobs",
                   "--cache-dir", "--max-hours", "--target"},
                  {"--no-limits"}, 0);
  if (!o.has("--out"))
    throw UsageError("--out DIR is required (softimpact threshold --out DIR [--scene FILE] "
                     "[--mode any|delamination|matrix|fibre] [--speeds LO,HI] [--seeds LIST] "
                     "[--target plate|'modal plate'])");
  ThresholdStudy x;
  x.out = o.get("--out");
  check_output_directory(x.out, "--out");
  x.scene = study_scene(o, x.scene_path);
  x.mode = o.get("--mode", "any");
  try {
    x.rung = threshold_rung(x.scene, o.get("--target", ""));
  } catch (const std::invalid_argument& e) { // an unknown rung's name
    throw UsageError(e.what());
  }
  const std::vector<double> speeds = o.get_double_list("--speeds", {10, 80}, 1e-6, 1e4);
  if (speeds.size() != 2)
    throw UsageError("--speeds needs two speeds LO,HI [m/s], got " + std::to_string(speeds.size()));
  x.low = speeds[0];
  x.high = speeds[1];
  x.resolution = o.get_double("--resolution", (x.high - x.low) / 64, 1e-9, 1e4);
  x.seeds = distinct_seeds(o, static_cast<int>(x.scene.grains.seed));
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  x.jobs = static_cast<int>(o.get_whole(
      "--jobs", std::max(1u, cores / static_cast<unsigned>(coupling::job_ranks_here())), 1, 64));
  check_threshold_study(x);
  // Every trial of every seed: the plate run at the highest speed, as many times over.
  coupling::on_every_job_rank_or_throw(coupling::caught([&] {
                                         std::vector<RunDemand> demand;
                                         for (int seed : x.seeds) {
                                           Scene one = with_bag_seed(x.scene, seed);
                                           one.target.type = x.rung;
                                           one.impact.speed = x.high / one.units.velocity();
                                           for (RunDemand& c : cube_demand(one, one.carve.radius))
                                             demand.push_back(std::move(c));
                                           for (int k = 0; k < threshold_trials(x); ++k)
                                             demand.push_back(run_demand(one, true));
                                         }
                                         check_fits_here(o, demand, x.jobs * coupling::job_size(),
                                                         x.out);
                                       }),
                                       "threshold");
  run_threshold_study(x);
  return 0;
}

} // namespace softimpact::app
