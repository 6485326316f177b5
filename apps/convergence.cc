// `softimpact convergence`: the full plate's mesh convergence under the bag, with the other
// rungs against the converged reference (studies/mesh_convergence.h).
#include "apps/commands.h"
#include "coupling/job_ranks.h"
#include "coupling/result_folder.h"
#include "studies/coupled_experiment.h"
#include "studies/mesh_convergence.h"

#include <algorithm>
#include <filesystem>
#include <thread>

namespace softimpact::app {

int convergence_command(const Args& arguments) {
  const Options o(arguments,
                  {"--out", "--scene", "--meshes", "--also", "--reuse", "--seeds", "--jobs",
                   "--cache-dir", "--max-hours"},
                  {"--no-limits", "--no-rungs"}, 0);
  if (!o.has("--out"))
    throw UsageError("--out DIR is required (softimpact convergence --out DIR [--scene FILE] "
                     "[--meshes CXxCYxL,..] [--also CXxCYxLgR,..] [--reuse DIR] [--seeds LIST] "
                     "[--jobs N] [--no-rungs])");
  ConvergenceStudy x;
  x.out = o.get("--out");
  check_output_directory(x.out, "--out");
  x.scene = study_scene(o, x.scene_path);
  x.meshes = o.has("--meshes") ? parse_meshes(o.get("--meshes"), "--meshes")
                               : std::vector<coupling::PlateMesh>{};
  if (o.has("--also"))
    x.also = parse_meshes(o.get("--also"), "--also");
  x.seeds = distinct_seeds(o, static_cast<int>(x.scene.grains.seed));
  if (o.has("--reuse")) {
    x.reuse = o.get("--reuse");
    if (!std::filesystem::is_directory(x.reuse))
      throw UsageError("--reuse " + x.reuse +
                       ": not a folder (allowed: an earlier convergence study's result folder)");
  }
  x.rungs = !o.has("--no-rungs");
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  x.jobs = static_cast<int>(o.get_whole(
      "--jobs", std::max(1u, cores / static_cast<unsigned>(coupling::job_ranks_here())), 1, 64));
  if (x.meshes.empty() && (x.scene.target.type == coupling::TargetType::plate ||
                           x.scene.target.type == coupling::TargetType::automatic))
    x.meshes = default_meshes(x.scene);
  check_convergence_study(x);
  // Every run: the finest plate's demand for each of them, the cubes once per seed.
  coupling::on_every_job_rank_or_throw(
      coupling::caught([&] {
        std::vector<RunDemand> demand;
        const auto plates = mesh_plates(x);
        for (int seed : x.seeds) {
          Scene one = with_bag_seed(x.scene, seed);
          one.target.type = coupling::TargetType::plate;
          for (RunDemand& c : cube_demand(one, one.carve.radius))
            demand.push_back(std::move(c));
          for (std::size_t i = 0; i < plates.size() + (x.rungs ? 3 : 0); ++i) {
            RunDemand d = run_demand(one, true);
            if (i < plates.size()) {
              const PlateMesh& m = i < x.meshes.size() ? x.meshes[i] : x.also[i - x.meshes.size()];
              d.memory.push_back(plate_memory(double(coupling::plate_unknowns(*plates[i])),
                                              "--meshes' " + mesh_name(m)));
            }
            demand.push_back(std::move(d));
          }
        }
        check_fits_here(o, demand, x.jobs * coupling::job_size(), x.out);
      }),
      "convergence");
  run_convergence_study(x);
  return 0;
}

} // namespace softimpact::app
