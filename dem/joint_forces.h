#pragma once
// The envelope's tension-only joints (eq. 9).
#include "dem/force_terms.h"
#include "dem/particles.h"

#include <cstdint>
#include <vector>

namespace softimpact::dem {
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

} // namespace softimpact::dem
