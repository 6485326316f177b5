#pragma once
// A scene described by a parameter file (.prm in deal.II's ParameterHandler syntax, or .json),
// read by coupling/parameter_table.h: the entries, their defaults and ranges, and the checks that
// tie several together.
#include "coupling/impact_run.h"
#include "coupling/load_map.h"
#include "coupling/physical_scales.h"
#include "coupling/target_choice.h"
#include "coupling/usage_error.h"
#include "dem/forces.h"
#include "dem/impactor_builder.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace softimpact::coupling {

struct Scene {
  dem::GrainParameters grains;
  dem::CompactionParameters compaction; // grains_per_side 0: sized for the study
  dem::CarveParameters carve;
  dem::ContactModel contact;
  coupling::ImpactParameters impact;
  coupling::LoadMapParameters loads; // rings 0 / cells 0: sized from the bag
  PhysicalScales units;
  std::string particles_file, joints_file; // load a bag instead of building one
  std::string cache_directory;             // empty: $SOFTIMPACT_CACHE or ~/.cache/softimpact
  std::string output_directory = "softimpact-out";
  bool snapshots = true; // `run` writes impact.pvd and vtk/ (coupling/snapshots.h)
  bool damage = true;    // a plate run writes damage.csv and onset.csv (docs/damage.md)
  coupling::TargetChoice target;
  int threads = 1; // set from --threads; the results do not depend on it
};

// Threads to use by default (1; --threads N asks for more).
int default_threads();

// Reads a .prm or .json scene file; throws UsageError with a clear message.
Scene read_scene(const std::string& path);
// The defaults (paper's test 3), as a scene.
Scene default_scene();
// The same scene with another bag: the seed of its grains' radii and the cube's jitter.
Scene with_bag_seed(const Scene& s, int seed);
// Throws UsageError unless the force window is a whole number of time steps.
void steps_per_window_or_throw(double window, double dt);
// The files a scene reads besides its own text (the bag's particles and joints, the plate
// file of a target that reads one):
// what a checkpoint of it is bound to as well.
std::vector<std::string> named_files(const Scene& s);
// Every entry with its type, range and documentation, in .prm form.
std::string documented_parameters();

} // namespace softimpact::coupling
