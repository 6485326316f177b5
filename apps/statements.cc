#include "apps/statements.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <iomanip>
#include <limits>
#include <sstream>
#include <utility>

namespace softimpact::app {

namespace {

std::string yes_no(bool b) {
  return b ? "**holds**" : "**does not hold**";
}

} // namespace

double relative_difference(double a, double b) {
  // Two zero durations (no contact at all) are not "the same duration": NaN, which fails every
  // comparison, so a statement that reads it does not hold.
  const double scale = std::max(std::abs(a), std::abs(b));
  return scale > 0 ? std::abs(a - b) / scale : std::numeric_limits<double>::quiet_NaN();
}

Spread spread_of(const std::vector<double>& values) {
  Spread s;
  s.n = values.size();
  if (s.n == 0)
    return s;
  for (double v : values)
    s.mean += v;
  s.mean /= static_cast<double>(s.n);
  if (s.n > 1) {
    double sum2 = 0;
    for (double v : values)
      sum2 += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(sum2 / static_cast<double>(s.n - 1));
  }
  return s;
}

std::vector<Statement> paper_statements(const std::map<int, TestMeasures>& tests, double window) {
  std::vector<Statement> out;
  auto has = [&](std::initializer_list<int> ids) {
    for (int i : ids)
      if (!tests.count(i))
        return false;
    return true;
  };
  auto M = [&](int i) -> const TestMeasures& { return tests.at(i); };
  auto add = [&](int number, bool holds, const std::ostringstream& text) {
    out.push_back({number, holds, std::to_string(number) + ". " + text.str()});
  };
  // 1. Oscillations, more with longer contact.
  if (tests.size() >= 3) {
    std::vector<std::pair<double, int>> v;
    for (const auto& [id, m] : tests)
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
    add(1, ok, o);
  }
  if (has({1, 2, 3})) {
    const bool shorter = M(1).pulse > M(2).pulse && M(2).pulse > M(3).pulse;
    const bool higher = M(1).peak < M(2).peak && M(2).peak < M(3).peak;
    const double spread = std::max({M(1).t_max, M(2).t_max, M(3).t_max}) -
                          std::min({M(1).t_max, M(2).t_max, M(3).t_max});
    const bool same = spread <= window;
    std::ostringstream o;
    o << std::setprecision(4);
    o << "*Faster impact (tests 1, 2, 3): shorter contact, higher peak, same T_max.* "
      << yes_no(shorter && higher && same) << ": pulse " << M(1).pulse << ", " << M(2).pulse << ", "
      << M(3).pulse << " (" << (shorter ? "shorter" : "not monotone") << "); peak " << M(1).peak
      << ", " << M(2).peak << ", " << M(3).peak << " (" << (higher ? "higher" : "not monotone")
      << "); t_max " << M(1).t_max << ", " << M(2).t_max << ", " << M(3).t_max << " (spread "
      << spread << (same ? " <= " : " > ") << "one window " << window << ").";
    add(2, shorter && higher && same, o);
  }
  if (has({3, 4, 5})) {
    const bool longer = M(4).pulse < M(5).pulse && M(5).pulse < M(3).pulse;
    const bool higher = M(4).peak < M(5).peak && M(5).peak < M(3).peak;
    const bool later = M(4).t_max < M(5).t_max && M(5).t_max < M(3).t_max;
    const bool dirac = M(4).pulse < M(5).pulse && M(4).pulse < M(3).pulse;
    std::ostringstream o;
    o << std::setprecision(4);
    o << "*Larger bag (tests 4, 5, 3): longer contact, higher peak, later T_max; test 4 near "
         "a Dirac pulse.* "
      << yes_no(longer && higher && later && dirac) << ": pulse " << M(4).pulse << ", "
      << M(5).pulse << ", " << M(3).pulse << "; peak " << M(4).peak << ", " << M(5).peak << ", "
      << M(3).peak << "; t_max " << M(4).t_max << ", " << M(5).t_max << ", " << M(3).t_max
      << "; test 4 has " << (dirac ? "the" : "not the") << " shortest pulse of the three.";
    add(3, longer && higher && later && dirac, o);
  }
  if (has({1, 6, 4, 7})) {
    const double a = relative_difference(M(1).pulse, M(6).pulse);
    const double b = relative_difference(M(4).pulse, M(7).pulse);
    std::ostringstream o;
    o << std::setprecision(4);
    o << "*Damping does not change the contact duration (1/6, 4/7).* " << yes_no(a < 0.2 && b < 0.2)
      << " (within 20 %): pulse " << M(1).pulse << " vs " << M(6).pulse << " (" << 100 * a
      << " %), " << M(4).pulse << " vs " << M(7).pulse << " (" << 100 * b
      << " %); first-to-last-touch contact " << M(1).contact << " vs " << M(6).contact << ", "
      << M(4).contact << " vs " << M(7).contact << ".";
    add(4, a < 0.2 && b < 0.2, o);
  }
  if (has({4, 7})) {
    std::ostringstream o;
    o << std::setprecision(4);
    o << "*R = 9, v0 = 0.02: higher peak with low damping.* " << yes_no(M(4).peak > M(7).peak)
      << ": " << M(4).peak << " (alpha 0.01) vs " << M(7).peak << " (alpha 0.9).";
    add(5, M(4).peak > M(7).peak, o);
  }
  if (has({1, 6})) {
    const bool ok = M(6).t_max > M(1).t_max && M(6).peak > M(1).peak;
    std::ostringstream o;
    o << std::setprecision(4);
    o << "*R = 23, v0 = 0.005: high damping gives a later T_max and a higher peak.* " << yes_no(ok)
      << ": t_max " << M(1).t_max << " (alpha 0.01) vs " << M(6).t_max << " (alpha 0.9); peak "
      << M(1).peak << " vs " << M(6).peak << ".";
    add(6, ok, o);
  }
  if (has({1, 6, 4, 7})) {
    const double e = relative_difference(M(1).incident_energy, M(4).incident_energy);
    const double peaks = M(4).peak / M(1).peak;
    const double pulses = M(1).pulse / M(4).pulse;
    const bool ok = e < 0.35 && (peaks > 2 || peaks < 0.5 || pulses > 2 || pulses < 0.5);
    std::ostringstream o;
    o << std::setprecision(4);
    o << "*Incident energy alone does not fix the response.* " << yes_no(ok) << ": E_incident "
      << M(1).incident_energy << " (test 1) vs " << M(4).incident_energy << " (test 4), " << 100 * e
      << " % apart, yet the peak differs by a factor " << peaks << " and the pulse by a factor "
      << pulses << ".";
    add(7, ok, o);
  }
  return out;
}

} // namespace softimpact::app
