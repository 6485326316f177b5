#pragma once
// The damage watch of the full plate (coupling/damage_watch.h): at each force window the
// failure indices of fem/ply_damage.h on the columns of the plate's cells within a reach of
// the impact point. Links fem/ (through its deal.II-free plate_model.h).
#include "coupling/damage_watch.h"

#include "fem/plate_parameters.h"
#include "fem/ply_damage.h"

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace softimpact::fem {
class PlateModel;
}

namespace softimpact::coupling {

// The columns a watch takes: the centres of the top face's cells (vertices xv, yv, the plate's
// frame [m]) whose centre lies within reach [m] of origin (the impact point), or the nearest one.
std::vector<std::array<double, 2>> damage_columns(const std::vector<double>& xv,
                                                  const std::vector<double>& yv,
                                                  std::array<double, 2> origin, double reach);

// The failure indices of the target's present state on those columns (collective under MPI
// where the target is).
using DamageIndices =
    std::function<fem::DamageMap(const std::vector<std::array<double, 2>>& columns)>;

// A watch on damage_columns(xv, yv, origin, reach) of a plate of parameters p, each window's
// indices from `indices`; remark (may be null): lines added to its summary.
std::unique_ptr<DamageWatch>
damage_watch(const fem::PlateParameters& p, const std::vector<double>& xv,
             const std::vector<double>& yv, std::array<double, 2> origin, double reach,
             DamageIndices indices, std::function<std::string()> remark);

// The full plate's: its own stresses (fem::PlateModel::damage_at).
std::unique_ptr<DamageWatch> plate_damage_watch(const fem::PlateModel& plate,
                                                std::array<double, 2> origin, double reach);

} // namespace softimpact::coupling
