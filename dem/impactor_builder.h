#pragma once
// The bag of beads (paper section 2.1): a grid of non-touching grains with normally drawn
// radii, compacted by a DEM run of this engine, then a sphere carved from the centre of the
// compacted cube, whose outer shell is bound by tension-only joints.
#include "dem/forces.h"
#include "dem/particles.h"

#include <cstdint>
#include <functional>
#include <string>

namespace softimpact::dem {

struct GrainParameters {
  std::uint64_t seed = 2009;
  double radius_spread = 0.1;     // standard deviation of r / r_moy
  double radius_truncation = 2.0; // draws beyond this many deviations are drawn again
  double stiffness = 1.0;         // K_i, uniform (K_moy)
  double density_mass = 1.0;      // m_i = density_mass * r_i^3: unit grain has unit mass
};

struct CompactionParameters {
  int grains_per_side = 20;      // the grid holds n^3 grains
  double target_overlap = 1e-3;  // mean overlap per contact at the end, in r_moy
  double alpha = 0.5;            // contact damping ratio while compacting
  double drag = 0.05;            // global viscous drag rate, removes kinetic energy
  double max_growth_rate = 5e-4; // largest relative radius growth per unit time
  double dt = 0.2;               // well below the critical step (about 0.34)
  long max_steps = 200000;
  int threads = 1; // does not change the result (system.h)
};

struct CompactionReport {
  long steps = 0;
  bool converged = false;
  double box_side = 0;            // side of the cube after rescaling to the drawn radii
  double solid_fraction = 0;      // whole box
  double core_solid_fraction = 0; // centre count in a sphere away from the walls
  double mean_overlap = 0;        // mean overlap per contact when carved
  double contacts_per_grain = 0;
  double growth = 0; // final radius scale reached before rescaling
};

struct CompactedCube {
  ParticleSet grains;
  double side = 0; // the cube is [0, side]^3
  CompactionReport report;
};

// Largest radius a truncated draw can give.
double max_grain_radius(const GrainParameters& g);

// Step 1: grains on a cubic grid, spaced so that no two can touch.
ParticleSet grid_of_grains(const GrainParameters& g, int grains_per_side, double* side = nullptr);

// Step 2: compaction by radius growth in a fixed box of six rigid walls, under a feedback
// that stops the growth at the target mean overlap; then the whole packing is scaled back so
// that every grain has its drawn radius. progress(step, fraction) may be empty.
CompactedCube compact(const GrainParameters& g, const CompactionParameters& c,
                      const std::function<void(long, double)>& progress = {});

struct CarveParameters {
  double radius = 23;            // R, in r_moy
  double shell_half_width = 1.5; // e, in r_moy
  double joint_tolerance = 0;    // grains closer than r_i + r_j + tolerance count as touching
};

struct Impactor {
  ParticleSet particles; // centred on the origin, at rest
  JointSet joints;
  std::size_t envelope_count = 0;
};

// Steps 3 and 4: keep grains with R + e - d > 0 around the cube centre; bind grains whose
// centres lie in [R - e, R + e] and that touch. Grains are renumbered so that neighbours sit
// close in memory: horizontal slabs one diameter thick from the bottom up, a Morton curve in
// (x, y) within each.
Impactor carve(const CompactedCube& cube, const CarveParameters& p);

// Grains per side of a cube large enough to carve radius R + e with a margin from the walls
// (their ordering reaches a few grains deep).
int grains_per_side_for(double radius, double shell_half_width, double margin = 4.0);

// An upper bound of the side a cube of n grains per side compacts to: a carve of R + e beyond
// half of it cannot fit, whatever the compaction gives (checked before compacting).
double largest_cube_side(int grains_per_side);

// Grains of unit mean radius in a ball of radius r, packed at about the cube's solid fraction:
// a bag carved at R with its envelope holds about expected_grains(R + e).
double expected_grains(double r);

} // namespace softimpact::dem
