#pragma once
// Particle-particle contacts (eqs. 1, 3, 4, 6, 7) over a neighbour list.
#include "dem/contact_search.h"
#include "dem/force_terms.h"
#include "dem/particles.h"

namespace softimpact::dem {
// Whether this processor runs the pair filter 8 pairs at a time (AVX-512); otherwise the scalar
// filter, which selects the same pairs, runs.
bool vector_filter_available();

ForceTally add_pair_forces(ParticleSet& p, StepContext v, const NeighborList& nl,
                           const ContactModel& model);
// The pairs whose first grain is in [begin, end). Threads give each block of grains its own
// range; forces on partners beyond it go to the halo, applied afterwards in a fixed order.
ForceTally add_pair_forces(const ParticleSet& p, StepContext v, const NeighborList& nl,
                           const ContactModel& model, std::size_t begin, std::size_t end,
                           const ForceArrays& out);

} // namespace softimpact::dem
