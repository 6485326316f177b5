#pragma once
// The mesh convergence of the full plate under the bag (`softimpact convergence`,
// docs/convergence.md): one scene on the full plate over a sequence of meshes refined in-plane
// and through the thickness, over bag seeds; each measure's converged value with its error
// (studies/converged_value.h), each mesh's error against it and its cost, and the other rungs
// of the ladder (rigid plane, spring mass, modal on the scene's own mesh) against the same
// reference. Each run a child `softimpact run`; runs side by side (--jobs) and over MPI ranks;
// rank 0 writes.
#include "coupling/plate_rungs.h"
#include "coupling/scene.h"

#include <string>
#include <vector>

namespace softimpact::studies {

struct ConvergenceStudy {
  std::string out;                         // the result folder (made whole or not at all)
  std::string scene_path;                  // the runs read the result folder's copies of it
  coupling::Scene scene;                   // as read from it
  std::vector<coupling::PlateMesh> meshes; // the sequence, coarsest first, one grading
  std::vector<coupling::PlateMesh> also;   // run beside it and judged against its value
  std::vector<int> seeds;                  // the bags
  bool rungs = true;                       // also the rigid plane, spring mass and modal rungs
  int jobs = 1;                            // runs side by side (per rank under mpirun)
  // An earlier study's folder: each run whose scene and plate files there are this one's, byte
  // for byte, is copied from it rather than run again (the same program assumed; rank 0's
  // share only under mpirun is counted in the report).
  std::string reuse;
};

// "12x8x4,24x16x8g2" (cells x, cells y, element layers, and after g the in-plane grading, 1
// without) as meshes; UsageError naming `entry`, the item and what is allowed otherwise.
std::vector<coupling::PlateMesh> parse_meshes(const std::string& list, const std::string& entry);
// "12x8x4", "12x8x4g2".
std::string mesh_name(const coupling::PlateMesh& m);
// The default sequence: the scene's own mesh, then 1.5 and 2 times as fine in every direction.
std::vector<coupling::PlateMesh> default_meshes(const coupling::Scene& s);

// What the study needs before any work: physical units, the full plate (Target/Type = plate or
// auto), two meshes at least, each finer than the one before in every direction and in one at
// least, all of one grading, each one (and each of `also`) the plate accepts; a bag carved from the
// cube for several seeds. UsageError naming the entry otherwise.
void check_convergence_study(const ConvergenceStudy& x);

// The plate of each mesh, the sequence's then `also`'s, as the runs will read it (the scene's
// plate file on that mesh).
std::vector<std::shared_ptr<const coupling::PlateFile>> mesh_plates(const ConvergenceStudy& x);

// Runs it: runs.csv (a row per run), converged.csv (a row per measure), meshes.csv, rungs.csv,
// loading.csv (with several seeds: each target's loading phase against the finest mesh's),
// report.md and convergence.png in the result folder; each mesh's plate.prm, scene.prm and runs in
// mesh_<name>/seed<N>, each rung's in rungs/<rung>/seed<N>.
void run_convergence_study(const ConvergenceStudy& x);

} // namespace softimpact::studies
