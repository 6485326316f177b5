#pragma once
// The coupled experiment (`softimpact coupled`): one scene on the rigid plane and on each rung of
// the model ladder, side by side as child processes (each rung a `softimpact run`: the plate's
// PETSc is not shared between threads), then one summary in physical units, the rungs' charts
// and a report with auto's criteria; over several bags, their ensemble. Under mpirun the runs
// are spread over the ranks, each rank's runs those of a serial call, and rank 0 writes.
#include "coupling/checkpoints.h"
#include "coupling/resources.h"
#include "coupling/scene.h"

#include <string>
#include <vector>

namespace softimpact::studies {

// What one call of the experiment runs.
struct CoupledExperiment {
  std::string out;          // the result folder (made whole or not at all)
  std::string scene_path;   // the scene file; the runs read the result folder's copy of it
  coupling::Scene scene;    // as read from it
  std::vector<int> seeds;   // the bags
  bool seeds_given = false; // each run is given its bag's seed; several make an ensemble
  int jobs = 1;             // runs side by side (per rank under mpirun)
  std::string save_every;   // each run's --checkpoint-every (used when the saves are on)
};

// The default coupled scene (scenes/coupled_plate.prm, docs/coupled_scene.md), beside the
// program.
std::string default_coupled_scene();

// What the experiment needs of a scene beyond what read_scene checks: physical units, a target
// that builds, the program its runs are (beside this one), and with several seeds a bag carved
// from the cube. UsageError naming the entry otherwise.
void check_coupled_scene(const coupling::Scene& s, bool seeds_given);

// Every (seed, rung) run and every cube to compact: what the experiment asks of the machine.
std::vector<coupling::RunDemand> coupled_demand(const coupling::Scene& s,
                                                const std::vector<int>& seeds);

// Runs it: auto's criteria for every bag, the runs, each bag's outputs and the ensemble, then
// the result folder in place of `out`. The runs save their states into `saves` when on; a
// refused or diverged run keeps none unless the experiment was resumed.
void run_coupled_experiment(const CoupledExperiment& x, const coupling::Checkpoints& saves,
                            bool resumed);

} // namespace softimpact::studies
