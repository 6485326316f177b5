#pragma once
// Failure indices of a plate at columns through its thickness: for each damage mode, the largest
// index in each ply (or at each ply interface, for delamination) on each column, and the
// place where the mode is nearest onset (docs/damage.md). deal.II-free: the stresses come in
// (PlateModel::damage_at reads them off the plate), the criteria are failure_criteria.h's.
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "fem/failure_criteria.h"
#include "fem/plate_parameters.h"

namespace softimpact::fem {

// One mode of one criterion: Hashin's four, delamination at the interfaces, Tsai-Wu and
// maximum stress for orthotropic plies; von Mises and the largest principal stress for an
// isotropic plate.
enum class DamageMode {
  fibre_tension,
  fibre_compression,
  matrix_tension,
  matrix_compression,
  delamination,
  tsai_wu,
  max_stress,
  von_mises,
  max_principal
};
// "fibre_tension", ... (the names of damage.csv's columns).
std::string mode_name(DamageMode m);
// The modes the plate's material has.
std::vector<DamageMode> damage_modes(const PlateParameters& p);

// Where the stresses are read on each column: every ply's two faces (just inside it) and its
// middle, and every ply interface (the recovered transverse stresses are continuous there).
struct DamageDepth {
  double z;           // [m], -h to 0
  unsigned int layer; // ply from the top (0 = top ply), or interface below that ply
  bool interface;
};
std::vector<DamageDepth> damage_depths(const PlateParameters& p);

// Where a mode is nearest onset: the smallest load factor over every column and depth.
struct Hotspot {
  double index = 0;
  double load_factor = std::numeric_limits<double>::infinity();
  double x = 0, y = 0, z = 0; // [m]
  unsigned int layer = 0;     // ply, or interface (below that ply) for delamination
};

struct DamageMap {
  std::vector<DamageMode> modes;
  std::vector<std::array<double, 2>> columns; // (x, y) [m]
  std::vector<unsigned int> layers;           // per mode: plies, or interfaces
  // Per mode, the largest index in each ply (or interface) of each column:
  // index[mode][column * layers[mode] + layer].
  std::vector<std::vector<double>> index;
  std::vector<Hotspot> worst; // per mode
};

// The map from the stresses [Pa] in the laminate's axes (Voigt: sxx, syy, szz, tyz, txz, txy) at
// damage_depths(p) on each column: stress[column][depth]. Interfaces are judged in the axes of
// both plies they join, the larger index kept.
DamageMap damage_map(const PlateParameters& p, const std::vector<std::array<double, 2>>& columns,
                     const std::vector<std::vector<PlyStress>>& stress);

// The larger of two maps of the same columns, mode by mode (an envelope over time).
void keep_larger(DamageMap& envelope, const DamageMap& now);

} // namespace softimpact::fem
