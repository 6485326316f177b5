#pragma once
// `auto`: model no more than the scene needs. Before the run, the scene's criteria (Olsson's
// impactor-to-plate mass ratio, the expected contact time against the plate's first period,
// the bag's stiffness against the plate's static stiffness), the peak-force error each rung is
// expected to make against the full plate, and the cheapest rung expected within the scene's
// tolerance. The rule and the measurements behind it: docs/coupling.md ("auto").
#include <array>
#include <string>
#include <vector>

namespace softimpact::coupling {

// The grains' contact stiffness the stiffness study ran with (the paper's 1 mm glass beads,
// K_moy [N/m]): the modal rung's measured error holds up to it (docs/coupling.md: with stiffer
// grains its exchange fails).
constexpr double studied_contact_stiffness = 1.0471975511966e7;
inline bool stiffer_than_studied(double contact_stiffness) {
  return contact_stiffness > studied_contact_stiffness * (1 + 1e-9);
}

struct LadderCriteria {
  double impactor_mass = 0;                          // [kg]
  double plate_mass = 0;                             // the plate's free span [kg]
  double contact_time = 0;                           // expected on the rigid plane [s]
  double first_period = 0;                           // the plate's [s]
  double bag_stiffness = 0;                          // the bag as one spring, M (pi / t_c)^2 [N/m]
  double plate_stiffness = 0;                        // static, at the impact point [N/m]
  double modal_cutoff = 50e3;                        // the modal rung's cut-off [Hz]
  long rate = 1;                                     // DEM steps per target step
  std::array<double, 2> impact_point = {{0.0, 0.0}}; // from the window's centre [m]
  double contact_stiffness = studied_contact_stiffness; // the grains' K_moy [N/m]

  double mass_ratio() const { return impactor_mass / plate_mass; }
  double periods_in_contact() const { return contact_time / first_period; }
  double stiffness_ratio() const { return bag_stiffness / plate_stiffness; }
  // Olsson's small-mass impact: the plate answers locally, as its point impedance.
  bool small_mass() const { return mass_ratio() < 0.23; }
  // The plate follows the load as a whole: contact over 2 first periods, and not small-mass.
  bool quasi_static() const;
  // The infinite plate's point impedance 8 sqrt(D rho h), from the static stiffness and the
  // first frequency as for a clamped circular plate (k = 16 pi D / a^2, omega_1 = 10.216 / a^2
  // sqrt(D / rho h)): 1.626 k / omega_1 [N s/m].
  double plate_impedance() const;
};

// The bag's contact time on the rigid plane in T_c, from its radius (r_moy) and speed
// (r_moy / T_c): a power law fitted to the paper's five runs at alpha = 0.01.
double expected_contact_time(double radius, double speed);

// The rungs, the cheapest first: the one home of their names (scenes, --target, the factory,
// the coupled experiment).
const std::vector<std::string>& ladder_rungs();

struct RungEstimate {
  std::string rung;
  double error;      // expected relative error of the peak force; infinity: not known
  std::string basis; // where the figure comes from
};

struct LadderChoice {
  std::string rung;
  std::string why;
  std::vector<RungEstimate> estimates; // in the ladder's order, cheapest first
};

std::vector<RungEstimate> expected_errors(const LadderCriteria& c);
// tolerance: the relative peak-force error the scene accepts (> 0).
LadderChoice choose_rung(const LadderCriteria& c, double tolerance);
// The lines auto prints: criteria, estimates, the pick and why.
std::string describe(const LadderCriteria& c, const LadderChoice& choice);

} // namespace softimpact::coupling
