#pragma once
// What every force term shares: the contact model's options, the step context the dashpots
// see, the event corrections, where forces go and the tally of energy and power.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace softimpact::dem {

struct ContactModel {
  double alpha = 0.01; // damping ratio of eq. 6
  // -infinity: the paper's law as written, the dashpot may pull at the end of a damped
  // contact; 0: a contact that can only push.
  double min_force = -std::numeric_limits<double>::infinity();
};

// The dashpot of eq. 6 makes the contact force jump when a contact opens or closes inside a
// step (the overlap is zero there, its rate is not). The trapezoid of velocity Verlet then
// misses an impulse of order dt times the jump: restitution would be only first order in dt.
// Each such contact records the missing impulse, estimated from the fraction of the step it
// was closed (overlap linear over the step), and the system applies it with the closing
// half-kick. Contacts that stay closed, and forces that vary smoothly, need no correction.
struct ImpulseCorrection {
  std::uint32_t i, j; // j == boundary_index for a wall or target contact
  double jx, jy, jz;  // impulse added to i (and subtracted from j)
};
// The partner of a grain's contact with a wall or target: a boundary, not a grain.
constexpr std::uint32_t boundary_index = 0xffffffffu;

struct EventCorrections {
  std::vector<ImpulseCorrection> impulses;
  double dissipated_energy = 0; // matching correction of the dashpot work
  void clear() {
    impulses.clear();
    dissipated_energy = 0;
  }
};

// Single-precision copy of a grain for the candidate filter of the pair loop.
struct FilterPoint {
  float x, y, z, reach;
};
// The vector filter loads a point whole, as four floats.
static_assert(sizeof(FilterPoint) == 4 * sizeof(float), "FilterPoint must be four packed floats");

// What a force term knows of the step beyond the grains: the velocity estimate of v(t + dt)
// that the dashpots see (see system.h), the step, the largest speed (to bound which separated
// pairs may have touched during the step), where to record the event corrections (null:
// none), the pair filter's points and the neighbour list's state.
struct StepContext {
  const double* x; // the dashpots' velocities
  const double* y;
  const double* z;
  double dt = 0;
  double max_speed = 0;
  EventCorrections* events = nullptr;
  // Optional, per grain, in single precision: the position (from any fixed origin) and
  // r_i + |v_i - u| dt, the radius widened by the distance the grain covers in the step in a
  // frame moving at any common velocity u (a pair can only have touched within the step if
  // its gap is below |v_j - v_i| dt <= |v_j - u| dt + |v_i - u| dt; the bag's own velocity
  // makes that tightest). filter_margin must exceed the rounding of these floats; the filter
  // then lets every pair through that the exact test accepts (and a few more, harmlessly).
  const FilterPoint* filter = nullptr;
  // The filter tests 8 pairs at a time where the processor has AVX-512; false forces the
  // scalar test (the same pairs: tests compare them).
  bool vector_filter = true;
  float filter_margin = 0;
  // The neighbour list behind these velocities: its number of builds (0: unknown), its skin
  // and the largest displacement of a grain since its last build. Walls and targets may keep
  // lists of the grains near them on the same terms.
  std::size_t generation = 0;
  double band = 0, moved = 0;
};

// A force on a grain owned by another block of grains, applied after all blocks.
struct HaloForce {
  std::uint32_t grain;
  double fx, fy, fz;
};

// Where forces go: grains below owned_end directly into the arrays, the others (the partners
// of a block's grains that belong to a later block) as records into halo.
struct ForceArrays {
  double* fx;
  double* fy;
  double* fz;
  std::size_t owned_end = std::numeric_limits<std::size_t>::max();
  std::vector<HaloForce>* halo = nullptr;
};

struct ForceTally {
  double elastic_energy = 0;   // sum of k delta^2 / 2 over active contacts or joints
  double dissipated_power = 0; // work rate of the dashpots (>= 0)
  double overlap_sum = 0;      // sum of overlaps, for compaction control
  std::size_t active = 0;      // contacts (or stretched joints) that carried a force
  ForceTally& operator+=(const ForceTally& o) {
    elastic_energy += o.elastic_energy;
    dissipated_power += o.dissipated_power;
    overlap_sum += o.overlap_sum;
    active += o.active;
    return *this;
  }
};

} // namespace softimpact::dem
