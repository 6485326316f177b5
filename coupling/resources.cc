#include "coupling/resources.h"
#include "coupling/bags.h"
#include "coupling/impact_run.h"
#include "coupling/plate_rungs.h"
#include "coupling/window_average.h"
#include "dem/impactor_builder.h"

#include <sys/statvfs.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace softimpact::coupling {

namespace {

// Lower bounds of what a grain, a step, an unknown cost, below what this machine has ever
// measured (docs/performance.md: at most 41 million grain-steps per second on one thread, 51 on
// two; the full plate's step 2.4e-8 to 2.6e-8 s per unknown, M25), so that a refusal is never a
// false alarm.
// Per phase (measured 2026-12-24 with /usr/bin/time, docs/reliability.md): a run holds its bag
// at about 800 bytes a grain (R = 40, 44 147 grains, with its cube read: 36 MB over the
// program's 156), a compaction its cube at 580 to 650 (27 000 to 729 000 grains at its start;
// 125 000 and 357 911 compacted whole: 226 and 374 MB).
constexpr double bytes_per_grain = 300;
constexpr double bytes_per_compacted_grain = 450;
constexpr double grain_steps_per_second = 1e8; // twice the fastest run here
constexpr double bytes_per_unknown = 4000;     // a Q2 stiffness row alone: ~375 entries
constexpr double seconds_per_unknown_step = 1e-8;
constexpr double compaction_steps = 20000; // converged cubes took 27500 (docs/paper_report.md)
constexpr double csv_row_bytes = 25;       // the shortest row of rings.csv or grid.csv
// A ParaView frame (measured: 178 bytes a grain, 47 a load-map cell, in ASCII .vtu).
constexpr double frame_bytes_per_grain = 150;
constexpr double frame_bytes_per_cell = 40;

std::string text(double x) {
  std::ostringstream o;
  o << std::setprecision(3) << x;
  return o.str();
}

template <class T> std::string entry(const std::string& name, T value) {
  std::ostringstream o;
  o << name << " = " << value;
  return o.str();
}

// The run's length: its expected steps, and the entry that sets them.
struct Length {
  double steps;
  std::string entry;
};

Length run_length(const Scene& s) {
  const double steps = coupling::expected_steps(s.impact, s.carve.radius);
  if (steps >= static_cast<double>(s.impact.max_steps))
    return {steps, entry("Run/Max steps", s.impact.max_steps)};
  return {steps, entry("Run/Time step", s.impact.dt)};
}

std::string bag_entry(const Scene& s) {
  return s.particles_file.empty() ? entry("Impactor/Radius", s.carve.radius)
                                  : entry("Impactor/Particles file", s.particles_file);
}

void add_load_map(const Scene& s, const Length& len, double grains, RunDemand& d) {
  const coupling::LoadMapParameters lp =
      coupling::sized_for(s.loads, s.carve.radius + s.carve.shell_half_width);
  const double cells = double(lp.cells_per_side) * lp.cells_per_side;
  const double all_windows = std::ceil(len.steps * s.impact.dt / s.impact.window);
  // The map grows to the last window with a contact; a bag that never arrives loads none.
  const double contact = s.impact.speed > 0 ? 2.0 * s.carve.radius / s.impact.speed : 0;
  const double loaded = std::min(all_windows, std::ceil(contact / s.impact.window));
  const bool grid = cells >= lp.rings;
  const double items = grid ? cells : lp.rings;
  const std::string sized =
      grid ? (s.loads.cells_per_side > 0 ? entry("Load map/Cells per side", lp.cells_per_side)
                                         : entry("Load map/Cell size", lp.cell))
           : (s.loads.rings > 0 ? entry("Load map/Rings", lp.rings)
                                : entry("Load map/Ring width", lp.ring_width));
  // A product of the map's size and its windows: named by the factor far past the default
  // scene's (2.4e3 cells, 27 windows), or both.
  auto driver = [&](double windows) {
    const std::string many = len.entry + " with " + entry("Run/Force window", s.impact.window);
    if (windows > 1000 && items < 1e5)
      return many;
    if (windows <= 1000)
      return sized;
    return sized + ", " + many;
  };
  const std::string per_window = text(items) + (grid ? " grid cells" : " rings") + " in each of ";
  d.memory.push_back({8 * (cells + lp.rings) * loaded, driver(loaded),
                      per_window + text(loaded) + " loaded windows"});
  d.output.push_back({csv_row_bytes * (cells * loaded + lp.rings * all_windows),
                      driver(all_windows),
                      per_window + text(all_windows) + " windows in rings.csv and grid.csv"});
  // The grains' frames at every window, the load's at the loaded ones.
  if (s.snapshots)
    d.output.push_back(
        {frame_bytes_per_grain * grains * all_windows + frame_bytes_per_cell * cells * loaded,
         driver(all_windows),
         text(all_windows) + " frames of the grains and " + text(loaded) + " of " + text(cells) +
             " load-map cells (Run/Snapshots = true)"});
}

void add_target(const Scene& s, const Length& len, RunDemand& d) {
  if (!coupling::needs_plate(s.target.type))
    return;
  double unknowns = 0;
  try {
    unknowns = static_cast<double>(coupling::plate_unknowns(*coupling::read_plate_file(s.target)));
  } catch (const std::exception&) {
    return; // the target's own check names what is wrong with it
  }
  const std::string plate = coupling::plate_file_entry(s.target);
  d.memory.push_back(plate_memory(unknowns, plate));
  if (s.target.type == coupling::TargetType::plate)
    d.time.push_back(
        {seconds_per_unknown_step * unknowns * len.steps / s.target.rate, plate,
         text(unknowns) + " unknowns x " + text(len.steps / s.target.rate) + " plate steps"});
}

} // namespace

Demand plate_memory(double unknowns, const std::string& entry) {
  return {bytes_per_unknown * unknowns, entry, text(unknowns) + " unknowns"};
}

RunDemand run_demand(const Scene& s, bool writes) {
  RunDemand d;
  const Length len = run_length(s);
  const double grains = dem::expected_grains(s.carve.radius + s.carve.shell_half_width);
  d.memory.push_back({bytes_per_grain * grains, bag_entry(s), "about " + text(grains) + " grains"});
  d.memory.push_back({8 * len.steps, len.entry, text(len.steps) + " steps' forces"});
  d.time.push_back({grains * len.steps / grain_steps_per_second, len.entry,
                    text(grains) + " grains x " + text(len.steps) + " steps"});
  if (writes)
    add_load_map(s, len, grains, d);
  add_target(s, len, d);
  return d;
}

std::vector<RunDemand> cube_demand(const Scene& s, double largest_radius) {
  if (!s.particles_file.empty() || std::filesystem::exists(cube_path(s, largest_radius)))
    return {};
  const int n = cube_grains_per_side(s, largest_radius);
  const double cube = double(n) * n * n;
  const std::string e = s.compaction.grains_per_side > 0 ? entry("Compaction/Grains per side", n)
                                                         : entry("Impactor/Radius", largest_radius);
  const double steps = std::min<double>(compaction_steps, s.compaction.max_steps);
  RunDemand d;
  d.memory.push_back(
      {bytes_per_compacted_grain * cube, e, "compacting a cube of " + text(cube) + " grains"});
  d.time.push_back({cube * steps / grain_steps_per_second, e,
                    "compacting " + text(cube) + " grains for " + text(steps) + " steps"});
  return {d};
}

MachineLimits machine_limits(const std::string& out, double hours) {
  MachineLimits m;
  m.seconds = hours * 3600;
  std::ifstream info("/proc/meminfo");
  std::string key;
  double kib = 0;
  while (info >> key >> kib)
    if (key == "MemAvailable:") {
      m.memory = kib * 1024;
      break;
    } else
      info.ignore(1 << 10, '\n');
  std::filesystem::path p = std::filesystem::absolute(out);
  std::error_code ec;
  while (!std::filesystem::exists(p, ec) && p.has_parent_path() && p != p.parent_path())
    p = p.parent_path();
  struct statvfs v {};
  if (::statvfs(p.c_str(), &v) == 0)
    m.disk = double(v.f_bavail) * v.f_frsize;
  return m;
}

namespace {

std::string amount_text(double x, bool seconds) {
  if (seconds)
    return x >= 3600 ? text(x / 3600) + " h" : x >= 60 ? text(x / 60) + " min" : text(x) + " s";
  return x >= 1e9 ? text(x / 1e9) + " GB" : x >= 1e6 ? text(x / 1e6) + " MB" : text(x) + " bytes";
}

// The demands of one resource, with the total the runs need of it.
void check_one(const std::string& what, const std::vector<const Demand*>& parts, double total,
               double limit, const std::string& limit_text, bool seconds) {
  if (limit <= 0 || total <= limit || parts.empty())
    return;
  const Demand* largest =
      *std::max_element(parts.begin(), parts.end(),
                        [](const Demand* a, const Demand* b) { return a->amount < b->amount; });
  throw UsageError("the runs need at least " + amount_text(total, seconds) + " of " + what +
                   ", and " + limit_text + " " + amount_text(limit, seconds) +
                   ": the largest share is " + largest->entry + " (" + largest->detail + ": " +
                   amount_text(largest->amount, seconds) +
                   "); lower it, or pass --no-limits to run anyway");
}

double sum(const std::vector<Demand>& v) {
  double t = 0;
  for (const Demand& d : v)
    t += d.amount;
  return t;
}

} // namespace

void check_fits(const std::vector<RunDemand>& runs, int jobs, const MachineLimits& limits) {
  std::vector<const Demand*> memory, output, time;
  std::vector<double> run_memory;
  double disk = 0, seconds = 0;
  for (const RunDemand& r : runs) {
    for (const Demand& d : r.memory)
      memory.push_back(&d);
    for (const Demand& d : r.output)
      output.push_back(&d);
    for (const Demand& d : r.time)
      time.push_back(&d);
    run_memory.push_back(sum(r.memory));
    disk += sum(r.output);
    seconds += sum(r.time);
  }
  // The `jobs` largest runs at once; the time shared among them.
  std::sort(run_memory.rbegin(), run_memory.rend());
  const std::size_t together = std::min<std::size_t>(std::max(jobs, 1), run_memory.size());
  double ram = 0;
  for (std::size_t k = 0; k < together; ++k)
    ram += run_memory[k];
  check_one("memory", memory, ram, limits.memory, "this machine has", false);
  check_one("disk", output, disk, limits.disk, "the output's file system has", false);
  check_one("wall time", time, seconds / std::max(jobs, 1), limits.seconds, "--max-hours allows",
            true);
  if (seconds / std::max(jobs, 1) > 3600)
    std::cerr << "note: these runs take at least " << amount_text(seconds / std::max(jobs, 1), true)
              << " on this machine\n";
}

} // namespace softimpact::coupling
