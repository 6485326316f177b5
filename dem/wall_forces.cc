// Grains against a rigid plane or a moving target surface (eqs. 2, 5, 8).
#include "dem/wall_forces.h"

#include "dem/contact_law.h"
#include "dem/event_correction.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace softimpact::dem {

namespace {

// Signed distance of grain i's centre from the wall (positive on the grains' side).
inline double plane_gap(const ParticleSet& p, const PlaneWall& w, std::size_t i) {
  return w.nx * p.x[i] + w.ny * p.y[i] + w.nz * p.z[i] - w.offset;
}

// Contact of grain i with a surface of normal n (eqs. 2, 5, 8) at overlap delta, growing at
// delta_dot, with its event correction. reach bounds how far the gap can close in one step.
inline void surface_contact(ParticleSet& p, const StepContext& v, double nx, double ny, double nz,
                            double delta, double delta_dot, const ContactModel& model,
                            std::size_t i, double reach, ForceTally& t,
                            std::vector<WallContact>* contacts) {
  EventCorrections* events = v.events;
  auto record = [&](const EventImpulse& e) {
    events->impulses.push_back({static_cast<std::uint32_t>(i), boundary_index, e.impulse * nx,
                                e.impulse * ny, e.impulse * nz});
    events->dissipated_energy += e.work;
  };
  if (delta <= 0) {
    if (events && delta > -reach) {
      if (delta_dot < 0 && delta - v.dt * delta_dot > 0) {
        const double k = p.stiffness[i];
        const double c = damping_coefficient(model.alpha, k, p.mass[i]);
        record(opening_correction(c, delta, delta_dot, model.min_force, v.dt));
      }
    }
    return;
  }
  const double k = p.stiffness[i];
  const double c = damping_coefficient(model.alpha, k, p.mass[i]);
  const double f = contact_force(k, c, delta, delta_dot, model.min_force);
  if (events && delta_dot > 0 && delta < v.dt * delta_dot)
    record(closing_correction(c, delta, delta_dot, model.min_force, v.dt));
  p.fx[i] += f * nx;
  p.fy[i] += f * ny;
  p.fz[i] += f * nz;
  if (contacts)
    contacts->push_back({static_cast<std::uint32_t>(i), f});
  t.elastic_energy += 0.5 * k * delta * delta;
  t.dissipated_power += (f - k * delta) * delta_dot;
  t.overlap_sum += delta;
  ++t.active;
}

inline void wall_contact(ParticleSet& p, const StepContext& v, const PlaneWall& w,
                         const ContactModel& model, std::size_t i, double reach, ForceTally& t,
                         std::vector<WallContact>* contacts) {
  const double delta = p.radius[i] - plane_gap(p, w, i);
  const double delta_dot = -(w.nx * v.x[i] + w.ny * v.y[i] + w.nz * v.z[i]);
  surface_contact(p, v, w.nx, w.ny, w.nz, delta, delta_dot, model, i, reach, t, contacts);
}

} // namespace

ForceTally add_wall_forces(ParticleSet& p, StepContext v, const PlaneWall& w,
                           const ContactModel& model, std::vector<WallContact>* contacts) {
  ForceTally t;
  const double reach = v.max_speed * v.dt;
  for (std::size_t i = 0; i < p.size(); ++i)
    wall_contact(p, v, w, model, i, reach, t, contacts);
  return t;
}

ForceTally WallContacts::add_forces(ParticleSet& p, StepContext v, const PlaneWall& w,
                                    const ContactModel& model, std::vector<WallContact>* contacts) {
  const double reach = v.max_speed * v.dt;
  // Grains left out of the list were farther than the band from the wall at the last
  // neighbour build and have moved by at most v.moved since: they stay out of reach while
  // band - moved exceeds the reach. Otherwise (no list, or a fast step) every grain is looked at.
  const bool fresh = v.generation != 0 && v.generation == generation_ && p.size() == grains_ &&
                     w.nx == wall_.nx && w.ny == wall_.ny && w.nz == wall_.nz &&
                     w.offset == wall_.offset;
  if (!fresh && v.generation != 0) {
    generation_ = v.generation;
    grains_ = p.size();
    wall_ = w;
    band_ = v.band;
    // A list made between builds: grains may have moved by v.moved before it and by up to
    // v.moved since the build after it, so both count against the band.
    moved_at_refresh_ = v.moved;
    near_.clear();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (plane_gap(p, w, i) - p.radius[i] < band_)
        near_.push_back(static_cast<std::uint32_t>(i));
    }
  }
  if (v.generation == 0 || band_ - v.moved - moved_at_refresh_ <= reach)
    return add_wall_forces(p, v, w, model, contacts);
  ForceTally t;
  for (std::uint32_t i : near_)
    wall_contact(p, v, w, model, i, reach, t, contacts);
  return t;
}

ForceTally add_surface_forces(ParticleSet& p, StepContext v,
                              const std::vector<SurfaceSample>& samples, double surface_speed,
                              const ContactModel& model, std::vector<WallContact>* contacts) {
  ForceTally t;
  const double reach = (v.max_speed + surface_speed) * v.dt;
  for (const SurfaceSample& s : samples) {
    const std::size_t i = s.grain;
    const double delta = p.radius[i] - (p.z[i] - s.height);
    const double delta_dot = s.velocity - v.z[i];
    surface_contact(p, v, 0.0, 0.0, 1.0, delta, delta_dot, model, i, reach, t, contacts);
  }
  return t;
}

} // namespace softimpact::dem
