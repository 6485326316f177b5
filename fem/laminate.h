// Laminate description: parsing of layup strings and grouping of plies into element layers.
// Plain C++ (no deal.II) so that the coupling layer and the tests can use it cheaply.
#pragma once

#include <string>
#include <vector>

namespace softimpact::fem {

// One ply group: consecutive plies of the same angle, meshed as a unit. Coordinates are
// through the thickness, z in [-h, 0] (top face at z = 0, docs/coupled_scene.md).
struct PlyGroup {
  double angle_deg = 0.0; // fibre angle about +z, measured from +x
  double z_bottom = 0.0;
  double z_top = 0.0;
  unsigned int n_plies = 1;
};

// Parses "[45/0/-45/90]_2s", "[0/90/0]", "[0/90]_s", "[0]_8": a bracketed list of angles in
// degrees, repeated n times, then mirrored if the suffix ends in 's'. The first angle is the
// top ply (z = 0). Throws std::invalid_argument with the offending text.
std::vector<double> parse_layup(const std::string& layup);

// Groups consecutive equal angles (the mid-plane pair of a symmetric layup becomes one group)
// and assigns z ranges for equal ply thicknesses.
std::vector<PlyGroup> group_plies(const std::vector<double>& angles_deg, double thickness);

} // namespace softimpact::fem
