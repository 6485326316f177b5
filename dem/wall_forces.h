#pragma once
// Grains against a rigid plane or a moving target surface (eqs. 2, 5, 8).
#include "dem/force_terms.h"
#include "dem/particles.h"

#include <cstdint>
#include <vector>

namespace softimpact::dem {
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
ForceTally add_wall_forces(ParticleSet& p, StepContext v, const PlaneWall& wall,
                           const ContactModel& model, std::vector<WallContact>* contacts = nullptr);

// The same forces, looking only at the grains that were within a skin of the wall at the last
// neighbour build (refreshed at each build): a pass over all grains once per build instead of
// once per step. The contacts come in the same order as from add_wall_forces.
class WallContacts {
public:
  ForceTally add_forces(ParticleSet& p, StepContext v, const PlaneWall& wall,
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
ForceTally add_surface_forces(ParticleSet& p, StepContext v,
                              const std::vector<SurfaceSample>& samples, double surface_speed,
                              const ContactModel& model, std::vector<WallContact>* contacts);

} // namespace softimpact::dem
