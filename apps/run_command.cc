// `softimpact run` and `softimpact build`: one scene from a parameter file.
#include "apps/commands.h"
#include "coupling/bags.h"
#include "coupling/checkpoints.h"
#include "coupling/job_ranks.h"
#include "coupling/progress_line.h"
#include "coupling/resources.h"
#include "coupling/result_folder.h"
#include "coupling/run_files.h"
#include "coupling/scene.h"
#include "coupling/scene_file.h"
#include "coupling/scene_run.h"
#include "dem/io.h"
#include "studies/paper_tests.h"
#include "studies/plots.h"
#include "studies/side_by_side.h"

#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>

namespace softimpact::app {

namespace {

Scene scene_from(const Options& o) {
  return o.positional().empty() ? default_scene() : read_scene(o.positional()[0]);
}

void check_scene_files(const Scene& s) {
  try {
    coupling::check_target(s.target);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (!s.particles_file.empty()) {
    // Read now so that a bad file fails before any output is made.
    const auto p = dem::read_particles_csv(s.particles_file);
    dem::read_joints_csv(s.joints_file, p);
  }
}

} // namespace

int build_command(const Args& args) {
  one_rank_only("build");
  const Options o(args, {"--out", "--cache-dir", "--threads", "--max-hours"}, {"--no-limits"}, 1);
  Scene s = scene_from(o);
  if (o.has("--cache-dir"))
    s.cache_directory = o.get("--cache-dir");
  s.threads = static_cast<int>(o.get_whole("--threads", s.threads, 1, 256));
  if (!o.has("--out"))
    throw UsageError("--out DIR is required");
  const std::string dir = o.get("--out");
  check_output_directory(dir, "--out");
  check_scene_files(s);
  check_fits_here(o, cube_demand(s, s.carve.radius), 1, dir);
  dem::Impactor bag;
  dem::CompactedCube cube;
  if (s.particles_file.empty()) {
    cube = obtain_cube(s, s.carve.radius, true);
    bag = obtain_impactor(s, &cube);
  } else {
    bag = obtain_impactor(s, nullptr);
  }
  ResultFolder folder(dir);
  const std::string& stage = folder.path();
  dem::write_atomically(stage + "/particles.csv",
                        [&](std::ostream& f) { dem::write_particles_csv(f, bag.particles); });
  dem::write_atomically(stage + "/joints.csv",
                        [&](std::ostream& f) { dem::write_joints_csv(f, bag.joints); });
  dem::write_atomically(stage + "/bag.vtu",
                        [&](std::ostream& f) { dem::write_vtu(f, bag.particles, bag.joints); });
  folder.commit();
  std::cout << "bag R = " << s.carve.radius << ": " << bag.particles.size() << " grains, "
            << bag.envelope_count << " in the envelope, " << bag.joints.size()
            << " joints, M_T = " << dem::total_mass(bag.particles);
  if (s.particles_file.empty())
    std::cout << "; cube solid fraction " << cube.report.core_solid_fraction;
  std::cout << "\nwrote " << dir << "/particles.csv, joints.csv, bag.vtu\n";
  return 0;
}

namespace {

// The scene as the options change it: another cache, threads, rung, rate, bag or speed.
Scene scene_of(const Options& o, const std::string& scene_file) {
  Scene s = read_scene(scene_file);
  if (o.has("--cache-dir"))
    s.cache_directory = o.get("--cache-dir");
  s.threads = static_cast<int>(o.get_whole("--threads", s.threads, 1, 256));
  // The same scene on another rung of the ladder, or exchanged at another rate.
  if (o.has("--target")) {
    try {
      s.target.type = coupling::target_type(o.get("--target"), "--target");
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }
  s.target.rate = o.get_whole("--rate", s.target.rate, 1, 100000);
  // Another bag of the same scene (its grains' radii and the cube's jitter).
  s.grains.seed = static_cast<std::uint64_t>(
      o.get_whole("--seed", static_cast<long>(s.grains.seed), 0, std::numeric_limits<int>::max()));
  // Another impact speed, in m/s (the threshold's trials are runs at their speeds).
  if (o.has("--speed")) {
    if (!s.units.active())
      throw UsageError("--speed is in m/s: the scene needs its physical units (Units: Length, "
                       "Mass, Stiffness > 0)");
    s.impact.speed = o.get_double("--speed", 0, 1e-6, 1e4) / s.units.velocity();
  }
  return s;
}

} // namespace

int run_command(const Args& given) {
  // --resume OUT: the arguments it was started with (coupling/checkpoints.h).
  const CommandLine line = command_line(
      "run", given, {"--threads", "--checkpoint-every", "--max-hours"}, {"--no-limits"});
  const Options o(line.args,
                  {"--out", "--cache-dir", "--threads", "--target", "--rate", "--seed", "--speed",
                   "--max-hours", "--checkpoint-every"},
                  {"--no-limits"}, 1);
  if (o.positional().empty())
    throw UsageError("run needs a parameter file (softimpact run FILE.prm), or --resume OUT");
  const std::string scene_file = o.positional()[0];
  Scene s = scene_of(o, scene_file);
  if (!coupling::needs_plate(s.target.type))
    one_rank_only("run with Target/Type = " + coupling::name_of(s.target.type));
  const std::string dir = o.get("--out", s.output_directory);
  check_output_directory(dir, o.has("--out") ? "--out" : "Run/Output directory");
  check_scene_files(s);
  // The scene is read again (includes expanded) only for a checkpoint folder's copy.
  const CheckpointPolicy policy = checkpoint_policy(o);
  const Checkpoints saves(policy, "run", dir, line, scene_file, "scene.prm",
                          line.resumed || !policy.on() ? "" : scene_text(scene_file).text,
                          coupling::named_files(s));
  // Under mpirun every rank runs the whole bag, and a plate's dofs are spread over them: the
  // ranks would have to agree on each save and stop.
  if (saves.on() && coupling::job_size() > 1)
    throw UsageError("--checkpoint-every: a run under mpirun on " +
                     std::to_string(coupling::job_size()) +
                     " ranks cannot be checkpointed yet (its state is spread over the ranks): "
                     "run it on one rank");
  std::vector<RunDemand> demand = cube_demand(s, s.carve.radius);
  demand.push_back(run_demand(s, true));
  check_fits_here(o, demand, 1, dir);
  const dem::Impactor bag = scene_bag(s);
  // Everything goes into a stage that replaces `dir` once whole (coupling/result_folder.h).
  // Under mpirun (a plate target) every rank runs the same impactor; rank 0 alone writes, the
  // others only their pieces of the plate's frames, into the same stage.
  const bool writer = coupling::writes_output(s.target);
  std::optional<ResultFolder> folder;
  coupling::on_every_job_rank_or_throw(coupling::caught([&] {
                                         if (writer)
                                           folder.emplace(dir);
                                       }),
                                       "run");
  const std::string stage = coupling::from_first_job_rank(writer ? folder->path() : "");
  if (!writer) {
    std::cout.setstate(std::ios::failbit);
    run_impact(s, bag, stage, RunFiles{false, false, "", false, s.snapshots, false}, "impact");
    std::cout.clear(); // silenced on purpose: not a failed write
    return 0;
  }
  SummaryRow row{0,
                 s.carve.radius,
                 s.impact.speed,
                 s.contact.alpha,
                 bag.particles.size(),
                 bag.envelope_count,
                 bag.joints.size(),
                 {}};
  RunFiles files{true, true, "", true, s.snapshots};
  files.checkpoints = &saves;
  try {
    row.result = run_impact(s, bag, stage, files, "impact");
  } catch (const dem::Diverged&) {
    saves.remove(); // it would diverge again
    throw;
  }
  const std::string drift = coupling::ledger_drift(row.result, s.impact.ledger_warning);
  if (!drift.empty())
    dem::write_text_atomically(stage + "/warnings.txt", drift + "\n");
  write_summary_csv(stage + "/summary.csv", {row});
  write_energy_csv(stage + "/energy.csv", row.result);
  run_plot("plot_loads.py", {stage + "/rings.csv", stage + "/loads.png", "scene"});
  const bool damage = std::filesystem::exists(stage + "/damage.csv");
  if (damage)
    run_plot("plot_damage.py", {stage + "/damage.csv", stage + "/damage_map.csv", stage + "/",
                                std::to_string(s.carve.radius * s.units.length), "scene"});
  folder->commit();
  saves.remove();
  print_summary(row, s.units);
  if (!drift.empty())
    std::cout << "  warning: " << drift << "\n";
  std::cout << "wrote " << dir << "/summary.csv, force.csv, energy.csv, rings.csv, grid.csv, "
            << (s.target.type == coupling::TargetType::rigid_plane ? ""
                                                                   : "deflection.csv, target.csv, ")
            << "loads.png"
            << (damage ? ", damage.csv, onset.csv, damage_map.csv, damage.png, damage_map.png" : "")
            << (drift.empty() ? "" : ", warnings.txt")
            << (s.snapshots ? ", impact.pvd (ParaView: grains, load and target per window, vtk/)"
                            : "")
            << "\n";
  return 0;
}

} // namespace softimpact::app
