#pragma once
// What the target factory (target_choice.cc) needs of the deal.II plate, behind plain C++: the
// plate's library (plate_rungs.cc, linking fem/) provides it, and a build without the plate
// (SOFTIMPACT_WITH_FEM=OFF) links no_plate_rungs.cc instead, whose every call that needs the
// plate refuses with the entry that asked for it.
#include "coupling/physical_scales.h"
#include "coupling/target_choice.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace softimpact::coupling {

// The plate file a choice names (the default coupon when none), read once: its parameters and
// the text they came from (the modal reduction's key). Known to the plate's library alone.
class PlateFile;
// Throws std::invalid_argument naming Target/Plate file when it does not read.
std::shared_ptr<const PlateFile> read_plate_file(const TargetChoice& choice);

// The plate reduced to a spring: its static stiffness at the impact point [N/m] (from the
// centre of its free span [m]), first frequency [Hz] and the mass of its free span [kg].
struct PlateFigures {
  double stiffness = 0, frequency = 0, free_mass = 0;
  double cutoff = 0; // the plate file's modal cut-off [Hz]
};
PlateFigures plate_figures(const PlateFile& plate, std::array<double, 2> impact_point);
// The sides of the plate's free span [m]: its clamped window, or the whole plate.
std::array<double, 2> plate_free_span(const PlateFile& plate);
// The full plate's degrees of freedom (Q2 hexahedra: three per node), from its parameters
// alone, before anything is built.
unsigned long plate_unknowns(const PlateFile& plate);
// The damage modes of the plate's material, by their names in damage.csv (fem/ply_damage.h):
// a laminate's Hashin modes, delamination, Tsai-Wu and maximum stress, an isotropic plate's
// von Mises and largest principal stress.
std::vector<std::string> plate_damage_modes(const PlateFile& plate);
// This process's MPI rank (0 without MPI).
int plate_rank();
// The choice's modal plate or full plate, on its plate.
std::unique_ptr<BuiltTarget> build_plate_rung(const PlateFile& plate, const TargetChoice& choice,
                                              const PhysicalScales& units, double dt);

} // namespace softimpact::coupling
