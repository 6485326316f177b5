#include "dem/forces.h"

#include "dem/contact_law.h"

#include <cmath>

namespace softimpact::dem {

namespace {

// The dashpot part of the force switches on (or off) at the instant the overlap crosses zero,
// a fraction `inside` of the step before its end (or after its start). The trapezoid counted
// that jump over half a step; the contact carried it over `inside` of a step. The spring part
// is continuous there and needs nothing.
struct EventImpulse {
  double impulse, work;
};

inline EventImpulse event_correction(double c, double delta_dot, double min_force, double inside,
                                     double dt) {
  const double jump = std::max(c * delta_dot, min_force);
  const double impulse = dt * (inside - 0.5) * jump;
  return {impulse, impulse * delta_dot};
}

// Closed inside the step: the overlap grew from 0 to delta, over delta / delta_dot.
inline EventImpulse closing_correction(double c, double delta, double delta_dot, double min_force,
                                       double dt) {
  return event_correction(c, delta_dot, min_force, delta / (dt * delta_dot), dt);
}

// Opened inside the step: the overlap fell from delta - dt delta_dot > 0 to zero.
inline EventImpulse opening_correction(double c, double delta, double delta_dot, double min_force,
                                       double dt) {
  return event_correction(c, delta_dot, min_force, (delta - dt * delta_dot) / (-dt * delta_dot),
                          dt);
}

} // namespace

ForceTally add_pair_forces(const ParticleSet& p, VelocityView v, const NeighborList& nl,
                           const ContactModel& model, std::size_t begin, std::size_t end,
                           double* fx, double* fy, double* fz) {
  ForceTally t;
  const auto& off = nl.offsets();
  const auto& nb = nl.neighbors();
  const double* x = p.x.data();
  const double* y = p.y.data();
  const double* z = p.z.data();
  const double* r = p.radius.data();
  const double* m = p.mass.data();
  const double* K = p.stiffness.data();
  EventCorrections* events = v.events;
  // A separated pair can only have been in contact at the start of the step if its gap is
  // below the distance two grains close in one step.
  const double reach = 2.0 * v.max_speed * v.dt;
  for (std::size_t i = begin; i < end; ++i) {
    double fxi = 0, fyi = 0, fzi = 0;
    for (std::uint32_t s = off[i]; s < off[i + 1]; ++s) {
      const std::uint32_t j = nb[s];
      const double dx = x[j] - x[i], dy = y[j] - y[i], dz = z[j] - z[i];
      const double rsum = r[i] + r[j];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 >= rsum * rsum) {
        if (events && d2 < (rsum + reach) * (rsum + reach)) {
          const double d = std::sqrt(d2);
          const double ex = dx / d, ey = dy / d, ez = dz / d;
          const double delta = rsum - d;
          const double delta_dot =
              -((v.x[j] - v.x[i]) * ex + (v.y[j] - v.y[i]) * ey + (v.z[j] - v.z[i]) * ez);
          if (delta_dot < 0 && delta - v.dt * delta_dot > 0) {
            double k, c;
            pair_stiffness_and_damping(K[i], K[j], m[i], m[j], model.alpha, k, c);
            const EventImpulse e = opening_correction(c, delta, delta_dot, model.min_force, v.dt);
            events->impulses.push_back({static_cast<std::uint32_t>(i), j, -e.impulse * ex,
                                        -e.impulse * ey, -e.impulse * ez});
            events->dissipated_energy += e.work;
          }
        }
        continue;
      }
      const double d = std::sqrt(d2);
      const double inv_d = 1.0 / d;
      const double ex = dx * inv_d, ey = dy * inv_d, ez = dz * inv_d; // from i towards j
      const double delta = rsum - d;
      // The overlap grows when j moves towards i along the line of centres.
      const double delta_dot =
          -((v.x[j] - v.x[i]) * ex + (v.y[j] - v.y[i]) * ey + (v.z[j] - v.z[i]) * ez);
      double k, c;
      pair_stiffness_and_damping(K[i], K[j], m[i], m[j], model.alpha, k, c);
      const double f = contact_force(k, c, delta, delta_dot, model.min_force);
      if (events && delta_dot > 0 && delta < v.dt * delta_dot) {
        const EventImpulse e = closing_correction(c, delta, delta_dot, model.min_force, v.dt);
        events->impulses.push_back(
            {static_cast<std::uint32_t>(i), j, -e.impulse * ex, -e.impulse * ey, -e.impulse * ez});
        events->dissipated_energy += e.work;
      }
      fxi -= f * ex;
      fyi -= f * ey;
      fzi -= f * ez;
      fx[j] += f * ex;
      fy[j] += f * ey;
      fz[j] += f * ez;
      t.elastic_energy += 0.5 * k * delta * delta;
      t.dissipated_power += (f - k * delta) * delta_dot;
      t.overlap_sum += delta;
      ++t.active;
    }
    fx[i] += fxi;
    fy[i] += fyi;
    fz[i] += fzi;
  }
  return t;
}

ForceTally add_pair_forces(ParticleSet& p, VelocityView v, const NeighborList& nl,
                           const ContactModel& model) {
  return add_pair_forces(p, v, nl, model, 0, p.size(), p.fx.data(), p.fy.data(), p.fz.data());
}

ForceTally add_joint_forces(ParticleSet& p, const JointSet& joints) {
  ForceTally t;
  for (std::size_t b = 0; b < joints.size(); ++b) {
    const std::uint32_t i = joints.i[b], j = joints.j[b];
    const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
    const double d2 = dx * dx + dy * dy + dz * dz;
    const double rest = joints.rest_length[b];
    if (d2 <= rest * rest)
      continue; // a joint never pushes
    const double d = std::sqrt(d2);
    const double stretch = d - rest;
    const double f = joints.stiffness[b] * stretch / d; // pulls i towards j
    p.fx[i] += f * dx;
    p.fy[i] += f * dy;
    p.fz[i] += f * dz;
    p.fx[j] -= f * dx;
    p.fy[j] -= f * dy;
    p.fz[j] -= f * dz;
    t.elastic_energy += 0.5 * joints.stiffness[b] * stretch * stretch;
    ++t.active;
  }
  return t;
}

ForceTally add_wall_forces(ParticleSet& p, VelocityView v, const PlaneWall& w,
                           const ContactModel& model, std::vector<WallContact>* contacts) {
  ForceTally t;
  EventCorrections* events = v.events;
  const double reach = v.max_speed * v.dt;
  auto record = [&](std::size_t i, const EventImpulse& e) {
    events->impulses.push_back({static_cast<std::uint32_t>(i), wall_index, e.impulse * w.nx,
                                e.impulse * w.ny, e.impulse * w.nz});
    events->dissipated_energy += e.work;
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double gap = w.nx * p.x[i] + w.ny * p.y[i] + w.nz * p.z[i] - w.offset;
    const double delta = p.radius[i] - gap;
    if (delta <= 0) {
      if (events && delta > -reach) {
        const double delta_dot = -(w.nx * v.x[i] + w.ny * v.y[i] + w.nz * v.z[i]);
        if (delta_dot < 0 && delta - v.dt * delta_dot > 0) {
          const double k = p.stiffness[i];
          const double c = damping_coefficient(model.alpha, k, p.mass[i]);
          record(i, opening_correction(c, delta, delta_dot, model.min_force, v.dt));
        }
      }
      continue;
    }
    const double delta_dot = -(w.nx * v.x[i] + w.ny * v.y[i] + w.nz * v.z[i]);
    const double k = p.stiffness[i];
    const double c = damping_coefficient(model.alpha, k, p.mass[i]);
    const double f = contact_force(k, c, delta, delta_dot, model.min_force);
    if (events && delta_dot > 0 && delta < v.dt * delta_dot)
      record(i, closing_correction(c, delta, delta_dot, model.min_force, v.dt));
    p.fx[i] += f * w.nx;
    p.fy[i] += f * w.ny;
    p.fz[i] += f * w.nz;
    if (contacts)
      contacts->push_back({static_cast<std::uint32_t>(i), f});
    t.elastic_energy += 0.5 * k * delta * delta;
    t.dissipated_power += (f - k * delta) * delta_dot;
    t.overlap_sum += delta;
    ++t.active;
  }
  return t;
}

} // namespace softimpact::dem
