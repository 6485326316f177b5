#pragma once
// Bags for the coupling tests: carved from small compacted cubes, each size compacted once per
// test process (9 grains per side: 4 s; 14: 4 s on this machine's build).
#include "dem/impactor_builder.h"
#include "dem/system.h"

#include <map>

namespace softimpact::test {

inline const dem::CompactedCube& compacted_cube(int grains_per_side) {
  static std::map<int, dem::CompactedCube> cubes;
  auto it = cubes.find(grains_per_side);
  if (it == cubes.end()) {
    dem::GrainParameters g;
    dem::CompactionParameters c;
    c.grains_per_side = grains_per_side;
    it = cubes.emplace(grains_per_side, dem::compact(g, c)).first;
  }
  return it->second;
}

// A bag of radius R (shell half width 1.5) from the cube of that many grains per side.
inline dem::DemSystem carved_bag(double radius, double alpha, int grains_per_side = 9) {
  const dem::Impactor imp =
      dem::carve(compacted_cube(grains_per_side), dem::CarveParameters{radius, 1.5, 0.0});
  dem::DemSystem s;
  s.particles = imp.particles;
  s.joints = imp.joints;
  s.model.alpha = alpha;
  return s;
}

} // namespace softimpact::test
