#pragma once
// Force evaluation: particle-particle contacts (eqs. 1, 3, 4, 6, 7), tension-only joints
// (eq. 9) and plane walls (eqs. 2, 5, 8). Each adds into ParticleSet::f* and returns a tally
// of elastic energy and dissipated power, which the energy ledger integrates.
#include "dem/contact_search.h"
#include "dem/particles.h"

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
  std::uint32_t i, j; // j == wall_index for a wall or target contact
  double jx, jy, jz;  // impulse added to i (and subtracted from j)
};
constexpr std::uint32_t wall_index = 0xffffffffu;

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

// Whether this processor runs the pair filter 8 pairs at a time (AVX-512); otherwise the scalar
// filter, which selects the same pairs, runs.
bool vector_filter_available();

// What the dashpots see: the velocity estimate of v(t + dt) (see system.h), the step, the
// largest speed (to bound which separated pairs may have touched during the step), and where
// to record the event corrections (null: none).
struct VelocityView {
  const double* x;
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

ForceTally add_pair_forces(ParticleSet& p, VelocityView v, const NeighborList& nl,
                           const ContactModel& model);
// The pairs whose first grain is in [begin, end). Threads give each block of grains its own
// range; forces on partners beyond it go to the halo, applied afterwards in a fixed order.
ForceTally add_pair_forces(const ParticleSet& p, VelocityView v, const NeighborList& nl,
                           const ContactModel& model, std::size_t begin, std::size_t end,
                           const ForceArrays& out);

// Joints of the envelope: springs between centres that work in tension only, no damping.
struct JointSet {
  std::vector<std::uint32_t> i, j;
  std::vector<double> rest_length, stiffness;
  std::size_t size() const { return i.size(); }
  void add(std::uint32_t a, std::uint32_t b, double rest, double k) {
    i.push_back(a);
    j.push_back(b);
    rest_length.push_back(rest);
    stiffness.push_back(k);
  }
};

ForceTally add_joint_forces(ParticleSet& p, const JointSet& joints);
// Joints [begin, end), with the same split between owned grains and halo (joints ordered so
// that i < j).
ForceTally add_joint_forces(const ParticleSet& p, const JointSet& joints, std::size_t begin,
                            std::size_t end, const ForceArrays& out);

// A rigid plane n.x = offset; the particles live on the side n.x > offset (n unit).
struct PlaneWall {
  double nx = 0, ny = 0, nz = 1, offset = 0;
};

// One particle-wall contact: the normal force the particle exerts on the wall.
struct WallContact {
  std::uint32_t particle;
  double force;
};

// Contact of every particle with a rigid plane: k = K_i, M = m_i (eqs. 5, 8). When contacts
// is given, it receives one record per active contact (appended).
ForceTally add_wall_forces(ParticleSet& p, VelocityView v, const PlaneWall& wall,
                           const ContactModel& model, std::vector<WallContact>* contacts = nullptr);

// The same forces, looking only at the grains that were within a skin of the wall at the last
// neighbour build (refreshed at each build): a pass over all grains once per build instead of
// once per step. The contacts come in the same order as from add_wall_forces.
class WallContacts {
public:
  ForceTally add_forces(ParticleSet& p, VelocityView v, const PlaneWall& wall,
                        const ContactModel& model, std::vector<WallContact>* contacts = nullptr);
  std::size_t size() const { return near_.size(); }

private:
  std::size_t generation_ = 0, grains_ = 0;
  PlaneWall wall_;
  double band_ = 0, moved_at_refresh_ = 0;
  std::vector<std::uint32_t> near_;
};

// A deformable target's surface as one grain sees it: the height of the surface under the
// grain and its upward velocity there.
struct SurfaceSample {
  std::uint32_t grain;
  double height, velocity;
};

// Contact of the sampled grains with a nearly flat surface moving along z (eqs. 2, 5, 8 with
// the overlap and its rate taken relative to the surface): the normal is +z, which neglects
// the slope of the deflected surface (an error of the order of the slope squared, 1e-4 for a
// plate deflected 0.7 mm over 30 mm). surface_speed bounds |velocity| over the samples, for the
// event corrections' reach. Grains left out are taken to be out of reach.
ForceTally add_surface_forces(ParticleSet& p, VelocityView v,
                              const std::vector<SurfaceSample>& samples, double surface_speed,
                              const ContactModel& model, std::vector<WallContact>* contacts);

} // namespace softimpact::dem
