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
// The plate's mesh: Q2 cells across x and y, element layers through the thickness (a
// laminate's Mesh/Element layers, an isotropic plate's Mesh/Layers; a laminate meshed by
// Layers per ply group counts its groups' layers), and the in-plane grading (Mesh/Grading).
struct PlateMesh {
  unsigned int cells_x = 0, cells_y = 0, layers = 0;
  double grading = 1;
};
PlateMesh plate_mesh(const PlateFile& plate);
// The plate file's text (its entries as read, the default coupon's when none was named).
const std::string& plate_text(const PlateFile& plate);
// The plate on another mesh: its text with the mesh's entries set after the file's own (a
// laminate then has `layers` equal element layers), read back. std::invalid_argument naming
// `entry` and the plate's reason when the plate refuses that mesh.
std::shared_ptr<const PlateFile> with_mesh(const PlateFile& plate, const PlateMesh& mesh,
                                           const std::string& entry);
// Whether two plate files' texts give the same plate (every entry's value alike, the defaults
// where a text does not set one); false when either does not read.
bool same_plate(const std::string& text_a, const std::string& text_b);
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
