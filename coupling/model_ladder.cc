#include "coupling/model_ladder.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace softimpact::coupling {

namespace {
constexpr double unknown = std::numeric_limits<double>::infinity();
// The stiffness study (docs/coupled_experiment.md): the test-3 bag over 8 to 48 seeds on four
// plates (the 4, 2 and 1 mm laminate, 2 mm of aluminium) at 13 and 20 m/s, each rung's mean
// peak-force difference from the full plate plus its standard error, the largest over the
// eight scenes. Spring mass: up to 25.4 % (its point-load spring and one-mode mass miss the
// plate under a spread load, worst on the 1 mm laminate); modal plate with a 50 kHz cut-off:
// up to 1.28 % (the 2 mm aluminium at 13 m/s, 32 bags), rounded up: 1 % would not hold there
// nor on the 4 mm coupon at 13 m/s (1.10 %, 48 bags).
constexpr double spring_error = 0.26;
constexpr double modal_error = 0.020;
// The series springs' estimate of the rigid plane's error against what the study measured
// (mean plus standard error): from 0.7 to 2.7 times it (the plate's inertia, which the springs
// leave out, lowers the peak further on the 2 mm plates); the rule takes 3.
constexpr double series_margin = 3.0;

std::string margin_text() {
  std::ostringstream o;
  o << series_margin;
  return o.str();
}

// Where the bag falls, when not on the centre: ", (x, y) mm from the window's centre".
std::string impact_point_text(std::array<double, 2> p) {
  if (p[0] == 0 && p[1] == 0)
    return "";
  std::ostringstream o;
  o << ", (" << p[0] * 1e3 << ", " << p[1] * 1e3 << ") mm from the window's centre";
  return o.str();
}

std::string percent(double e) {
  std::ostringstream o;
  o.precision(2);
  if (std::isinf(e))
    o << "unknown";
  else
    o << e * 100 << " %";
  return o.str();
}
} // namespace

bool LadderCriteria::quasi_static() const {
  return periods_in_contact() >= 2.0 && !small_mass();
}

double LadderCriteria::plate_impedance() const {
  return 1.626 * plate_stiffness * first_period / (2 * M_PI);
}

double expected_contact_time(double radius, double speed) {
  if (!(radius > 0) || !(speed > 0))
    throw std::invalid_argument("expected_contact_time: the radius and speed must be > 0");
  // docs/paper_summary.csv, tests 1 to 5: within 6 % of each.
  return 9.574 * std::pow(radius, 0.5954) * std::pow(speed, -0.8393);
}

const std::vector<std::string>& ladder_rungs() {
  static const std::vector<std::string> rungs = {"rigid plane", "spring mass", "modal plate",
                                                 "plate"};
  return rungs;
}

std::vector<RungEstimate> expected_errors(const LadderCriteria& c) {
  // In ladder_rungs()'s order: rigid plane, spring mass, modal plate, plate.
  std::vector<std::pair<double, std::string>> e;
  if (c.quasi_static()) {
    // Bag and plate as two springs in series: the peak force goes with the square root of
    // the stiffness, v0 sqrt(k M), and the rigid plane leaves the plate's spring out; its
    // peak over the plate's is sqrt(1 + k_bag / k_plate), times the study's margin.
    e.push_back({series_margin * (std::sqrt(1.0 + c.stiffness_ratio()) - 1.0),
                 "the bag and the plate as two springs in series, times " + margin_text() +
                     " as measured"});
    // Measured at the modal rung's default cut-off and every DEM step: not carried elsewhere.
    const bool as_measured = c.modal_cutoff >= 50e3 && c.rate == 1;
    e.push_back({as_measured ? spring_error : unknown,
                 as_measured ? "measured, 8 to 48 bags on each of 4 plates at 13 and 20 m/s"
                             : "measured only at coupling rate 1"});
    // Its face answers above the cut-off without inertia, which stiffer grains' contacts
    // destabilise (docs/coupling.md): not carried past the study's grains.
    const bool as_studied = !stiffer_than_studied(c.contact_stiffness);
    e.push_back({as_measured && as_studied ? modal_error : unknown,
                 !as_measured ? "measured only at a 50 kHz cut-off or above, coupling rate 1"
                 : as_studied ? "measured, 8 to 48 bags on each of 4 plates at 13 and 20 m/s"
                              : "measured only with grains up to the paper's contact stiffness, "
                                "1.05e7 N/m: with stiffer ones its exchange fails"});
  } else if (c.small_mass()) {
    // The bag as a mass on its spring against the plate's point impedance (docs/oracles.md): the
    // dashpot Z in series damps the force by exp(-zeta omega t) up to its peak at a quarter
    // period, zeta = sqrt(k M) / (2 Z); the rigid plane's peak over the plate's is the inverse.
    const double zeta = std::sqrt(c.bag_stiffness * c.impactor_mass) / (2.0 * c.plate_impedance());
    e.push_back({std::exp(M_PI * zeta / 2.0) - 1.0, "the bag against the plate's point impedance"});
    e.push_back({unknown, "small-mass impact: the plate answers locally"});
    e.push_back({unknown, "small-mass impact: not measured"});
  } else {
    e.assign(3, {unknown, "contact shorter than 2 first periods: dynamic"});
  }
  e.push_back({0.0, "the reference"});
  std::vector<RungEstimate> out;
  for (std::size_t k = 0; k < e.size(); ++k)
    out.push_back({ladder_rungs()[k], e[k].first, e[k].second});
  return out;
}

LadderChoice choose_rung(const LadderCriteria& c, double tolerance) {
  if (!(tolerance > 0))
    throw std::invalid_argument("Target/Tolerance must be > 0");
  LadderChoice out;
  out.estimates = expected_errors(c);
  for (const RungEstimate& e : out.estimates)
    if (e.error <= tolerance) {
      out.rung = e.rung;
      out.why = "the cheapest rung expected within the tolerance of " + percent(tolerance);
      return out;
    }
  throw std::logic_error("choose_rung: the ladder lost its reference rung"); // plate: 0
}

std::string describe(const LadderCriteria& c, const LadderChoice& choice) {
  std::ostringstream o;
  o.precision(3);
  const double m = c.mass_ratio();
  o << "auto: impactor " << c.impactor_mass << " kg on " << c.plate_mass
    << " kg of free plate (Olsson's mass ratio " << m << ": "
    << (m < 0.23 ? "small-mass, wave-controlled"
        : m > 2  ? "large-mass, quasi-static"
                 : "between small and large mass")
    << "); expected contact " << c.contact_time * 1e3 << " ms = " << c.periods_in_contact()
    << " first periods of " << c.first_period * 1e3 << " ms ("
    << (c.quasi_static() ? "quasi-static"
        : c.small_mass() ? "small-mass: the point impedance answers"
                         : "dynamic")
    << "); bag stiffness " << c.bag_stiffness << " N/m against the plate's " << c.plate_stiffness
    << " N/m at the impact point" << impact_point_text(c.impact_point) << " (ratio "
    << c.stiffness_ratio() << ")\nauto: expected peak-force error against the full plate:";
  for (const RungEstimate& e : choice.estimates)
    o << " " << e.rung << " " << percent(e.error) << " (" << e.basis << ");";
  o << "\nauto: picks " << choice.rung << ": " << choice.why;
  return o.str();
}

} // namespace softimpact::coupling
