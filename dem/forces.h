#pragma once
// Force evaluation: particle-particle contacts (eqs. 1, 3, 4, 6, 7), tension-only joints
// (eq. 9) and plane walls or target surfaces (eqs. 2, 5, 8). Each adds into ParticleSet::f*
// and returns a tally of elastic energy and dissipated power, which the energy ledger
// integrates. One file a term; this header gathers them.
#include "dem/force_terms.h"
#include "dem/joint_forces.h"
#include "dem/pair_forces.h"
#include "dem/wall_forces.h"
