#pragma once
// The threshold speed of damage onset (`softimpact threshold`, docs/damage.md): for each bag
// seed, the lowest impact speed at which a mode reaches onset on the plate, by bisection
// between two speeds to a stated resolution, each trial a child `softimpact run` on a rung with
// ply stresses (the full plate, or the modal rung); its mean and spread over the seeds, the force
// at onset, a chart and a report. Seeds side by side (--jobs) and over MPI ranks; rank 0 writes.
#include "coupling/scene.h"

#include <string>
#include <vector>

namespace softimpact::studies {

struct ThresholdStudy {
  std::string out;          // the result folder (made whole or not at all)
  std::string scene_path;   // the runs read the result folder's copy of it
  coupling::Scene scene;    // as read from it
  std::string mode = "any"; // any, delamination, matrix, fibre, or one criterion's mode
  double low = 0, high = 0; // the speeds to bracket onset between [m/s]
  double resolution = 0;    // the bracket's width at the end [m/s]
  std::vector<int> seeds;   // the bags
  int jobs = 1;             // seeds side by side (per rank under mpirun)
  // The rung the trials run on: plate or modal plate (auto's pick for damage is not built: a
  // scene's auto is taken as the full plate).
  coupling::TargetType rung = coupling::TargetType::plate;
};

// The rung of a scene's Target/Type, or of `--target` (name, empty: the scene's); UsageError
// naming the entry and what is allowed for a rung without ply stresses.
coupling::TargetType threshold_rung(const coupling::Scene& s, const std::string& name);

// The damage modes (fem/ply_damage.h's names) that `mode` stands for on the scene's plate;
// UsageError naming --mode, the value and what the plate allows (a laminate's delamination,
// matrix and fibre; an isotropic plate's von_mises and max_principal) otherwise.
std::vector<std::string> threshold_modes(const std::string& mode, const coupling::Scene& s);

// What the study needs of its scene and options, before any work: physical units, a rung
// with ply stresses (threshold_rung), LO < HI, the resolution
// below HI - LO, and the modes. UsageError naming the entry otherwise.
void check_threshold_study(const ThresholdStudy& x);

// The child runs of the bisection: (HI - LO) / resolution halvings plus the two ends, per seed.
int threshold_trials(const ThresholdStudy& x);

// Runs it: threshold.csv (a row per seed), trials.csv (a row per run), report.md and
// threshold.png in the result folder, each seed's runs in seed<N>/.
void run_threshold_study(const ThresholdStudy& x);

} // namespace softimpact::studies
