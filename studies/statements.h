#pragma once
// The paper's seven statements (docs/model.md section 7), decided from the measures of the
// tests that were run: once per study, and once per bag in an ensemble of bags.
#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace softimpact::studies {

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

} // namespace softimpact::studies
