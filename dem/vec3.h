#pragma once
// A vector in space: a momentum, a point or a force handed across an interface. The hot loops
// keep their vectors as separate arrays (particles.h); this is for the few that travel whole.

namespace softimpact::dem {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

} // namespace softimpact::dem
