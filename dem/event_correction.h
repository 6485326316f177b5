#pragma once
// The impulse a contact's dashpot misses when the contact opens or closes inside a step (see
// ImpulseCorrection in force_terms.h), shared by the pair loop and every wall or target.
#include <algorithm>

namespace softimpact::dem {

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

} // namespace softimpact::dem
