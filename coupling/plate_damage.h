#pragma once
// The damage watch of the full plate (coupling/damage_watch.h): at each force window the
// failure indices of fem/ply_damage.h on the columns of the plate's cells within a reach of
// the impact point. Links fem/ (through its deal.II-free plate_model.h).
#include "coupling/damage_watch.h"

#include <array>
#include <memory>

namespace softimpact::fem {
class PlateModel;
}

namespace softimpact::coupling {

// origin: the impact point in the plate's own frame [m]; reach [m]: the columns are the centres
// of the cells whose centre lies within it (the nearest cell's at least).
std::unique_ptr<DamageWatch> plate_damage_watch(const fem::PlateModel& plate,
                                                std::array<double, 2> origin, double reach);

} // namespace softimpact::coupling
