// Shared set-ups for the plate tests: the plates of docs/oracles.md.
#pragma once

#include <cmath>

#include "fem/plate_parameters.h"

namespace softimpact::fem::test {

// Isotropic square plate a x a x h (aluminium 7075 constants of docs/coupled_scene.md).
inline PlateParameters isotropic_square(double a, double h, unsigned int cells, SupportType s) {
  PlateParameters p;
  p.length_x = p.length_y = a;
  p.thickness = h;
  p.material = MaterialType::isotropic;
  p.cells_x = p.cells_y = cells;
  p.layers_isotropic = 1;
  p.support = s;
  return p;
}

inline double flexural_rigidity(const PlateParameters& p) {
  return p.young * std::pow(p.thickness, 3) / (12.0 * (1.0 - p.poisson * p.poisson));
}

// The thick-laminate material of docs/oracles.md: E1/E2 = 25, G12 = G13 = 0.5 E2, G23 = 0.2 E2,
// nu = 0.25, E2 = 1 GPa.
inline PlateParameters pagano_laminate(double a_over_h, const char* layup, unsigned int cells) {
  PlateParameters p;
  p.length_x = p.length_y = 1.0;
  p.thickness = 1.0 / a_over_h;
  p.material = MaterialType::orthotropic;
  p.E22 = p.E33 = 1e9;
  p.E11 = 25e9;
  p.G12 = p.G13 = 0.5e9;
  p.G23 = 0.2e9;
  p.nu12 = p.nu13 = p.nu23 = 0.25;
  p.layup = layup;
  p.cells_x = p.cells_y = cells;
  p.layers_per_group = 1;
  p.element_layers = 0; // one element layer per ply group
  p.support = SupportType::simply_supported;
  return p;
}

} // namespace softimpact::fem::test
