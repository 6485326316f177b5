#pragma once
// The paper's seven statements (spec/model.md section 7), decided from the measures of the
// tests that were run: once per study, and once per bag in an ensemble of bags.
#include <cmath>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace softimpact::app {

// What the statements read of one test's run.
struct TestMeasures {
  double peak = 0;            // largest window force
  double t_max = 0;           // first contact to the end of the peak window
  double pulse = 0;           // first contact to the end of the last window above 2 % of the peak
  double contact = 0;         // first to last step with a grain on the target
  double incident_energy = 0; // M_T v0^2 / 2
  int maxima = 0;             // local maxima of the windowed curve above 2 % of the peak
};

struct Statement {
  int number = 0;
  bool holds = false;
  std::string text; // "N. *what the paper says* **holds**: our numbers"
};

// The statements whose tests are all in `tests` (statement 1 needs three tests or more), in
// order. `window` is the window length, the resolution of the T_max comparisons.
std::vector<Statement> paper_statements(const std::map<int, TestMeasures>& tests, double window);

// |a - b| / max(|a|, |b|): how far apart two durations or energies are (statements 4 and 7);
// NaN when both are zero.
double relative_difference(double a, double b);

// Mean and sample standard deviation (n - 1; 0 for a single value).
struct Spread {
  double mean = 0, sd = 0;
  std::size_t n = 0;
  double standard_error() const { return n > 0 ? sd / std::sqrt(static_cast<double>(n)) : 0.0; }
};
Spread spread_of(const std::vector<double>& values);

} // namespace softimpact::app
