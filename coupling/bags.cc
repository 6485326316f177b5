#include "coupling/bags.h"

#include "coupling/progress_line.h"
#include "coupling/stop_request.h"
#include "dem/cube_cache.h"
#include "dem/cube_file.h"
#include "dem/io.h"
#include "dem/stability.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

namespace softimpact::coupling {

namespace fs = std::filesystem;

int cube_grains_per_side(const Scene& s, double largest_radius) {
  if (s.compaction.grains_per_side > 0)
    return s.compaction.grains_per_side;
  return dem::grains_per_side_for(std::max(largest_radius, 23.0), s.carve.shell_half_width);
}

std::string cube_path(const Scene& s, double largest_radius) {
  return dem::cube_cache_path(
      dem::cube_cache_directory(s.cache_directory),
      dem::cube_key(s.grains, s.compaction, cube_grains_per_side(s, largest_radius)));
}

dem::CompactedCube obtain_cube(const Scene& s, double largest_radius, bool verbose, bool progress) {
  dem::CompactionParameters c = s.compaction;
  c.grains_per_side = cube_grains_per_side(s, largest_radius);
  c.threads = s.threads;
  const std::string key = dem::cube_key(s.grains, s.compaction, c.grains_per_side);
  const std::string dir = dem::cube_cache_directory(s.cache_directory);
  const std::string path = cube_path(s, largest_radius);
  // A cube file that fails its key, report or checksum (dem/cube_file.h) is reported and
  // compacted again.
  if (fs::exists(path)) {
    std::string why;
    dem::CompactedCube cube = dem::read_cube_file(path, key, c.grains_per_side, why);
    if (why.empty()) {
      if (verbose)
        std::cerr << "compacted cube: " << cube.grains.size() << " grains, from cache " << path
                  << "\n";
      return cube;
    }
    std::cerr << "warning: the cache file " << path << " " << why
              << ": compacting the cube again to replace it\n";
    // What stands at the entry's name is the cache's, whatever it is (a folder, a link, a FIFO):
    // it goes, so that the new cube can take its place.
    std::error_code gone;
    fs::remove_all(path, gone);
  }
  // Each message in one write: cubes may compact side by side (fill_cube_cache).
  if (verbose)
    std::cerr << "compacting a cube of " + std::to_string(c.grains_per_side) +
                     "^3 grains (once; cached in " + dir + ")\n";
  ProgressLine line("compaction");
  const double t0 = wall_clock();
  dem::CompactedCube cube = [&] {
    try {
      return dem::compact(s.grains, c, [&](long step, double) {
        // The run ends on convergence, typically within a fifth of the step cap.
        stop_if_asked();
        if (progress)
          line.update(std::min(0.99, step / (0.2 * c.max_steps)), "step " + std::to_string(step));
      });
    } catch (const dem::Diverged& e) {
      std::ostringstream o;
      o << "the compaction of the cube diverged (" << e.what()
        << ") with Contact/Stiffness = " << s.grains.stiffness
        << ", Impactor/Radius spread = " << s.grains.radius_spread
        << ", Compaction/Damping ratio = " << c.alpha << ", Compaction/Drag = " << c.drag
        << "; no cube was cached";
      throw dem::Diverged(o.str());
    }
  }();
  line.finish();
  const auto& r = cube.report;
  if (verbose) {
    std::ostringstream o;
    o << "compaction: " << r.steps << " steps in " << std::fixed << std::setprecision(1)
      << wall_clock() - t0 << std::defaultfloat << std::setprecision(4) << " s, solid fraction "
      << r.core_solid_fraction << " (core), " << r.solid_fraction << " (whole box), "
      << r.contacts_per_grain << " contacts per grain, mean overlap " << r.mean_overlap
      << (r.converged ? "" : "  [NOT converged: step cap reached]") << "\n";
    std::cerr << o.str();
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  try {
    dem::write_cube_file(path, key, cube);
  } catch (const std::exception& e) {
    std::cerr << "warning: could not cache the compacted cube: " << e.what() << "\n";
  }
  return cube;
}

void fill_cube_cache(const std::vector<Scene>& scenes, double largest_radius, int jobs) {
  std::vector<const Scene*> missing;
  std::vector<std::string> paths;
  for (const Scene& s : scenes) {
    const std::string path = cube_path(s, largest_radius);
    if (s.particles_file.empty() && !fs::exists(path) &&
        std::find(paths.begin(), paths.end(), path) == paths.end()) {
      missing.push_back(&s);
      paths.push_back(path);
    }
  }
  const std::size_t workers = std::min<std::size_t>(std::max(jobs, 1), missing.size());
  if (workers < 2) { // one cube or one core: one after the other, with the progress line
    for (const Scene* s : missing)
      obtain_cube(*s, largest_radius, true);
    return;
  }
  std::cerr << "compacting " << missing.size() << " cubes, " << workers << " at a time\n";
  std::atomic<std::size_t> next{0};
  std::atomic<bool> give_up{false}; // after a failure no cube starts
  std::vector<std::exception_ptr> failed(missing.size());
  std::vector<std::thread> team;
  for (std::size_t w = 0; w < workers; ++w)
    team.emplace_back([&] {
      for (std::size_t k = next++; k < missing.size() && !give_up; k = next++)
        try {
          obtain_cube(*missing[k], largest_radius, true, false);
        } catch (...) {
          failed[k] = std::current_exception();
          give_up = true;
        }
    });
  for (std::thread& t : team)
    t.join();
  for (const std::exception_ptr& e : failed)
    if (e)
      std::rethrow_exception(e);
}

dem::Impactor obtain_impactor(const Scene& s, const dem::CompactedCube* cube) {
  if (!s.particles_file.empty()) {
    dem::Impactor imp;
    imp.particles = dem::read_particles_csv(s.particles_file);
    imp.joints = dem::read_joints_csv(s.joints_file, imp.particles);
    for (auto e : imp.particles.envelope)
      imp.envelope_count += e;
    return imp;
  }
  const double outer = s.carve.radius + s.carve.shell_half_width;
  if (outer > 0.5 * cube->side) // the scene's check knows the side only roughly
    throw UsageError(
        "Impactor/Radius + Shell half width = " + std::to_string(outer) +
        " does not fit in the compacted cube of Compaction/Grains per side = " +
        std::to_string(s.compaction.grains_per_side) + " (half-side " +
        std::to_string(0.5 * cube->side) + "); allowed: Grains per side of at least " +
        std::to_string(dem::grains_per_side_for(s.carve.radius, s.carve.shell_half_width)) +
        ", or 0 to size the cube for the radius");
  return dem::carve(*cube, s.carve);
}

dem::Impactor scene_bag(const Scene& s) {
  if (!s.particles_file.empty())
    return obtain_impactor(s, nullptr);
  const dem::CompactedCube cube = obtain_cube(s, s.carve.radius, true);
  return obtain_impactor(s, &cube);
}

} // namespace softimpact::coupling
