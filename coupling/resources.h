#pragma once
// What a scene's runs will take (memory, disk, time), estimated from the scene before any run
// starts, and the check against what this machine has. The estimates are lower bounds: a
// refusal means the runs surely do not fit, never that they might not.
#include "coupling/scene.h"

#include <string>
#include <vector>

namespace softimpact::coupling {

// One part of a run's demand, with the entry that drives it as the user wrote it.
struct Demand {
  double amount = 0;  // bytes, or seconds
  std::string entry;  // "Load map/Cells per side = 10000"
  std::string detail; // "1e+08 grid cells in each of 40 windows"
};

struct RunDemand {
  std::vector<Demand> memory, output, time;
};

// One impact run of the scene; `writes`: it writes the force, load and (if the scene asks)
// snapshot files.
RunDemand run_demand(const Scene& s, bool writes);
// A plate of `unknowns` degrees of freedom held in memory (its matrices, vectors and mesh),
// named by `entry` (the plate file), for `run` and `softimpact plate` alike.
Demand plate_memory(double unknowns, const std::string& entry);
// The compaction of the scene's cube (sized for largest_radius), if the cache lacks it.
std::vector<RunDemand> cube_demand(const Scene& s, double largest_radius);

struct MachineLimits {
  double memory = 0; // bytes available now
  double disk = 0;   // bytes free where the output goes
  double seconds = 0;
};
// This machine's free memory and the free space at `out` (or its nearest existing parent);
// `hours`: the longest wall time a command may ask for.
MachineLimits machine_limits(const std::string& out, double hours);

// Throws UsageError when `runs`, `jobs` at a time, surely exceed a limit: which resource, the
// estimate, the limit, and the entry with the largest share.
void check_fits(const std::vector<RunDemand>& runs, int jobs, const MachineLimits& limits);

} // namespace softimpact::coupling
