#pragma once
// The plate's in-plane mesh lines, from its parameters alone: the cell widths along x or y,
// the free span's (the clamped window's, or the whole plate's) graded from its centre by
// Mesh/Grading, and for the clamped window the rims' cells about as wide as the window's
// outermost. Plain C++: the parameters' check and the unknowns' count use it before any mesh.
#include "fem/plate_parameters.h"

#include <vector>

namespace softimpact::fem {

// The cells' widths along axis 0 (x) or 1 (y), from 0 to the plate's length [m].
std::vector<double> in_plane_steps(const PlateParameters& p, int axis);

// The element layers through the thickness: Mesh/Layers (isotropic), Element layers, or
// Layers per ply group in every group of equal plies (laminates).
unsigned int element_layer_count(const PlateParameters& p);

// n widths summing to `length`, symmetric about its middle, growing geometrically from the
// middle outwards so that the outermost over the innermost is `grading` (>= 1).
std::vector<double> graded_steps(double length, unsigned int n, double grading);

} // namespace softimpact::fem
