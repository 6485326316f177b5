// `softimpact run` and `softimpact build`: one scene from a parameter file.
#include "apps/commands.h"
#include "apps/parameters.h"
#include "apps/study.h"
#include "dem/io.h"

#include <iostream>
#include <limits>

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
  const Options o(args, {"--out", "--cache-dir", "--threads"}, {}, 1);
  Scene s = scene_from(o);
  if (o.has("--cache-dir"))
    s.cache_directory = o.get("--cache-dir");
  s.threads = static_cast<int>(o.get_whole("--threads", s.threads, 1, 256));
  if (!o.has("--out"))
    throw UsageError("--out DIR is required");
  const std::string dir = o.get("--out");
  check_scene_files(s);
  dem::Impactor bag;
  dem::CompactedCube cube;
  if (s.particles_file.empty()) {
    cube = obtain_cube(s, s.carve.radius, true);
    bag = obtain_impactor(s, &cube);
  } else {
    bag = obtain_impactor(s, nullptr);
  }
  make_directory(dir);
  dem::write_atomically(dir + "/particles.csv",
                        [&](std::ostream& f) { dem::write_particles_csv(f, bag.particles); });
  dem::write_atomically(dir + "/joints.csv",
                        [&](std::ostream& f) { dem::write_joints_csv(f, bag.joints); });
  dem::write_atomically(dir + "/bag.vtu",
                        [&](std::ostream& f) { dem::write_vtu(f, bag.particles, bag.joints); });
  std::cout << "bag R = " << s.carve.radius << ": " << bag.particles.size() << " grains, "
            << bag.envelope_count << " in the envelope, " << bag.joints.size()
            << " joints, M_T = " << dem::total_mass(bag.particles);
  if (s.particles_file.empty())
    std::cout << "; cube solid fraction " << cube.report.core_solid_fraction;
  std::cout << "\nwrote " << dir << "/particles.csv, joints.csv, bag.vtu\n";
  return 0;
}

int run_command(const Args& args) {
  const Options o(args, {"--out", "--cache-dir", "--threads", "--target", "--rate", "--seed"}, {},
                  1);
  if (o.positional().empty())
    throw UsageError("run needs a parameter file (softimpact run FILE.prm)");
  Scene s = read_scene(o.positional()[0]);
  if (o.has("--cache-dir"))
    s.cache_directory = o.get("--cache-dir");
  s.threads = static_cast<int>(o.get_whole("--threads", s.threads, 1, 256));
  // The same scene on another rung of the ladder, or exchanged at another rate.
  if (o.has("--target")) {
    const std::string t = o.get("--target");
    if (!coupling::is_target_type(t))
      throw UsageError("--target '" + t +
                       "' is not one of: " + coupling::target_types_joined(", "));
    s.target.type = t;
  }
  s.target.rate = o.get_whole("--rate", s.target.rate, 1, 100000);
  // Another bag of the same scene (its grains' radii and the cube's jitter).
  s.grains.seed = static_cast<std::uint64_t>(
      o.get_whole("--seed", static_cast<long>(s.grains.seed), 0, std::numeric_limits<int>::max()));
  const std::string dir = o.get("--out", s.output_directory);
  check_scene_files(s);
  dem::CompactedCube cube;
  if (s.particles_file.empty())
    cube = obtain_cube(s, s.carve.radius, true);
  const dem::Impactor bag = obtain_impactor(s, s.particles_file.empty() ? &cube : nullptr);
  // Under mpirun (a plate target) every rank runs the same impactor; rank 0 alone writes.
  if (!coupling::writes_output(s.target)) {
    std::cout.setstate(std::ios::failbit);
    run_impact(s, bag, dir, RunFiles{false, false, "", false, s.snapshots, false}, "impact");
    return 0;
  }
  // run_impact makes the directory once the run is set up (a refused target leaves nothing).
  SummaryRow row{0,
                 s.carve.radius,
                 s.impact.speed,
                 s.contact.alpha,
                 bag.particles.size(),
                 bag.envelope_count,
                 bag.joints.size(),
                 {}};
  row.result = run_impact(s, bag, dir, RunFiles{true, true, "", true, s.snapshots}, "impact");
  write_summary_csv(dir + "/summary.csv", {row});
  write_energy_csv(dir + "/energy.csv", row.result);
  run_plot("plot_loads.py", {dir + "/rings.csv", dir + "/loads.png", "scene"});
  print_summary(row, s.units);
  std::cout << "wrote " << dir << "/summary.csv, force.csv, energy.csv, rings.csv, grid.csv, "
            << (s.target.type == "rigid plane" ? "" : "deflection.csv, target.csv, ") << "loads.png"
            << (s.snapshots ? ", impact.pvd (ParaView: grains, load and target per window, vtk/)"
                            : "")
            << "\n";
  return 0;
}

} // namespace softimpact::app
