#pragma once
// One impact run of a scene, with its output files: the bag against the scene's target, the
// force windows, the load map, the deflection, the ParaView series and the checkpoints, as
// `softimpact run`, the studies and a program of the user's drive it.
#include "coupling/checkpoints.h"
#include "coupling/impact_run.h"
#include "coupling/scene.h"
#include "coupling/target_choice.h"
#include "dem/impactor_builder.h"

#include <memory>
#include <string>

namespace softimpact::coupling {

// The scene's target for this bag (its mass sets auto's criteria), with the modal reduction
// cached beside the cubes; one the factory refuses is a UsageError, before any output.
// Run it on stepped_for(s, *target).impact, not on s.impact.
std::unique_ptr<BuiltTarget> scene_target(const Scene& s, const dem::ParticleSet& bag);

// The scene as a run on `target` steps it: Run/Time step cut in target.step_parts() (a coupled
// plate on auto past its explicit critical step, coupling/plate_body.h), Run/Max steps scaled
// to the same length in time.
Scene stepped_for(const Scene& s, const BuiltTarget& target);

struct RunFiles {
  bool force = true, loads = true;
  std::string prefix;   // e.g. "test3_" in the paper study
  bool progress = true; // the progress line (off when runs go side by side)
  // The ParaView time series (coupling/snapshots.h), when the scene asks for it (Run/Snapshots);
  // writer false: this process only takes part in the plate's (MPI ranks other than 0).
  bool snapshots = false, writer = true;
  // Checkpoints (coupling/checkpoints.h), null or off: none; the run's state is saved as
  // checkpoint_name.state (and restored from it when the command resumes).
  const Checkpoints* checkpoints = nullptr;
  std::string checkpoint_name = "run";
  // The damage done to a plate at every force window (coupling/damage_watch.h), written as
  // <prefix>damage.csv and <prefix>onset.csv: where the files are written (force), or where
  // this process takes part in the writer's plate (writer false).
  bool damage = true;
};

// Runs the scene's impact with its bag; writes <prefix>force.csv, <prefix>rings.csv,
// <prefix>grid.csv into dir (each written whole or not at all).
ImpactResult run_impact(const Scene& s, const dem::Impactor& bag, const std::string& dir,
                        const RunFiles& files, const std::string& label);

// A study's finished run in its checkpoints: its result and the files run_impact wrote with
// `prefix` in dir, kept as `name`.done; and back, the files written into dir again.
void keep_finished_run(const Checkpoints& saves, const std::string& name, const std::string& dir,
                       const std::string& prefix, const ImpactResult& r);
ImpactResult finished_run(const Checkpoints& saves, const std::string& name,
                          const std::string& dir);

} // namespace softimpact::coupling
