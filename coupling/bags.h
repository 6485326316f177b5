#pragma once
// The bags a scene's runs strike with: carved from a compacted cube, read from the cache when a
// cube of the same construction is there (dem/cube_cache.h), else compacted and cached; or
// loaded from the scene's particle and joint files.
#include "coupling/scene.h"
#include "dem/impactor_builder.h"

#include <string>
#include <vector>

namespace softimpact::coupling {

// Grains per side of the cube a scene uses: as set, or sized for max(R, 23) so that every bag
// up to the paper's size is carved from the paper's cube.
int cube_grains_per_side(const Scene& s, double largest_radius);

// Where the cache keeps the cube of a scene (which may not be there yet).
std::string cube_path(const Scene& s, double largest_radius);

// The compacted cube: read from the cache when one with the same construction parameters is
// there, else compacted and stored. progress: the terminal's progress line (off where several
// cubes compact at once). A stop asked for (coupling/stop_request.h) ends the compaction.
dem::CompactedCube obtain_cube(const Scene& s, double largest_radius, bool verbose,
                               bool progress = true);

// The cubes of these scenes' bags that the cache lacks, compacted `jobs` at a time, each on a
// thread of its own (a cube's bits do not depend on what runs beside it), and cached: a cold
// cache of an ensemble fills in about 1 / jobs of the time (one at a time, with the progress
// line, when jobs or the missing cubes are one). Once every started cube has finished,
// rethrows the first failure (a stop included).
void fill_cube_cache(const std::vector<Scene>& scenes, double largest_radius, int jobs);

// The scene's bag: loaded from its files, or carved from the cube.
dem::Impactor obtain_impactor(const Scene& s, const dem::CompactedCube* cube);

// The scene's bag on its own: its cube obtained first when it is carved (verbose messages).
dem::Impactor scene_bag(const Scene& s);

} // namespace softimpact::coupling
