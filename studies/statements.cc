#include "studies/statements.h"

#include "coupling/relative_error.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>

namespace softimpact::studies {

using coupling::relative_difference;

namespace {

std::string yes_no(bool b) {
  return b ? "**holds**" : "**does not hold**";
}

} // namespace

namespace {

// The tests measured, and whether a statement has the ones it reads.
struct Tests {
  const std::map<int, TestMeasures>& tests;
  bool has(std::initializer_list<int> ids) const {
    for (int i : ids)
      if (!tests.count(i))
        return false;
    return true;
  }
  const TestMeasures& operator[](int i) const { return tests.at(i); }
};

// 1. Oscillations, more with longer contact.
std::optional<Statement> oscillations(const Tests& t) {
  if (!(t.tests.size() >= 3))
    return std::nullopt;
  std::vector<std::pair<double, int>> v;
  for (const auto& [id, m] : t.tests)
    v.emplace_back(m.pulse, m.maxima);
  std::sort(v.begin(), v.end());
  int concordant = 0, discordant = 0;
  for (std::size_t a = 0; a < v.size(); ++a)
    for (std::size_t b = a + 1; b < v.size(); ++b) {
      if (v[b].second > v[a].second)
        ++concordant;
      else if (v[b].second < v[a].second)
        ++discordant;
    }
  const int most = std::max_element(v.begin(), v.end(), [](auto& a, auto& b) {
                     return a.second < b.second;
                   })->second;
  const bool ok = most >= 2 && concordant > discordant;
  std::ostringstream o;
  o << std::setprecision(4);
  o << "*Curves oscillate, more so the longer the contact.* " << yes_no(ok) << ": up to " << most
    << " maxima per curve; over pairs of tests ordered by pulse length, " << concordant
    << " pairs have more maxima with the longer pulse, " << discordant << " fewer.";
  return Statement{1, ok, "1. " + o.str()};
}

// 2. Faster impact: shorter contact, higher peak, same T_max.
std::optional<Statement> faster_impact(const Tests& t, double window) {
  if (!(t.has({1, 2, 3})))
    return std::nullopt;
  const bool shorter = t[1].pulse > t[2].pulse && t[2].pulse > t[3].pulse;
  const bool higher = t[1].peak < t[2].peak && t[2].peak < t[3].peak;
  const double spread = std::max({t[1].t_max, t[2].t_max, t[3].t_max}) -
                        std::min({t[1].t_max, t[2].t_max, t[3].t_max});
  const bool same = spread <= window;
  std::ostringstream o;
  o << std::setprecision(4);
  o << "*Faster impact (tests 1, 2, 3): shorter contact, higher peak, same T_max.* "
    << yes_no(shorter && higher && same) << ": pulse " << t[1].pulse << ", " << t[2].pulse << ", "
    << t[3].pulse << " (" << (shorter ? "shorter" : "not monotone") << "); peak " << t[1].peak
    << ", " << t[2].peak << ", " << t[3].peak << " (" << (higher ? "higher" : "not monotone")
    << "); t_max " << t[1].t_max << ", " << t[2].t_max << ", " << t[3].t_max << " (spread "
    << spread << (same ? " <= " : " > ") << "one window " << window << ").";
  return Statement{2, shorter && higher && same, "2. " + o.str()};
}

// 3. Larger bag: longer contact, higher peak, later T_max.
std::optional<Statement> larger_bag(const Tests& t) {
  if (!(t.has({3, 4, 5})))
    return std::nullopt;
  const bool longer = t[4].pulse < t[5].pulse && t[5].pulse < t[3].pulse;
  const bool higher = t[4].peak < t[5].peak && t[5].peak < t[3].peak;
  const bool later = t[4].t_max < t[5].t_max && t[5].t_max < t[3].t_max;
  const bool dirac = t[4].pulse < t[5].pulse && t[4].pulse < t[3].pulse;
  std::ostringstream o;
  o << std::setprecision(4);
  o << "*Larger bag (tests 4, 5, 3): longer contact, higher peak, later T_max; test 4 near "
       "a Dirac pulse.* "
    << yes_no(longer && higher && later && dirac) << ": pulse " << t[4].pulse << ", " << t[5].pulse
    << ", " << t[3].pulse << "; peak " << t[4].peak << ", " << t[5].peak << ", " << t[3].peak
    << "; t_max " << t[4].t_max << ", " << t[5].t_max << ", " << t[3].t_max << "; test 4 has "
    << (dirac ? "the" : "not the") << " shortest pulse of the three.";
  return Statement{3, longer && higher && later && dirac, "3. " + o.str()};
}

// 4. Damping does not change the contact duration.
std::optional<Statement> damping_keeps_duration(const Tests& t) {
  if (!(t.has({1, 6, 4, 7})))
    return std::nullopt;
  const double a = relative_difference(t[1].pulse, t[6].pulse);
  const double b = relative_difference(t[4].pulse, t[7].pulse);
  std::ostringstream o;
  o << std::setprecision(4);
  o << "*Damping does not change the contact duration (1/6, 4/7).* " << yes_no(a < 0.2 && b < 0.2)
    << " (within 20 %): pulse " << t[1].pulse << " vs " << t[6].pulse << " (" << 100 * a << " %), "
    << t[4].pulse << " vs " << t[7].pulse << " (" << 100 * b << " %); first-to-last-touch contact "
    << t[1].contact << " vs " << t[6].contact << ", " << t[4].contact << " vs " << t[7].contact
    << ".";
  return Statement{4, a < 0.2 && b < 0.2, "4. " + o.str()};
}

// 5. Higher peak with low damping (R = 9).
std::optional<Statement> low_damping_peak(const Tests& t) {
  if (!(t.has({4, 7})))
    return std::nullopt;
  std::ostringstream o;
  o << std::setprecision(4);
  o << "*R = 9, v0 = 0.02: higher peak with low damping.* " << yes_no(t[4].peak > t[7].peak) << ": "
    << t[4].peak << " (alpha 0.01) vs " << t[7].peak << " (alpha 0.9).";
  return Statement{5, t[4].peak > t[7].peak, "5. " + o.str()};
}

// 6. High damping: later T_max, higher peak (R = 23).
std::optional<Statement> high_damping_late_peak(const Tests& t) {
  if (!(t.has({1, 6})))
    return std::nullopt;
  const bool ok = t[6].t_max > t[1].t_max && t[6].peak > t[1].peak;
  std::ostringstream o;
  o << std::setprecision(4);
  o << "*R = 23, v0 = 0.005: high damping gives a later T_max and a higher peak.* " << yes_no(ok)
    << ": t_max " << t[1].t_max << " (alpha 0.01) vs " << t[6].t_max << " (alpha 0.9); peak "
    << t[1].peak << " vs " << t[6].peak << ".";
  return Statement{6, ok, "6. " + o.str()};
}

// 7. Incident energy alone does not fix the response.
std::optional<Statement> energy_alone(const Tests& t) {
  if (!(t.has({1, 6, 4, 7})))
    return std::nullopt;
  const double e = relative_difference(t[1].incident_energy, t[4].incident_energy);
  const double peaks = t[4].peak / t[1].peak;
  const double pulses = t[1].pulse / t[4].pulse;
  const bool ok = e < 0.35 && (peaks > 2 || peaks < 0.5 || pulses > 2 || pulses < 0.5);
  std::ostringstream o;
  o << std::setprecision(4);
  o << "*Incident energy alone does not fix the response.* " << yes_no(ok) << ": E_incident "
    << t[1].incident_energy << " (test 1) vs " << t[4].incident_energy << " (test 4), " << 100 * e
    << " % apart, yet the peak differs by a factor " << peaks << " and the pulse by a factor "
    << pulses << ".";
  return Statement{7, ok, "7. " + o.str()};
}

} // namespace

std::vector<Statement> paper_statements(const std::map<int, TestMeasures>& tests, double window) {
  const Tests t{tests};
  std::vector<Statement> out;
  for (const std::optional<Statement>& s :
       {oscillations(t), faster_impact(t, window), larger_bag(t), damping_keeps_duration(t),
        low_damping_peak(t), high_damping_late_peak(t), energy_alone(t)})
    if (s)
      out.push_back(*s);
  return out;
}

} // namespace softimpact::studies
