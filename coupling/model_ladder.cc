#include "coupling/model_ladder.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace softimpact::coupling {

namespace {
constexpr double unknown = std::numeric_limits<double>::infinity();
// Measured (docs/coupling.md, "auto"): the modal rung with its default 50 kHz cut-off against
// the full plate, over the loading phase of an R = 9 bag on the default composite coupon. The
// modes above the cut-off answer a grain's 160 to 220 kHz contact without inertia.
constexpr double modal_error = 0.027;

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
  return periods_in_contact() >= 2.0;
}

double expected_contact_time(double radius, double speed) {
  if (!(radius > 0) || !(speed > 0))
    throw std::invalid_argument("expected_contact_time: the radius and speed must be > 0");
  // docs/paper_summary.csv, tests 1 to 5: within 6 % of each.
  return 9.574 * std::pow(radius, 0.5954) * std::pow(speed, -0.8393);
}

std::vector<RungEstimate> expected_errors(const LadderCriteria& c) {
  std::vector<RungEstimate> out;
  if (c.quasi_static()) {
    // Bag and plate as two springs in series: the peak force goes with the square root of
    // the stiffness, v0 sqrt(k M), and the rigid plane leaves the plate's spring out.
    const double rigid = 1.0 - 1.0 / std::sqrt(1.0 + c.stiffness_ratio());
    out.push_back({"rigid plane", rigid, "the bag and the plate as two springs in series"});
    // The spring mass adds the compliance of a point load at the centre, more than the bag's
    // spread load sees: it lies between the rigid plane and the softest plate, so it is not
    // expected to do better than the rigid plane's bound.
    out.push_back({"spring mass", rigid, "bounded by the rigid plane's error"});
  } else {
    out.push_back({"rigid plane", unknown, "contact shorter than 2 first periods: dynamic"});
    out.push_back({"spring mass", unknown, "contact shorter than 2 first periods: dynamic"});
  }
  out.push_back({"modal plate", modal_error, "measured, R = 9 bag on the composite coupon"});
  out.push_back({"plate", 0.0, "the reference"});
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
  out.rung = "plate";
  out.why = "no rung is expected within " + percent(tolerance) + "; the reference";
  return out;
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
    << (c.quasi_static() ? "quasi-static" : "dynamic") << "); bag stiffness " << c.bag_stiffness
    << " N/m against the plate's " << c.plate_stiffness << " N/m (ratio " << c.stiffness_ratio()
    << ")\nauto: expected peak-force error against the full plate:";
  for (const RungEstimate& e : choice.estimates)
    o << " " << e.rung << " " << percent(e.error) << " (" << e.basis << ");";
  o << "\nauto: picks " << choice.rung << ": " << choice.why;
  return o.str();
}

} // namespace softimpact::coupling
