#pragma once
// The target a scene asks for (its Target section), built with everything it owns: the rigid
// plane of the paper, a plane on a spring and mass, or the deal.II plate, each of the last two
// exchanged with the impactor through an ElasticTarget.
#include "coupling/damage_watch.h"
#include "coupling/elastic_target.h"
#include "coupling/model_ladder.h"
#include "coupling/physical_scales.h"
#include "coupling/target.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace softimpact::coupling {

// The targets a scene may name: the ladder's rungs, then auto (the cheapest rung expected
// within the tolerance). Each name is registered once, in target_types().
enum class TargetType { rigid_plane, spring_mass, modal_plate, plate, automatic };

struct TargetChoice {
  TargetType type = TargetType::rigid_plane;
  std::string plate_file;      // the plate's parameter file; empty: the default coupon
  double spring_stiffness = 0; // [N/m]; 0: the plate's static stiffness at impact_point
  double spring_mass = 0;      // [kg]; 0: the mass that gives the plate's first frequency
  long rate = 1;               // DEM steps per target step
  double tolerance = 0.01;     // auto: the peak-force error the scene accepts
  // Where the bag's axis meets the plate: from the centre of its free span [m] (x, y).
  std::array<double, 2> impact_point = {{0.0, 0.0}};
  std::string cache_directory; // where the modal reduction is kept; empty: nowhere
};

// The impactor as auto's criteria see it, in DEM units (M_moy, r_moy, r_moy / T_c).
struct BagScale {
  double mass = 0, radius = 0, speed = 0;
};

// What a scene may name: the rungs in the ladder's order, then auto; and the same joined for
// messages and patterns ("rigid plane|spring mass|modal plate|plate|auto").
const std::vector<std::string>& target_types();
std::string target_types_joined(const std::string& separator);
// Whether a name is one of them.
bool is_target_type(const std::string& name);
// The type of a name; std::invalid_argument naming `entry` ("--target", "Target/Type") and
// the names allowed otherwise.
TargetType target_type(const std::string& name, const std::string& entry);
// A type's name, as scenes and messages spell it.
const std::string& name_of(TargetType type);
// Whether a type needs the deal.II plate (and so runs on MPI).
bool needs_plate(TargetType type);

class BuiltTarget {
public:
  virtual ~BuiltTarget() = default;
  virtual Target& target() = 0;
  // The deformable target's exchange, or null for the rigid plane.
  virtual ElasticTarget* elastic() { return nullptr; }
  // The watch of the damage done to the target, on the columns within `reach` [m] of the
  // impact point; null for a target without ply stresses (the rigid plane, the spring mass).
  virtual std::unique_ptr<DamageWatch> watch_damage(double /*reach*/) { return nullptr; }
  // One line on what was built and why (spring constants, the plate's method).
  virtual std::string describe() const = 0;
  // The target's unknowns: none for the rigid plane, one for the spring mass, the modal
  // coordinates of the modal rung, the plate's degrees of freedom.
  virtual unsigned long degrees_of_freedom() const { return 0; }
  // The parts the run cuts each of its DEM steps into for this target: 1 but for a coupled
  // plate on `Method = auto` whose step is past its explicit critical step
  // (coupling/plate_body.h: exchange_step_parts).
  virtual long step_parts() const { return 1; }
};

// Reads what the choice names (the plate file) so that a bad one fails before any output;
// throws std::invalid_argument naming the entry.
void check_target(const TargetChoice& choice);

// "Target/Plate file = FILE" as messages name it ("the default coupon" when none is given).
std::string plate_file_entry(const TargetChoice& choice);

// Whether this process writes the run's output: always for the rigid plane and the spring
// mass; for a plate, the MPI rank 0 (under mpirun every rank runs the same DEM and exchange).
bool writes_output(const TargetChoice& choice);

// The plate a choice names, read once (coupling/plate_rungs.h).
class PlateFile;

// auto's criteria for a scene's bag and plate (read from the choice's plate file, or given).
LadderCriteria ladder_criteria(const TargetChoice& choice, const PhysicalScales& units,
                               const BagScale& bag);
LadderCriteria ladder_criteria(const TargetChoice& choice, const PhysicalScales& units,
                               const BagScale& bag, const PlateFile& plate);

// dt: the DEM step in T_c. auto picks its rung from the bag and the plate (model_ladder.h)
// and describe() starts with its reasons. Throws std::invalid_argument naming the entry for a
// bad choice.
std::unique_ptr<BuiltTarget> build_target(const TargetChoice& choice, const PhysicalScales& units,
                                          double dt, const BagScale& bag);

} // namespace softimpact::coupling
