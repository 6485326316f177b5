// The envelope's tension-only joints (eq. 9).
#include "dem/joint_forces.h"

#include "dem/contact_law.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace softimpact::dem {

ForceTally add_joint_forces(ParticleSet& p, const JointSet& joints) {
  return add_joint_forces(p, joints, 0, joints.size(),
                          ForceArrays{p.fx.data(), p.fy.data(), p.fz.data()});
}

// As for the contacts: a vectorised pass computes the force of a chunk of joints (zero for a
// slack joint, which never pushes), then a scalar pass scatters them in joint order.
namespace {

constexpr std::size_t joint_chunk = 256;

struct JointChunk {
  double fx[joint_chunk], fy[joint_chunk], fz[joint_chunk], energy[joint_chunk],
      active[joint_chunk];
};

// The force of joints [b0, b0 + n) on their first grain (zero for a slack joint, which never
// pushes), without branches; vectorised (AVX2 where the processor has it: same bits).
__attribute__((target_clones("avx2", "default"))) void
evaluate_joints(const ParticleSet& p, const JointSet& joints, std::size_t b0, std::size_t n,
                JointChunk& out) {
  const double* __restrict x = p.x.data();
  const double* __restrict y = p.y.data();
  const double* __restrict z = p.z.data();
  const std::uint32_t* __restrict ji = joints.i.data() + b0;
  const std::uint32_t* __restrict jj = joints.j.data() + b0;
  const double* __restrict rest = joints.rest_length.data() + b0;
  const double* __restrict kj = joints.stiffness.data() + b0;
  double* __restrict jfx = out.fx;
  double* __restrict jfy = out.fy;
  double* __restrict jfz = out.fz;
  double* __restrict energy = out.energy;
  double* __restrict active = out.active;
#pragma GCC ivdep
  for (std::size_t c = 0; c < n; ++c) {
    const std::uint32_t i = ji[c], j = jj[c];
    const double dx = x[j] - x[i], dy = y[j] - y[i], dz = z[j] - z[i];
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double stretch = std::max(d - rest[c], 0.0);
    // Pulls i towards j; a slack joint gives exactly zero, even at d = 0.
    const double f = stretch > 0 ? kj[c] * stretch / d : 0.0;
    jfx[c] = f * dx;
    jfy[c] = f * dy;
    jfz[c] = f * dz;
    energy[c] = 0.5 * kj[c] * stretch * stretch;
    active[c] = stretch > 0 ? 1.0 : 0.0;
  }
}

} // namespace

ForceTally add_joint_forces(const ParticleSet& p, const JointSet& joints, std::size_t begin,
                            std::size_t end, const ForceArrays& out) {
  ForceTally t;
  double* fx = out.fx;
  double* fy = out.fy;
  double* fz = out.fz;
  JointChunk c;
  double active = 0;
  for (std::size_t b0 = begin; b0 < end; b0 += joint_chunk) {
    const std::size_t n = std::min(joint_chunk, end - b0);
    evaluate_joints(p, joints, b0, n, c);
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t i = joints.i[b0 + k], j = joints.j[b0 + k];
      fx[i] += c.fx[k];
      fy[i] += c.fy[k];
      fz[i] += c.fz[k];
      if (j < out.owned_end) {
        fx[j] -= c.fx[k];
        fy[j] -= c.fy[k];
        fz[j] -= c.fz[k];
      } else {
        out.halo->push_back({j, -c.fx[k], -c.fy[k], -c.fz[k]});
      }
      t.elastic_energy += c.energy[k];
      active += c.active[k];
    }
  }
  t.active = static_cast<std::size_t>(active);
  return t;
}

} // namespace softimpact::dem
