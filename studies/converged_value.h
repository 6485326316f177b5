#pragma once
// A measure's converged value from its values on a sequence of meshes (docs/convergence.md):
// Richardson's extrapolation where the order shows, or else the finest mesh's value with the
// last refinement's change as its error. Over an ensemble of bags each mesh's value is a mean
// with a standard error, and the order shows only where both changes stand out of that noise.
#include <string>
#include <vector>

namespace softimpact::studies {

// One mesh's reading of a measure: its cell size (any unit, the same for all), the mean over
// the bags and the standard error of the difference from the next finer mesh's (paired by bag;
// the finest mesh's is unused).
struct MeshValue {
  double h = 0, mean = 0, change_se = 0;
};

struct ConvergedValue {
  double value = 0; // the converged estimate
  double error = 0; // its error estimate, >= 0
  double order = 0; // the observed order (0 when it did not show)
  std::string how;  // "Richardson, order p", or why it is the finest mesh's value
};

// The last three meshes of `meshes` (coarsest first, h strictly falling) when there are three
// or more and the two changes have one sign, each past two of its standard errors, and give an
// order in [0.5, 6]: Richardson's value, with the extrapolation's step plus the finest change's
// standard error as its error. Otherwise the finest mesh's value, its error the last change or
// two of its standard errors, whichever is larger. Throws std::invalid_argument for fewer than
// two meshes or h not falling.
ConvergedValue converged_value(const std::vector<MeshValue>& meshes);

// The order p that makes (f1 - f2) / (f2 - f3) = (h1^p - h2^p) / (h2^p - h3^p) for h1 > h2 > h3,
// by bisection in [lo, hi]; NaN when the ratio lies outside what that range can give.
double observed_order(double h1, double h2, double h3, double ratio, double lo, double hi);

} // namespace softimpact::studies
